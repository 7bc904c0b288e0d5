// Robots on the field: they stay inside the lines and clear of the observing robot whatever it does, walk
// at their own speeds, are deterministic per seed, refuse bad parameters by name, and are what the
// perception detects as obstacles within range.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "reorient/error.hpp"
#include "reorient/sim/field_robots.hpp"
#include "reorient/sim/people.hpp"
#include "reorient/sim/random_draws.hpp"

using namespace reorient;
using Catch::Contains;

namespace {

const Eigen::Vector2d kHalf(4.5, 3.0);  // the SPL field lines' half extents

bool inside(const sim::RobotOccluder& r) {
  constexpr double eps = 1e-9;
  return std::abs(r.center.x()) <= kHalf.x() - r.radius + eps && std::abs(r.center.y()) <= kHalf.y() - r.radius + eps;
}

}  // namespace

TEST_CASE("field robots keep inside the lines and clear of an observer that walks anywhere", "[sim][field_robots]") {
  rc::prop("invariants over a random observer walk", [](std::uint32_t seed) {
    sim::FieldRobotsParams p;
    std::mt19937 walk(seed);
    Eigen::Vector2d observer(-1.5, -2.0);
    sim::FieldRobots robots(kHalf, Eigen::Vector2d::Zero(), p, seed, observer);
    const auto n = robots.robots().size();
    RC_ASSERT(n >= static_cast<std::size_t>(p.count_min));
    RC_ASSERT(n <= static_cast<std::size_t>(p.count_max));
    for (const auto& r : robots.robots()) RC_ASSERT((r.center - observer).norm() >= p.clearance - 1e-9);
    for (int k = 0; k < 300; ++k) {
      // The observer walks at up to 0.3 m/s in a random direction, within the field.
      const double a = 2 * M_PI * sim::unit(walk);
      observer = (observer + 0.03 * Eigen::Vector2d(std::cos(a), std::sin(a))).cwiseMax(-kHalf).cwiseMin(kHalf);
      const std::vector<sim::RobotOccluder> before = robots.robots();
      robots.step(0.1, observer);
      for (std::size_t i = 0; i < n; ++i) {
        const auto& r = robots.robots()[i];
        RC_ASSERT(inside(r));
        // A robot never comes closer than the clearance; one the observer closes in on backs off to it
        // (unless a line stops it).
        RC_ASSERT((r.center - observer).norm() >= p.clearance - 1e-9 || !inside(sim::RobotOccluder{
                      r.center + 1e-6 * (r.center - observer).normalized(), r.radius, r.height}));
        const double moved = (r.center - before[i].center).norm();
        RC_ASSERT(moved <= std::max(p.speed_max * 0.1, p.clearance) + 1e-9);
      }
    }
  });
}

TEST_CASE("field robots walk, each at its speed, and the same seed gives the same robots", "[sim][field_robots]") {
  sim::FieldRobotsParams p;
  const Eigen::Vector2d observer(-1.5, -2.0);
  sim::FieldRobots a(kHalf, Eigen::Vector2d::Zero(), p, 7, observer), b(kHalf, Eigen::Vector2d::Zero(), p, 7, observer);
  const std::vector<sim::RobotOccluder> start = a.robots();
  for (int k = 0; k < 100; ++k) {
    a.step(0.1, observer);
    b.step(0.1, observer);
  }
  REQUIRE(a.robots().size() == b.robots().size());
  double travelled = 0;
  for (std::size_t i = 0; i < a.robots().size(); ++i) {
    CHECK(a.robots()[i].center == b.robots()[i].center);
    travelled += (a.robots()[i].center - start[i].center).norm();
  }
  // 10 s at ≥ 0.1 m/s each: every robot got somewhere (waypoints may turn it back, not keep it home).
  CHECK(travelled > 0.2 * static_cast<double>(a.robots().size()));
  sim::FieldRobots c(kHalf, Eigen::Vector2d::Zero(), p, 8, observer);
  bool differs = c.robots().size() != start.size();
  for (std::size_t i = 0; !differs && i < start.size(); ++i) differs = c.robots()[i].center != start[i].center;
  CHECK(differs);
}

TEST_CASE("field robots refuse bad parameters by name", "[sim][field_robots]") {
  const Eigen::Vector2d o(0, 0);
  sim::FieldRobotsParams p;
  p.count_min = 6;
  p.count_max = 5;
  CHECK_THROWS_WITH(sim::FieldRobots(kHalf, o, p, 1, o), Contains("count_min"));
  p = {};
  p.speed_max = std::nan("");
  CHECK_THROWS_WITH(sim::FieldRobots(kHalf, o, p, 1, o), Contains("speed_max"));
  p = {};
  p.clearance = 0.1;  // less than a robot's radius
  CHECK_THROWS_WITH(sim::FieldRobots(kHalf, o, p, 1, o), Contains("body.radius"));
  p = {};
  CHECK_THROWS_WITH(sim::FieldRobots(Eigen::Vector2d(0.5, 3), o, p, 1, o), Contains("rectangle"));
  sim::FieldRobots ok(kHalf, o, p, 1, o);
  CHECK_THROWS_WITH(ok.step(-0.1, o), Contains("dt"));
  CHECK_THROWS_WITH(ok.step(0.1, Eigen::Vector2d(std::nan(""), 0)), Contains("observer"));
}

TEST_CASE("the robots within range are the obstacles, in the robot's frame", "[sim][field_robots]") {
  std::vector<sim::RobotOccluder> robots(2);
  robots[0].center = Eigen::Vector2d(1, 2);  // 2 m in front of a robot at (1, 0) facing +y
  robots[1].center = Eigen::Vector2d(1, 7);  // 7 m: out of range
  std::vector<ObstacleDisc<double>> out;
  sim::detect_obstacles(robots, Pose2d(1, 0, M_PI / 2), 4.0, out);
  REQUIRE(out.size() == 1);
  CHECK(out[0].center.x() == Approx(2).margin(1e-12));
  CHECK(out[0].center.y() == Approx(0).margin(1e-12));
  CHECK(out[0].radius == Approx(robots[0].radius + 0.1));
  CHECK(out[0].height == robots[0].height);
}
