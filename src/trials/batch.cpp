#include "reorient/trials/batch.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "reorient/error.hpp"

namespace reorient::trials {

Summary Summary::of(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  const auto rank = static_cast<std::size_t>(std::ceil(0.9 * static_cast<double>(n)));
  s.p90 = v[std::max<std::size_t>(rank, 1) - 1];
  s.max = v.back();
  s.min = v.front();
  return s;
}

bool BatchStats::same_outcome(const BatchStats& o) const {
  return scenario == o.scenario && trials == o.trials && correct == o.correct && flip == o.flip && purge == o.purge &&
         none == o.none && failed == o.failed && wrong_command == o.wrong_command && false_flip == o.false_flip &&
         later_wrong_command == o.later_wrong_command && calibrated == o.calibrated &&
         calibration_failed == o.calibration_failed && cylinders_fitted == o.cylinders_fitted &&
         cylinder_fit_failed == o.cylinder_fit_failed && fitted_radius_m == o.fitted_radius_m &&
         time_to_command_s == o.time_to_command_s && final_pose_error_m == o.final_pose_error_m &&
         time_to_correct_command_s == o.time_to_correct_command_s && flip_time_mean_s == o.flip_time_mean_s &&
         purge_time_mean_s == o.purge_time_mean_s &&
         per_room == o.per_room;
}

BatchStats run_trials(const Scenario& scenario, int trials, std::uint64_t seed, std::uint32_t room_seed, int threads,
                      const Progress& progress) {
  Halls halls;
  halls.room_seed = room_seed;
  return run_trials(scenario, trials, seed, halls, threads, progress);
}

void Shard::validate() const {
  REORIENT_CHECK(count >= 1 && index >= 0 && index < count, "shard ", index, "/", count,
                 ": expected K/N with N >= 1 and 0 <= K < N");
}

BatchStats run_trials(const Scenario& scenario, int trials, std::uint64_t seed, const Halls& halls, int threads,
                      const Progress& progress, const Shard& shard) {
  REORIENT_CHECK(trials >= 1, "run_trials: trials must be >= 1, got ", trials);
  REORIENT_CHECK(threads >= 0, "run_trials: threads must be >= 0, got ", threads);
  shard.validate();
  scenario.validate();
  // The trials of this part, by their index in the whole batch.
  std::vector<int> mine;
  for (int i = 0; i < trials; ++i)
    if (shard.holds(i)) mine.push_back(i);
  REORIENT_CHECK(!mine.empty(), "run_trials: shard ", shard.index, "/", shard.count, " of ", trials,
                 " trials holds none of them");
  const int count = static_cast<int>(mine.size());
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, count);
  const auto t0 = std::chrono::steady_clock::now();
  // Read-only from here on, shared by the workers; a batch whose halls vary builds each trial's from it.
  const TrialWorld base = make_world(scenario, halls.room_seed.value_or(1));
  const std::optional<TrialWorld> shared =
      halls.same_for_every_trial() ? std::optional<TrialWorld>(in_hall(base, scenario, halls, seed)) : std::nullopt;

  BatchStats out;
  out.scenario = scenario.name;
  out.conditions = scenario.conditions;
  out.conditions_without = scenario.conditions_without;
  out.head = scenario.head;
  out.team_ball = scenario.team_ball.has_value();
  out.room_awareness = scenario.room_awareness;
  if (scenario.peer) out.localization = scenario.peer->name;
  out.seed = seed;
  out.batch_trials = trials;
  out.shard = shard;
  std::vector<TrialResult> results(static_cast<std::size_t>(count));
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards `done`, `error` and the progress callback
  int done = 0;
  std::exception_ptr error;
  const auto work = [&] {
    for (;;) {
      const int k = next.fetch_add(1);
      if (k >= count || stop) return;
      try {
        const std::uint64_t trial_seed = seed + static_cast<std::uint64_t>(mine[static_cast<std::size_t>(k)]);
        results[static_cast<std::size_t>(k)] =
            shared ? run_trial(scenario, *shared, trial_seed)
                   : run_trial(scenario, in_hall(base, scenario, halls, trial_seed), trial_seed);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (progress) progress(done, count);
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  out = tally(std::move(out), std::move(results));
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

BatchStats tally(BatchStats header, std::vector<TrialResult> results) {
  std::stable_sort(results.begin(), results.end(),
                   [](const TrialResult& a, const TrialResult& b) { return a.seed < b.seed; });
  BatchStats out;
  out.scenario = std::move(header.scenario);
  out.conditions = header.conditions;
  out.conditions_without = std::move(header.conditions_without);
  out.head = header.head;
  out.team_ball = header.team_ball;
  out.room_awareness = header.room_awareness;
  out.localization = std::move(header.localization);
  out.seed = header.seed;
  out.batch_trials = header.batch_trials;
  out.shard = header.shard;
  out.wall_s = header.wall_s;
  out.trials = static_cast<int>(results.size());
  out.results = std::move(results);

  std::vector<double> times, errors, radii, right_times;
  double flip_sum = 0, purge_sum = 0;
  double before = 0, after = 0;
  calibration::MountOffsets rms;  // sums of squares first
  for (const TrialResult& r : out.results) {
    out.correct += r.correct;
    out.flip += r.first_command == ReorientationCommand::flip;
    out.purge += r.first_command == ReorientationCommand::purge;
    out.none += r.first_command == ReorientationCommand::none;
    out.failed += r.failed;
    out.wrong_command += r.wrong_command;
    out.false_flip += r.false_flip;
    out.later_wrong_command += r.later_wrong_command;
    out.calibration_failed += r.calibration_failed;
    if (r.calibration_error) {
      ++out.calibrated;
      rms.yaw += r.calibration_error->yaw * r.calibration_error->yaw;
      rms.pitch += r.calibration_error->pitch * r.calibration_error->pitch;
      rms.roll += r.calibration_error->roll * r.calibration_error->roll;
      rms.neck_height += r.calibration_error->neck_height * r.calibration_error->neck_height;
    }
    out.cylinder_fit_failed += r.cylinder_fit_failed;
    if (r.cylinder_fit) {
      ++out.cylinders_fitted;
      radii.push_back(r.cylinder_fit->cylinder.radius);
      before += r.cylinder_fit->spread_before;
      after += r.cylinder_fit->spread_after;
    }
    if (r.time_to_command_s) {
      times.push_back(*r.time_to_command_s);
      if (!r.wrong_command) right_times.push_back(*r.time_to_command_s);
      (r.first_command == ReorientationCommand::flip ? flip_sum : purge_sum) += *r.time_to_command_s;
    }
    errors.push_back(r.final_pose_error_m);
    auto room = std::find_if(out.per_room.begin(), out.per_room.end(),
                             [&](const BatchStats::Room& k) { return k.room == r.room; });
    if (room == out.per_room.end()) room = out.per_room.insert(out.per_room.end(), BatchStats::Room{r.room});
    room->trials += 1;
    room->correct += r.correct;
    room->failed += r.failed;
    room->wrong_command += r.wrong_command;
    room->false_flip += r.false_flip;
  }
  if (out.calibrated > 0) {
    const double n = out.calibrated;
    out.calibration_rms_error = calibration::MountOffsets{std::sqrt(rms.yaw / n), std::sqrt(rms.pitch / n),
                                                          std::sqrt(rms.roll / n), std::sqrt(rms.neck_height / n)};
  }
  if (out.cylinders_fitted > 0) {
    out.spread_before = before / out.cylinders_fitted;
    out.spread_after = after / out.cylinders_fitted;
  }
  out.fitted_radius_m = Summary::of(radii);
  out.time_to_command_s = Summary::of(times);
  out.time_to_correct_command_s = Summary::of(right_times);
  if (out.flip > 0) out.flip_time_mean_s = flip_sum / out.flip;
  if (out.purge > 0) out.purge_time_mean_s = purge_sum / out.purge;
  out.final_pose_error_m = Summary::of(errors);
  return out;
}

}  // namespace reorient::trials
