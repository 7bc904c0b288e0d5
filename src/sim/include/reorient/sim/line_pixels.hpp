#pragma once
/// @file
/// The image points a vision module reports on the field lines: points along the lines every `spacing_m`
/// that the true camera sees within `max_range_m`, projected with it, with σ = `noise_px` of detection
/// noise, at most `max_points` a frame, and a fraction `false_fraction` of false points on the floor
/// part of the image (a robot's foot, a shadow edge). What a camera calibration learns from.

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "reorient/geometry/pinhole_camera.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/world/spl_field.hpp"

namespace reorient::sim {

struct LinePixelParams {
  double spacing_m{0.1};       ///< m, > 0: sampling along the lines
  double max_range_m{5.0};     ///< m, > 0: farther points are not detected
  double noise_px{1.0};        ///< px, ≥ 0: σ per axis
  int max_points{60};          ///< ≥ 1: per frame, a random subset when more are in view
  double false_fraction{0.05}; ///< in [0, 1): false points, as a fraction of the true ones

  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const;
};

/// The line pixels of one frame of the camera `truth_camera` (its extrinsics on a robot at `pose`).
/// `lines` in the world frame (e.g. calibration::field_line_segments).
std::vector<Eigen::Vector2d> line_pixels(const std::vector<LineSegment<double>>& lines, const Pose2d& pose,
                                         const CameraExtrinsicsd& truth_camera, const PinholeCamerad& camera,
                                         const LinePixelParams& params, std::mt19937& rng);

}  // namespace reorient::sim
