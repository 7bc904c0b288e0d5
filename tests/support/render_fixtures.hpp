#pragma once
// Fixtures shared by the simulator tests: the default SPL field, the field in a generated hall, render
// parameters without sensor noise, and the mean absolute difference of two frames.

#include <cstdint>

#include <opencv2/core.hpp>

#include "reorient/sim/renderer.hpp"
#include "reorient/sim/room.hpp"

namespace reorient::testing {

/// The default SPL field, built once.
inline const SplFieldModel<double>& field() {
  static const SplFieldModel<double> f;
  return f;
}

/// The default SPL field in the hall generated from `room_seed`.
inline sim::World world(std::uint32_t room_seed) { return sim::World(field(), sim::Room::generate(field(), room_seed)); }

/// Default render parameters without sensor noise, for comparisons of pixels.
inline sim::RenderParams clean() {
  sim::RenderParams p;
  p.noise_sigma = 0;
  return p;
}

/// The mean over pixels and the three channels of |a − b|, for two frames of one size and type.
inline double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / 3;
}

}  // namespace reorient::testing
