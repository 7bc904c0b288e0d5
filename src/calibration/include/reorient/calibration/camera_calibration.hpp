#pragma once
/// @file
/// calibrate_camera(): where the camera really sits on the head, from field lines seen at poses the
/// localization is sure of (docs/calibration.md).
///
/// The estimate is four offsets from a nominal CameraMount — the camera's yaw, pitch and roll in the head
/// and the neck height — found by minimising, over every observed line pixel, its distance to the field
/// line it lies on, as the pixel's ray meets the ground under the offsets. Each residual is the signed
/// ground distance of the back-projected pixel to the infinite line through its nearest segment, scaled
/// to pixels by how far a step across that line moves in the image (so far and near points count by
/// their image error, as a reprojection error does), under a Huber loss that keeps false line points
/// from pulling. The association of pixels to segments is refreshed between solves (iterated closest
/// line); a pixel whose ray misses the ground or that lies farther than max_association_px from every
/// line is left out of that solve. The standard deviations come from ceres::Covariance at the solution.
///
/// Refused (CalibrationError, with the counts): fewer than min_frames frames or min_points associated
/// pixels, a geometry that does not determine all four offsets (the covariance is rank deficient, e.g.
/// every frame looking at the same line), a solve that does not converge (with Ceres' summary line).

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "reorient/error.hpp"
#include "reorient/geometry/camera_mount.hpp"
#include "reorient/geometry/pinhole_camera.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/world/spl_field.hpp"

namespace reorient::calibration {

/// One frame: where the robot stood (a pose the localization is sure of, world frame), its head joint
/// readings, and the image points its vision found on field lines (pixel coordinates, any order).
struct LineObservationFrame {
  Pose2d pose;
  double head_yaw{0}, head_pitch{0};  ///< rad, the readings
  std::vector<Eigen::Vector2d> pixels;
};

/// Each frame's body may stand turned from where the frame says: the localization's heading error and the
/// head reading's (yaw), the torso's sway while walking (pitch, roll). With this section every frame gets
/// its own turn about the robot's ground point, estimated with the offsets under a zero-mean prior of
/// these σ; the offsets are what all frames share.
struct BodyTurnParams {
  double yaw_sigma{0.03};    ///< rad, > 0: a localization's heading error and a lagging head reading
  /// rad, > 0: small, since a free tilt per frame trades the shared pitch for the neck height
  /// (docs/calibration.md, "In the trials")
  double tilt_sigma{0.005};
};

/// Each frame's body may stand elsewhere than the frame says: the localization's position error (a walking
/// robot's estimate trails and scatters by centimetres). With this section every frame gets its own shift
/// on the ground, estimated with the offsets under a zero-mean prior of this σ per axis (docs/calibration.md).
struct BodyShiftParams {
  double sigma{0.05};  ///< m, > 0
};

/// The neck height as the robot's kinematics know it: the estimated offset from the nominal height under
/// a zero-mean prior of this σ. For a walking training, whose stance and sway let the neck height trade
/// against the shared pitch (docs/calibration.md, "In the trials"); a standing robot's lines determine it.
struct NeckHeightPrior {
  double sigma{0.005};  ///< m, > 0
};

/// Where the local solve starts: a grid over the camera's yaw and pitch offsets, the point whose
/// nearest-line association leaves the least truncated pixel distance (camera_calibration.cpp). The
/// iterated closest line converges only from offsets whose association is mostly right; a camera pitched
/// a few degrees further than nominal moves its far ground points by metres and past the range, and the
/// solve from the nominal mount then settles on a wrong association (docs/calibration.md).
struct InitialSearchParams {
  double yaw_range{0.07};    ///< rad, in [0, 0.5): the grid spans ±yaw_range about the nominal yaw
  double pitch_range{0.16};  ///< rad, in [0, 0.5): ±pitch_range about the nominal pitch
  double step{0.0175};       ///< rad, > 1e-4: grid spacing (1°: within the local solve's reach)
  int max_frames{30};        ///< ≥ 1: the search scores at most about this many frames, evenly spread
};

struct CameraCalibrationParams {
  double huber_px{2.0};           ///< px, > 0: residuals beyond it count linearly (false line points)
  double max_association_px{25};  ///< px, > 0: farther from every line a pixel is not used in a solve
  double max_range_m{7.0};        ///< m, > 0: pixels whose ground point is farther are not used (grazing rays)
  int association_rounds{6};      ///< ≥ 1: solves, each after re-associating pixels to lines
  int min_frames{20};             ///< ≥ 1
  int min_points{300};            ///< ≥ 1: associated pixels over all frames in the last round
  /// rad (m for the neck): a standard deviation above this means the data do not determine the offset
  double max_std{0.02};
  /// Absent: the frames' bodies stand as the frames say (a standing robot with a good localization).
  std::optional<BodyTurnParams> body_turn;
  /// Absent: the frames' bodies stand where the frames say.
  std::optional<BodyShiftParams> body_shift;
  /// Absent: the solve starts at the nominal mount.
  std::optional<InitialSearchParams> initial_search{InitialSearchParams{}};
  /// Absent: the neck height is estimated from the lines alone.
  std::optional<NeckHeightPrior> neck_height_prior;

  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const;
};

/// Offsets from a nominal mount (CameraMountOffsets: rad, m).
using MountOffsets = CameraMountOffsets<double>;

struct CameraCalibration {
  CameraMount<double> mount;  ///< the nominal mount with `offsets` added
  MountOffsets offsets;       ///< the estimate
  MountOffsets std;           ///< its standard deviations (ceres::Covariance)
  int frames_used{0};         ///< frames with at least one associated pixel in the last round
  int points_used{0};         ///< associated pixels in the last round
  double rms_px{0};           ///< RMS of the final residuals over the associated pixels
  std::string summary;        ///< Ceres' one-line report of the last solve
};

/// A calibration that cannot be trusted or cannot be computed; the message says why, with the counts.
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The straight field lines and the centre circle (as `circle_segments` chords) of `field`.
std::vector<LineSegment<double>> field_line_segments(const SplFieldModel<double>& field, int circle_segments = 32);

/// The mount of the frames' camera: `nominal` plus the estimated offsets. `lines` in the world frame.
/// Throws InvalidArgument for bad params, a bad camera or nominal mount, no lines, or non-finite input
/// (naming the frame); CalibrationError as in the file comment.
CameraCalibration calibrate_camera(const std::vector<LineObservationFrame>& frames,
                                   const std::vector<LineSegment<double>>& lines, const CameraMount<double>& nominal,
                                   const PinholeCamerad& camera, const CameraCalibrationParams& params = {});

}  // namespace reorient::calibration
