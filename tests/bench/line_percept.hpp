#pragma once
// The field-line percept of the MCL step benchmarks (tests/bench/mcl_bench.cpp and the MRPT peer's,
// examples/peers/mrpt/bench.cpp): the same 60 points for both filters.

#include <random>

#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/world/spl_field.hpp"

namespace reorient::bench {

/// The robot on the sideline facing the field, where the trials' standing scenarios start.
inline const Pose2d kTruth(-1.5, -2.0, 1.5707963267948966);

/// 60 points drawn along the field's straight lines within 4 m of the robot, in its frame, each moved by
/// 3 cm of normal noise per axis.
inline SplPercepts<double> line_percept(const SplFieldModel<double>& field) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> along(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.03);
  std::uniform_int_distribution<std::size_t> which(0, field.lines().size() - 1);
  SplPercepts<double> z;
  while (z.line_points.size() < 60) {
    const auto& line = field.lines()[which(rng)];
    const Eigen::Vector2d p = line.a + along(rng) * (line.b - line.a);
    if ((p - kTruth.translation()).norm() > 4.0) continue;
    LinePointPercept<double> lp;
    lp.position = kTruth.inverse() * p + Eigen::Vector2d(noise(rng), noise(rng));
    z.line_points.push_back(lp);
  }
  return z;
}

}  // namespace reorient::bench
