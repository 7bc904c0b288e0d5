#pragma once
/// @file
/// FrameRecord: everything one frame of a trial did, for the plots, logs and the recorded stream.

#include <memory>
#include <optional>
#include <vector>

#include "reorient/calibration/camera_calibration.hpp"
#include "reorient/calibration/view_frame.hpp"
#include "reorient/features/room_awareness/histogram_extraction.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/plots/frame.hpp"

namespace reorient::trials {

/// The camera a run's line pixels and views were seen with, as the robot knows it: the intrinsics, the
/// nominal (configured) mount, and the field lines its vision finds (empty outside the SPL field).
struct RecordedCamera {
  PinholeCamerad camera{PinholeCamerad::nao_v4(160, 120)};
  CameraMount<double> mount;
  std::vector<LineSegment<double>> lines;
};

/// Training (pose trusted, background trained), then the trial that starts with the scenario's event.
using TrialPhase = plots::RunPhase;

/// One frame of a trial: what the plots draw (plots::Frame) and what the trial and its recorded stream
/// need besides. Filled after the controller spoke and before its command is applied, so the estimate,
/// the particles and the confidences are those the decision was taken on. Only for frames the observer
/// asked for (TrialObserver::image_times) do `image` and `projection` carry the rendered image.
struct FrameRecord : plots::Frame {
  bool fallen{false};
  bool penalised{false};
  /// The room-awareness' inputs of this frame, exactly as update() got them (a recorded stream replays
  /// them): the perceived histograms, the camera motion of the estimate, and the estimate with the
  /// training flag (decision.train_background). The true camera view is for error statistics.
  PerceivedTiles<double> perceived;
  CameraMotion<double> motion{CameraMotion<double>::stationary(CameraView<double>{})};
  CameraView<double> true_camera{};
  /// On the first frame a room-awareness instance sees (the start of training, the start of the trial),
  /// a copy of it before that frame's update: params, seed and background model. Null otherwise.
  std::shared_ptr<const RoomAwarenessd> feature_start;
  /// On the first frame of a run whose observer asks for line pixels or views: the camera they are
  /// seen with. Null otherwise.
  std::shared_ptr<const RecordedCamera> camera;
  /// A training frame's line pixels with the head readings and the pose the localization held
  /// (TrialObserver::record_lines, SPL field): a camera calibration's input.
  std::optional<calibration::LineObservationFrame> lines;
  /// Every TrialObserver::view_stride-th training frame: the image with its pose and head readings (the
  /// cylinder's calibration).
  std::optional<calibration::ViewFrame> view;
};

/// plots::record_views, and the stream's part of the same frame: the true camera (from r.truth) and the
/// perceived histograms.
void record_views(FrameRecord& r, const RoomAwarenessd& feature, const Perception<double>& seen,
                  const CameraMount<double>& mount, double head_pitch);

}  // namespace reorient::trials
