#pragma once
/// @file
/// Percepts of an SPL robot's vision, in the robot frame: what SplSensorModel consumes.
///
/// Robot frame: origin at the robot's ground point, x forward (the torso's heading), y to the left,
/// metres and radians. The percepts are what a NAO's image processing typically reports after projecting
/// image features onto the ground plane: goal posts (as bearing and distance, because the post's foot
/// point is found reliably in the image but its distance is the least certain quantity), points on field
/// lines, line intersections with type and orientation, the centre circle's centre, and penalty marks.
///
/// The simulator that produces such percepts from a true pose is simulate_percepts() in the sim wing
/// (reorient/sim/spl_percept_simulator.hpp).

#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "reorient/world/spl_field.hpp"

namespace reorient {

/// A goal post's foot point: bearing [rad, robot frame, counter-clockwise from x] and distance [m].
template <class Scalar>
struct GoalPostPercept {
  Scalar bearing{0};
  Scalar distance{0};

  Eigen::Matrix<Scalar, 2, 1> position() const {
    using std::cos;
    using std::sin;
    return Eigen::Matrix<Scalar, 2, 1>(distance * cos(bearing), distance * sin(bearing));
  }
};

/// A point on some field line (straight or the centre circle), robot frame [m].
template <class Scalar>
struct LinePointPercept {
  Eigen::Matrix<Scalar, 2, 1> position{Eigen::Matrix<Scalar, 2, 1>::Zero()};
};

/// A line intersection: position [m], type, orientation [rad] (robot frame, same convention as
/// LineIntersection in spl_field.hpp).
template <class Scalar>
struct IntersectionPercept {
  Eigen::Matrix<Scalar, 2, 1> position{Eigen::Matrix<Scalar, 2, 1>::Zero()};
  IntersectionType type{IntersectionType::l};
  Scalar orientation{0};
};

/// The centre circle's centre, robot frame [m].
template <class Scalar>
struct CenterCirclePercept {
  Eigen::Matrix<Scalar, 2, 1> center{Eigen::Matrix<Scalar, 2, 1>::Zero()};
};

/// A penalty mark, robot frame [m].
template <class Scalar>
struct PenaltyMarkPercept {
  Eigen::Matrix<Scalar, 2, 1> position{Eigen::Matrix<Scalar, 2, 1>::Zero()};
};

/// All percepts of one camera frame. clear() keeps the vectors' capacity, so a bundle reused from frame
/// to frame does not allocate once it has grown.
template <class Scalar>
struct SplPercepts {
  std::vector<GoalPostPercept<Scalar>> goal_posts;
  std::vector<LinePointPercept<Scalar>> line_points;
  std::vector<IntersectionPercept<Scalar>> intersections;
  std::optional<CenterCirclePercept<Scalar>> center_circle;
  std::vector<PenaltyMarkPercept<Scalar>> penalty_marks;

  void clear() {
    goal_posts.clear();
    line_points.clear();
    intersections.clear();
    center_circle.reset();
    penalty_marks.clear();
  }
  bool empty() const {
    return goal_posts.empty() && line_points.empty() && intersections.empty() && !center_circle &&
           penalty_marks.empty();
  }
  std::size_t size() const {
    return goal_posts.size() + line_points.size() + intersections.size() + (center_circle ? 1 : 0) +
           penalty_marks.size();
  }
};

}  // namespace reorient
