#pragma once
// The hexagonal arena of examples/maps/hexagon_arena.geojson as an exact landmark map: centre (1, 2),
// six pillars at radius 3 m and 17° (12° past a wall vertex, the hexagon being rotated by 5°), six inner
// wall corners at radius 5 − 0.2 / cos 30° m. Built by applying the group to one pillar and one corner,
// so that the map is C6-symmetric to rounding (the file's coordinates have six decimals).

#include <cmath>
#include <vector>

#include "reorient/symmetry/symmetry_group.hpp"
#include "reorient/world/landmark_map.hpp"

namespace reorient::testing {

inline SymmetryGroupd arena_group() { return SymmetryGroupd(6, Eigen::Vector2d(1.0, 2.0)); }

inline LandmarkMap<double> exact_arena(const SymmetryGroupd& g = arena_group()) {
  const double deg = pi_v<double> / 180;
  const Eigen::Vector2d c = g.center();
  const Eigen::Vector2d pillar = c + 3.0 * Eigen::Vector2d(std::cos(17 * deg), std::sin(17 * deg));
  const double r_in = 5.0 - 0.2 / std::cos(30 * deg);
  const Eigen::Vector2d corner = c + r_in * Eigen::Vector2d(std::cos(5 * deg), std::sin(5 * deg));
  std::vector<Landmark<double>> lms;
  std::vector<Eigen::Vector2d> floor;
  for (int m = 0; m < 6; ++m) lms.push_back({g.apply(m, pillar), 0});
  for (int m = 0; m < 6; ++m) {
    lms.push_back({g.apply(m, corner), 1});
    floor.push_back(g.apply(m, corner));
  }
  return LandmarkMap<double>(std::move(lms), std::move(floor), {"pillar", "corner"});
}

}  // namespace reorient::testing
