#pragma once
/// @file
/// What the plots draw of one frame of a reorienting localization: a Frame, and the functions that fill
/// it from a ReorientingLocalization cycle and its room-awareness. The SPL/NAO demo and the trials
/// (trials::FrameRecord adds what a trial and its recorded stream need) both fill one per frame.

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/enum_names.hpp"
#include "reorient/behaviour/reorientation_controller.hpp"
#include "reorient/behaviour/reorienting_localization.hpp"
#include "reorient/belief/particle_traits.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/histogram_extraction.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/features/room_awareness/tile_projection.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/geometry/pose2.hpp"

namespace reorient::plots {

/// The two phases of a run (thesis §4.3): training, with the pose trusted and the background trained,
/// then the trial, which starts with the event under test.
enum class RunPhase { training, trial };

}  // namespace reorient::plots

namespace reorient {
/// "training" or "trial" (plot captions, history.csv).
template <>
struct EnumNames<plots::RunPhase> {
  static constexpr std::array<std::pair<const char*, plots::RunPhase>, 2> values{{
    {"training", plots::RunPhase::training},
    {"trial", plots::RunPhase::trial},
  }};
};
}  // namespace reorient

namespace reorient::plots {

/// One frame as the plots draw it. The plot functions read the fields their doc comments name; the
/// particles, view points and image are only needed for the frames that are drawn.
struct Frame {
  int frame{0};  ///< 0-based over the whole run, training frames first
  RunPhase phase{RunPhase::training};
  /// Seconds from the start of the trial phase (negative during training), the time axis of Fig. 3.23.
  double time{0};
  double head_yaw{0};
  Pose2d truth;
  Pose2d estimate;  ///< MCL estimate (largest cluster) the decision was taken on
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
  /// MCL particles after this frame's step and command.
  std::vector<Particled> mcl_particles;
  /// The rendered BGR image (the camera's own resolution) and the tiles as the estimate projects them
  /// into it (Fig. 3.8 / 3.22b); empty for frames that are not drawn.
  cv::Mat image;
  TileProjection<double> projection;
};

/// Fills the fields one ReorientingLocalization cycle decides: the estimate, the fused confidences, the
/// decision, and in decision.train_background whether the cycle trained the background.
void record_cycle(Frame& r, const LocalizationCycle<double>& c);

/// Fills the room-awareness part of `r` from the feature after its update and this frame's perception:
/// view particles, the expected view points of r.estimate and its twins, the true camera's view point
/// (from r.truth), the confidence window, the perceived tiles. Uses r.estimate, r.truth, r.head_yaw.
void record_views(Frame& r, const RoomAwarenessd& feature, const Perception<double>& seen,
                  const CameraMount<double>& mount, double head_pitch);

/// The fields the confidence history and history.csv use (frame, phase, time, head yaw, truth,
/// estimate, confidences, decision): a run's history need not hold thousands of frames of particles.
Frame history_entry(const Frame& r);

}  // namespace reorient::plots
