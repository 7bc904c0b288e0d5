#pragma once
/// @file
/// Range–bearing observations of the point landmarks of a LandmarkMap (reorient/world/landmark_map.hpp),
/// in the robot frame: what LandmarkSensorModel consumes.
///
/// Robot frame as in spl_percepts.hpp: origin at the robot's ground point, x forward, y left, metres and
/// radians, bearings counter-clockwise from x. The simulator that produces such observations from a true
/// pose is simulate_landmark_percepts() in the sim wing (reorient/sim/landmark_percept_simulator.hpp).

#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "reorient/error.hpp"

namespace reorient {

/// One observation: the class of the landmark, its range [m] and bearing [rad] in the robot frame.
template <class Scalar>
struct LandmarkPercept {
  int label{0};
  Scalar range{0};
  Scalar bearing{0};

  Eigen::Matrix<Scalar, 2, 1> position() const {
    using std::cos;
    using std::sin;
    return Eigen::Matrix<Scalar, 2, 1>(range * cos(bearing), range * sin(bearing));
  }
};

/// All observations of one camera frame, in the simulator's deterministic order (map order, then false
/// positives). clear() keeps the capacity.
template <class Scalar>
struct LandmarkPercepts {
  std::vector<LandmarkPercept<Scalar>> observations;

  void clear() { observations.clear(); }
  bool empty() const { return observations.empty(); }
  std::size_t size() const { return observations.size(); }

  /// Throws InvalidArgument naming the observation and field (label < 0, range not finite or < 0,
  /// bearing not finite).
  void validate() const {
    using std::isfinite;
    for (std::size_t i = 0; i < observations.size(); ++i) {
      const auto& o = observations[i];
      REORIENT_CHECK(o.label >= 0, "LandmarkPercepts: observation ", i, " label must be >= 0, got ", o.label);
      REORIENT_CHECK(isfinite(o.range) && o.range >= Scalar(0), "LandmarkPercepts: observation ", i,
                     " range must be finite and >= 0, got ", o.range);
      REORIENT_CHECK(isfinite(o.bearing), "LandmarkPercepts: observation ", i, " bearing must be finite, got ",
                     o.bearing);
    }
  }
};

}  // namespace reorient
