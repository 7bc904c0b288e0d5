#pragma once
/// @file
/// The picture of a map's symmetry (docs/map-analysis.md, "Partial symmetry"): the map's geometry in
/// one colour, the regions a group element leaves without a counterpart in another, the rotation centre
/// and the mirror axes. Plain data in, so the plots wing needs nothing of the map analysis'.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace reorient::plots {

struct MapDrawing {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segments;  ///< metres, map frame
  std::vector<Eigen::Vector2d> points;
  /// Regions without a counterpart: centre and diameter (metres).
  std::vector<std::pair<Eigen::Vector2d, double>> unmatched;
  std::optional<Eigen::Vector2d> center;  ///< the rotation centre (none for n = 1)
  Eigen::Vector2d axis_point{Eigen::Vector2d::Zero()};
  std::vector<double> axis_angles;  ///< mirror axes through axis_point, rad
  std::string title;
};

/// The drawing (BGR, 8 bit) at `width_px` wide, the map's bounding box with a margin, y up: geometry
/// dark green, the geometry inside an unmatched region red with the region outlined, the centre a blue
/// cross, the axes dashed blue lines. InvalidArgument for a drawing without geometry, non-finite
/// coordinates or width_px outside [200, 4000].
cv::Mat plot_map_symmetry(const MapDrawing& drawing, int width_px = 900);

}  // namespace reorient::plots
