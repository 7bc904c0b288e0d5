#pragma once
/// @file
/// run_trials(): N independent trials of one scenario on T threads, aggregated into the statistics of
/// `reorient trials --json` (docs/trials.md).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "reorient/trials/scenario.hpp"
#include "reorient/trials/trial.hpp"
#include "reorient/trials/world.hpp"

namespace reorient::trials {

/// Median, 90th percentile and maximum of a sample (nullopt each for an empty sample). Percentiles are
/// nearest-rank on the sorted sample (p90 = x[⌈0.9·n⌉ − 1]); the median of an even-sized sample is the
/// mean of the two middle values.
struct Summary {
  std::optional<double> median, p90, max, min;
  static Summary of(std::vector<double> values);
  bool operator==(const Summary& o) const {
    return median == o.median && p90 == o.p90 && max == o.max && min == o.min;
  }
};

/// The K-th of N disjoint parts of a batch (`reorient trials --shard K/N`): trial i belongs to part
/// i mod N. Parts merged by tally() give exactly the statistics of the whole batch.
struct Shard {
  int index{0};
  int count{1};
  bool whole() const { return count == 1; }
  /// Throws InvalidArgument unless 0 ≤ index < count.
  void validate() const;
  bool holds(int trial) const { return trial % count == index; }
};

struct BatchStats {
  std::string scenario;
  Conditions conditions{Conditions::realistic};  ///< the scenario's
  std::vector<sim::ConditionPart> conditions_without;  ///< the scenario's
  HeadMotion head{HeadMotion::sweep};                  ///< the scenario's
  bool team_ball{false};                               ///< the scenario fuses the teammates' ball
  bool room_awareness{true};                           ///< … and the room-awareness (false: no feature)
  std::string localization{"reference"};               ///< "reference" (the MCL), or the peer's name
  int trials{0};
  int correct{0};
  int flip{0};   ///< trials whose first command was a flip
  int purge{0};  ///< … a purge
  int none{0};   ///< … that had no command before the timeout
  int failed{0};
  int wrong_command{0};
  int false_flip{0};
  int later_wrong_command{0};  ///< trials with a wrong command after their first
  /// With Scenario::calibrate: trials whose calibration succeeded or was refused, and the RMS of the
  /// calibrated minus the true offsets over the former (rad, m).
  int calibrated{0}, calibration_failed{0};
  std::optional<calibration::MountOffsets> calibration_rms_error;
  /// With Scenario::calibrate_cylinder: trials whose cylinder fit succeeded or was refused; over the
  /// former, the fitted radii (m) and the mean tile spread under the configured and the fitted cylinder.
  int cylinders_fitted{0}, cylinder_fit_failed{0};
  Summary fitted_radius_m;
  std::optional<double> spread_before, spread_after;
  Summary time_to_command_s;   ///< over the trials with a command
  /// Over the trials whose first command was right: the time to it (the time that counts for a team).
  Summary time_to_correct_command_s;
  /// Mean time to a first flip, to a first purge (Table 4.1 reports these); absent without one.
  std::optional<double> flip_time_mean_s, purge_time_mean_s;
  Summary final_pose_error_m;  ///< over all trials (max unused in the JSON)
  /// The outcome counts of the trials in one hall.
  struct Room {
    std::string room;
    int trials{0}, correct{0}, failed{0}, wrong_command{0}, false_flip{0};
    bool operator==(const Room& o) const {
      return room == o.room && trials == o.trials && correct == o.correct && failed == o.failed &&
             wrong_command == o.wrong_command && false_flip == o.false_flip;
    }
  };
  std::vector<Room> per_room;  ///< one per distinct hall, in order of first appearance
  double wall_s{0};            ///< wall-clock time of the batch (not part of the comparison below)
  std::vector<TrialResult> results;  ///< per trial, in seed order
  /// The batch these trials are part of: its first seed, its size and this part of it.
  std::uint64_t seed{0};
  int batch_trials{0};
  Shard shard;

  /// Equality of every count and statistic (wall_s and the per-trial list excluded).
  bool same_outcome(const BatchStats& o) const;
};

/// Called after each finished trial with (finished, total), from the worker threads but serialised.
using Progress = std::function<void(int, int)>;

/// Runs trials i = 0 … trials−1 with seeds seed + i in the halls of `halls`, on `threads` threads
/// (0: std::thread::hardware_concurrency()) — of them only those `shard` holds. Each trial depends on its
/// seed only, so the statistics are the same for any thread count. Throws InvalidArgument for
/// trials < 1, threads < 0, a bad shard or a bad scenario.
BatchStats run_trials(const Scenario& scenario, int trials, std::uint64_t seed, const Halls& halls, int threads,
                      const Progress& progress = {}, const Shard& shard = {});
/// Every count and statistic of `header` (whose scenario fields are kept) recomputed from `results`,
/// which are put in seed order first: the statistics of run_trials, and how parts of a batch merge.
BatchStats tally(BatchStats header, std::vector<TrialResult> results);

/// The same, every trial in the generated hall of `room_seed`.
BatchStats run_trials(const Scenario& scenario, int trials, std::uint64_t seed, std::uint32_t room_seed, int threads,
                      const Progress& progress = {});

}  // namespace reorient::trials
