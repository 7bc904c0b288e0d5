#pragma once
/// @file
/// run_trial(): one closed-loop reorientation trial (thesis §4.3). See docs/trials.md.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/behaviour/reorientation_controller.hpp"
#include "reorient/belief/particle_traits.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/histogram_extraction.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/features/room_awareness/tile_projection.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/sim/renderer.hpp"
#include "reorient/trials/scenario.hpp"
#include "reorient/world/landmark_map.hpp"

namespace reorient::trials {

/// What one trial ended with. Times are counted from the start of the trial phase (after training).
struct TrialResult {
  std::uint64_t seed{0};
  /// The first reorientation command of the trial phase (none: no command before the timeout).
  ReorientationCommand first_command{ReorientationCommand::none};
  std::optional<double> time_to_command_s;
  /// Whether the MCL estimate was on the true reflection when the first command was issued, and after it.
  bool estimate_right_at_command{false};
  bool estimate_right_after_command{false};
  /// The final MCL estimate is on the true reflection (closest_element(truth, estimate) == 0).
  bool final_on_true_reflection{false};
  /// Distance of the final estimate's position to the true position [m].
  double final_pose_error_m{0};
  /// The twin the belief was put on at the trial start (TrialEvent::twin_belief), 0 otherwise.
  int start_twin{0};
  /// The first command was the right one for the estimate it was taken on: a flip that moved a wrong
  /// estimate onto the true reflection, or a purge of a right one. A trial is correct when its first
  /// command was right (or there was none) and the final estimate is on the true reflection.
  bool correct{false};
  /// No command within the timeout and the final estimate is on a wrong twin (Table 4.1's "failed").
  bool failed{false};
  /// The first command was not the right one (a purge of a wrong estimate, a flip of a right one, a
  /// flip onto another wrong twin).
  bool wrong_command{false};
  /// Some flip of the trial was issued while the estimate was already on the true reflection.
  bool false_flip{false};
  /// Frames of the trial phase that were run.
  int frames{0};
};

enum class TrialPhase { training, trial };

/// Everything one frame of a trial did, for plots and logs (`reorient simulate`). Filled after the
/// controller spoke and before its command is applied, so the estimate, the particles and the
/// confidences are those the decision was taken on.
struct FrameRecord {
  int frame{0};  ///< 0-based over the whole run, training frames first
  TrialPhase phase{TrialPhase::training};
  /// Seconds from the start of the trial phase (negative during training), the time axis of Fig. 3.23.
  double time{0};
  double head_yaw{0};
  Pose2d truth;
  Pose2d estimate;  ///< MCL estimate (largest cluster) the decision was taken on
  bool fallen{false};
  bool penalised{false};
  /// Fused evidence c_0 … c_{n−1} about the estimate's twins (m = 0: the estimate itself).
  std::vector<double> confidence;
  bool evidence_available{false};
  /// The controller's decision (training phase: none, train_background true — the pose is trusted).
  ReorientationDecision decision;
  /// View filter particles (polar angle, height, tile, weight) after this frame's update (Fig. 3.22a).
  std::vector<ViewParticle<double>> view_particles;
  /// Expected view point θ_m of each twin of the estimate (m = 0: the estimate), empty when the camera
  /// is outside the cylinder; and the true camera's view point.
  std::vector<WallPoint<double>> expected_views;
  std::optional<WallPoint<double>> true_view;
  /// Half-width of the view-confidence window about each θ_m [rad].
  double confidence_window{0};
  /// Tiles whose histograms were perceived this frame.
  std::vector<int> perceived_tiles;
  /// The room-awareness' inputs of this frame, exactly as update() got them (a recorded stream replays
  /// them): the perceived histograms, the camera motion of the estimate, and the estimate (above) with
  /// the training flag (decision.train_background). The true camera view is for error statistics.
  PerceivedTiles<double> perceived;
  CameraMotion<double> motion{CameraMotion<double>::stationary(CameraView<double>{})};
  CameraView<double> true_camera{};
  /// On the first frame a room-awareness instance sees (the start of training, the start of the trial),
  /// a copy of it before that frame's update: params, seed and background model. Null otherwise.
  std::shared_ptr<const RoomAwarenessd> feature_start;
  /// MCL particles after this frame's step and command.
  std::vector<Particled> mcl_particles;
  /// Only for frames the observer asked for: the rendered BGR image (the camera's own resolution) and
  /// the tiles as the estimate projects them into it (Fig. 3.8 / 3.22b). Empty otherwise.
  cv::Mat image;
  TileProjection<double> projection;
};

/// A per-frame observer of run_trial. It only reads: a trial with an observer gives the same
/// TrialResult as one without (tested). `image_times` are trial-phase times [s] (negative: training);
/// the frame nearest each (round(T·rate)) carries its image.
struct TrialObserver {
  std::function<void(const FrameRecord&)> on_frame;
  std::vector<double> image_times;
};

/// What a trial runs in: the rendered world, the map's symmetry group, the cylinder the room-awareness
/// uses about the symmetry centre, and for the arena the landmark map of its localization.
struct TrialWorld {
  std::string name;  ///< Scenario::world
  sim::World world;
  SymmetryGroupd group;
  CylinderParams<double> cylinder;
  std::shared_ptr<const LandmarkMap<double>> landmarks;  ///< arena worlds only
};

/// The world of `scenario.world` with the room of `room_seed`. The SPL field uses the thesis' cylinder
/// (r = 4 m, 2 × 26 tiles, about the centre); the hexagonal arena, read from
/// examples/maps/hexagon_arena.geojson and analysed for its group, uses 2 × 24 tiles (columns must be a
/// multiple of n = 6) of r = 4 m about its centre.
TrialWorld make_world(const Scenario& scenario, std::uint32_t room_seed);

/// Runs one trial of `scenario` in the room generated from `room_seed`; every random draw derives from
/// `trial_seed`, so the same arguments give the same result. Throws InvalidArgument for a bad scenario.
TrialResult run_trial(const Scenario& scenario, std::uint64_t trial_seed, std::uint32_t room_seed);

/// As above, in an already generated world (shared, read-only, between threads).
TrialResult run_trial(const Scenario& scenario, const TrialWorld& world, std::uint64_t trial_seed);

/// As above, calling `observer.on_frame` for every frame of both phases (training and trial).
TrialResult run_trial(const Scenario& scenario, const TrialWorld& world, std::uint64_t trial_seed,
                      const TrialObserver& observer);

/// Fills the room-awareness part of `r` from the feature after its update and this frame's perception:
/// view particles, the expected view points of r.estimate and its twins, the true camera (from r.truth)
/// and its view point, the confidence window, the perceived tiles. Uses r.estimate, r.truth, r.head_yaw.
void record_views(FrameRecord& r, const RoomAwarenessd& feature, const Perception<double>& seen,
                  const CameraMount<double>& mount, double head_pitch);

const char* to_string(ReorientationCommand c);

}  // namespace reorient::trials
