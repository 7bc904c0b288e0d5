#include "reorient/sim/line_pixels.hpp"

#include <algorithm>
#include <cmath>

#include "reorient/error.hpp"
#include "reorient/sim/random_draws.hpp"

namespace reorient::sim {

void LinePixelParams::validate() const {
  using std::isfinite;
  REORIENT_CHECK(isfinite(spacing_m) && spacing_m > 0, "LinePixelParams: spacing_m must be > 0 m, got ", spacing_m);
  REORIENT_CHECK(isfinite(max_range_m) && max_range_m > 0, "LinePixelParams: max_range_m must be > 0 m, got ",
                 max_range_m);
  REORIENT_CHECK(isfinite(noise_px) && noise_px >= 0, "LinePixelParams: noise_px must be >= 0, got ", noise_px);
  REORIENT_CHECK(max_points >= 1, "LinePixelParams: max_points must be >= 1, got ", max_points);
  REORIENT_CHECK(isfinite(false_fraction) && false_fraction >= 0 && false_fraction < 1,
                 "LinePixelParams: false_fraction must be in [0, 1), got ", false_fraction);
}

std::vector<Eigen::Vector2d> line_pixels(const std::vector<LineSegment<double>>& lines, const Pose2d& pose,
                                         const CameraExtrinsicsd& truth_camera, const PinholeCamerad& camera,
                                         const LinePixelParams& p, std::mt19937& rng) {
  p.validate();
  std::vector<Eigen::Vector2d> seen;
  const Pose2d to_robot = pose.inverse();
  const Eigen::Vector2d c = truth_camera.center_in_robot().head<2>();
  for (const auto& s : lines) {
    const double len = (s.b - s.a).norm();
    const int n = std::max(1, static_cast<int>(std::floor(len / p.spacing_m)));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d r = to_robot * (s.a + (s.b - s.a) * (double(k) / n));
      if ((r - c).norm() > p.max_range_m) continue;
      const auto uv = camera.project(truth_camera.robot_to_camera() * Eigen::Vector3d(r.x(), r.y(), 0.0));
      if (uv && camera.contains(*uv)) seen.push_back(*uv);
    }
  }
  // A random subset of at most max_points (partial Fisher–Yates on the raw draws).
  const std::size_t keep = std::min<std::size_t>(seen.size(), static_cast<std::size_t>(p.max_points));
  for (std::size_t i = 0; i < keep; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(unit(rng) * double(seen.size() - i));
    std::swap(seen[i], seen[std::min(j, seen.size() - 1)]);
  }
  seen.resize(keep);
  for (auto& uv : seen) uv += p.noise_px * Eigen::Vector2d(normal(rng), normal(rng));
  // False points anywhere below the image's middle row, where the floor is.
  const int false_points = static_cast<int>(std::lround(p.false_fraction * double(keep)));
  for (int k = 0; k < false_points; ++k)
    seen.emplace_back(unit(rng) * camera.width(), (0.5 + 0.5 * unit(rng)) * camera.height());
  return seen;
}

}  // namespace reorient::sim
