#pragma once
/// @file
/// run_trial(): one closed-loop reorientation trial (thesis §4.3). See docs/trials.md.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "reorient/calibration/camera_calibration.hpp"
#include "reorient/behaviour/reorientation_controller.hpp"
#include "reorient/trials/frame_record.hpp"
#include "reorient/sim/conditions.hpp"
#include "reorient/trials/scenario.hpp"
#include "reorient/trials/world.hpp"

namespace reorient::trials {

/// What one trial ended with. Times are counted from the start of the trial phase (after training).
struct TrialResult {
  std::uint64_t seed{0};
  /// The first reorientation command of the trial phase (none: no command before the timeout).
  ReorientationCommand first_command{ReorientationCommand::none};
  std::optional<double> time_to_command_s;
  /// Whether the MCL estimate was on the true twin when the first command was issued, and after it.
  bool estimate_right_at_command{false};
  bool estimate_right_after_command{false};
  /// The final MCL estimate is on the true twin (closest_element(truth, estimate) == 0).
  bool final_on_true_twin{false};
  /// Distance of the final estimate's position to the true position [m].
  double final_pose_error_m{0};
  /// The twin the belief was put on at the trial start (TrialEvent::twin_belief), 0 otherwise.
  int start_twin{0};
  /// The first command was the right one for the estimate it was taken on: a flip that moved a wrong
  /// estimate onto the true twin, or a purge of a right one. A trial is correct when its first
  /// command was right (or there was none) and the final estimate is on the true twin.
  bool correct{false};
  /// No command within the timeout and the final estimate is on a wrong twin (Table 4.1's "failed").
  bool failed{false};
  /// The first command was not the right one (a purge of a wrong estimate, a flip of a right one, a
  /// flip onto another wrong twin).
  bool wrong_command{false};
  /// Some flip of the trial was issued while the estimate was already on the true twin.
  bool false_flip{false};
  /// A command after the first one was not right (a flip undone, a purge of a wrong estimate, ...).
  bool later_wrong_command{false};
  /// With Scenario::calibrate: the calibrated offsets minus the trial's true ones (rad, m), or empty
  /// when the calibration refused the training's data (calibration_failed, the nominal mount kept).
  std::optional<calibration::MountOffsets> calibration_error;
  /// The world's camera offsets from the nominal mount in this trial (zero in the ideal world).
  sim::CameraOffsets camera_offsets;
  bool calibration_failed{false};
  /// With Scenario::calibrate_cylinder: the fitted cylinder and the spread of the tiles' histograms
  /// between the training's places under the configured and the fitted one (TileSpread::mean), or
  /// empty when the fit refused the training's views (cylinder_fit_failed, the configured cylinder kept).
  struct CylinderFit {
    CylinderParams<double> cylinder;
    double spread_before{0}, spread_after{0};
  };
  std::optional<CylinderFit> cylinder_fit;
  bool cylinder_fit_failed{false};
  /// Frames of the trial phase that were run.
  int frames{0};
  /// The hall the trial stood in (TrialWorld::room).
  std::string room;
};

/// A per-frame observer of run_trial. It only reads: a trial with an observer gives the same
/// TrialResult as one without (tested). `image_times` are trial-phase times [s] (negative: training);
/// the frame nearest each (round(T·rate)) carries its image.
struct TrialObserver {
  std::function<void(const FrameRecord&)> on_frame;
  std::vector<double> image_times;
  /// The training frames' line pixels in FrameRecord::lines (SPL field only; drawn from their own
  /// random stream, so the trial runs the same with or without them).
  bool record_lines{false};
  /// Every n-th training frame's image in FrameRecord::view (n ≥ 1). Absent: none.
  std::optional<int> view_stride;
};

/// Runs one trial of `scenario` in the room generated from `room_seed`; every random draw derives from
/// `trial_seed`, so the same arguments give the same result. Throws InvalidArgument for a bad scenario.
TrialResult run_trial(const Scenario& scenario, std::uint64_t trial_seed, std::uint32_t room_seed);

/// As above, in an already generated world (shared, read-only, between threads).
TrialResult run_trial(const Scenario& scenario, const TrialWorld& world, std::uint64_t trial_seed);

/// As above, calling `observer.on_frame` for every frame of both phases (training and trial).
TrialResult run_trial(const Scenario& scenario, const TrialWorld& world, std::uint64_t trial_seed,
                      const TrialObserver& observer);

}  // namespace reorient::trials
