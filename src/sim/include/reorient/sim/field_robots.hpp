#pragma once
/// @file
/// Other robots on the field: team mates and opponents walking about, as in any game or lab session.
/// They stand between the camera and the walls the room-awareness learns (thesis §3.4.3: tiles behind
/// robots are not seen) and are what the robot's own perception reports as obstacles. The renderer draws
/// them as it draws World::robots (renderer.hpp).
///
/// Where they go: inside the field lines' outer rectangle, each walking at its own speed from waypoint to
/// waypoint drawn uniformly in it (a rectangle is convex, so a straight walk never leaves it). They keep
/// `clearance` from the observing robot: one that would come closer stops and draws a new waypoint, and
/// one the observer walks up to steps back, away from it, so the camera never stands inside a robot.
///
/// Determinism: one std::mt19937 seeded with `seed`, through sim::unit (random_draws.hpp); the same
/// seed and the same observer positions give the same robots.

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "reorient/sim/renderer.hpp"

namespace reorient::sim {

/// Parameters of the robots on the field. The defaults are a lab session's few robots (docs/simulator.md,
/// "Conditions").
struct FieldRobotsParams {
  int count_min{3};          ///< robots, at least (the count is drawn uniformly from [count_min, count_max])
  int count_max{5};          ///< robots, at most (≤ 100)
  double speed_min{0.1};     ///< m/s, ≥ 0: slowest walk (uniform per robot)
  double speed_max{0.3};     ///< m/s, [speed_min, 2]: fastest walk
  double clearance{0.6};     ///< m, > 0: least distance to the observing robot's centre
  RobotOccluder body{};      ///< radius and height of every robot (a NAO's by default)

  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const;
};

class FieldRobots {
 public:
  /// Robots inside the rectangle of half extents `half_extent` about `center` (the field lines' outer
  /// rectangle, or an arena's bounding box), none within clearance of `observer`. Throws
  /// InvalidArgument for bad params, a bad rectangle, or one too small to hold a robot clear of the
  /// observer.
  FieldRobots(const Eigen::Vector2d& half_extent, const Eigen::Vector2d& center, const FieldRobotsParams& params,
              std::uint32_t seed, const Eigen::Vector2d& observer);

  /// Advances every robot by dt s (finite, ≥ 0) with the observer at `observer` (see the file comment).
  void step(double dt, const Eigen::Vector2d& observer);

  /// Every robot, in a fixed order, world frame.
  const std::vector<RobotOccluder>& robots() const { return robots_; }

 private:
  Eigen::Vector2d draw_point();
  /// p moved into the rectangle shrunk by the robot's radius.
  Eigen::Vector2d clamped(const Eigen::Vector2d& p) const;

  FieldRobotsParams params_;
  std::mt19937 rng_;
  Eigen::Vector2d lo_, hi_;  ///< where a centre may be: the rectangle shrunk by the radius
  std::vector<RobotOccluder> robots_;
  std::vector<double> speed_;
  std::vector<Eigen::Vector2d> goal_;
};

}  // namespace reorient::sim
