// The teammates' ball in the simulated world: the ball lies on the field, the robot sees it only in view
// and in range, the teammate's report changes once per period, the draws follow the seed, and bad
// parameters are refused by name.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cmath>
#include <cstdint>

#include "reorient/error.hpp"
#include "reorient/sim/team_ball_world.hpp"

using namespace reorient;
using Catch::Contains;

namespace {
const Eigen::Vector2d kHalf(4.5, 3.0);  // the SPL field lines' half extents
constexpr double kHalfFov = 0.53;       // the NAO's lower half field of view, rad

sim::TeamBallWorldParams exact() {
  sim::TeamBallWorldParams p;
  p.teammate_sigma_m = p.own_sigma_m = p.own_sigma_per_m = 0;
  p.miss = 0;
  return p;
}
}  // namespace

TEST_CASE("The ball lies on the field rectangle, drawn from the seed", "[sim][team_ball]") {
  rc::prop("inside the rectangle about its centre; the same seed, the same ball", [](std::uint32_t seed) {
    const Eigen::Vector2d center(0.5, -1.0);
    const sim::TeamBallWorld a({}, kHalf, center, seed), b({}, kHalf, center, seed);
    RC_ASSERT(a.ball() == b.ball());
    RC_ASSERT(std::abs(a.ball().x() - center.x()) <= kHalf.x());
    RC_ASSERT(std::abs(a.ball().y() - center.y()) <= kHalf.y());
  });
  CHECK(sim::TeamBallWorld({}, kHalf, Eigen::Vector2d::Zero(), 1).ball() !=
        sim::TeamBallWorld({}, kHalf, Eigen::Vector2d::Zero(), 2).ball());
}

TEST_CASE("The robot sees the ball where it is only when it is in view and in range", "[sim][team_ball]") {
  rc::prop("exact sightings are the ball in the robot frame; none outside the view or beyond range",
           [](std::uint32_t seed) {
             sim::TeamBallWorld w(exact(), kHalf, Eigen::Vector2d::Zero(), seed);
             const double x = *rc::gen::inRange(-400, 400) / 100.0, y = *rc::gen::inRange(-300, 300) / 100.0;
             const double theta = *rc::gen::inRange(-314, 314) / 100.0;
             const double yaw = *rc::gen::inRange(-157, 157) / 100.0;
             const Pose2d truth(x, y, theta);
             const Eigen::Vector2d local = truth.inverse() * w.ball();
             const double off = std::abs(angle_diff(std::atan2(local.y(), local.x()), yaw));
             const auto seen = w.seen_by(truth, yaw, kHalfFov);
             const bool visible = local.norm() <= 4.0 && off <= kHalfFov;
             RC_ASSERT(seen.has_value() == visible);
             if (seen) RC_ASSERT((*seen - local).norm() < 1e-12);
           });
}

TEST_CASE("The teammate reports once per period and keeps its last report in between", "[sim][team_ball]") {
  sim::TeamBallWorldParams p;
  p.report_period_s = 1.0;
  p.teammate_sigma_m = 0.2;
  sim::TeamBallWorld w(p, kHalf, Eigen::Vector2d::Zero(), 7);
  const Eigen::Vector2d first = w.teammates(0.0).at(0);
  CHECK(w.teammates(0.5).at(0) == first);
  CHECK(w.teammates(0.99).at(0) == first);
  const Eigen::Vector2d second = w.teammates(1.0).at(0);
  CHECK(second != first);
  CHECK(w.teammates(1.9).at(0) == second);
  CHECK(w.teammates(1.9).size() == 1);
  // The reports scatter about the ball with the stated σ: over 2000 reports the RMS per axis is near 0.2.
  double sq = 0;
  const int n = 2000;
  for (int k = 2; k < n + 2; ++k) sq += (w.teammates(k).at(0) - w.ball()).squaredNorm();
  CHECK(std::sqrt(sq / (2.0 * n)) == Approx(0.2).epsilon(0.08));
  const sim::TeamBallWorld exact_world(exact(), kHalf, Eigen::Vector2d::Zero(), 7);
  sim::TeamBallWorld copy = exact_world;
  CHECK(copy.teammates(3.0).at(0) == exact_world.ball());
}

TEST_CASE("A ball in view is missed about as often as the miss probability says", "[sim][team_ball]") {
  sim::TeamBallWorldParams p = exact();
  p.miss = 0.3;
  sim::TeamBallWorld w(p, kHalf, Eigen::Vector2d::Zero(), 3);
  // Stand 1 m behind the ball, facing it.
  const Pose2d truth(w.ball().x() - 1.0, w.ball().y(), 0.0);
  int seen = 0;
  for (int k = 0; k < 4000; ++k) seen += w.seen_by(truth, 0.0, kHalfFov).has_value();
  CHECK(seen / 4000.0 == Approx(0.7).margin(0.03));
}

TEST_CASE("Bad ball parameters are refused by name", "[sim][team_ball]") {
  const auto with = [](auto edit) {
    sim::TeamBallWorldParams p;
    edit(p);
    return p;
  };
  CHECK_THROWS_WITH(sim::TeamBallWorld(with([](auto& p) { p.report_period_s = 0; }), kHalf, {0, 0}, 1),
                    Contains("report_period_s"));
  CHECK_THROWS_WITH(sim::TeamBallWorld(with([](auto& p) { p.teammate_sigma_m = NAN; }), kHalf, {0, 0}, 1),
                    Contains("teammate_sigma_m"));
  CHECK_THROWS_WITH(sim::TeamBallWorld(with([](auto& p) { p.miss = 1; }), kHalf, {0, 0}, 1), Contains("miss"));
  CHECK_THROWS_WITH(sim::TeamBallWorld(with([](auto& p) { p.range_m = -1; }), kHalf, {0, 0}, 1),
                    Contains("range_m"));
  CHECK_THROWS_WITH(sim::TeamBallWorld({}, Eigen::Vector2d(0, 3), {0, 0}, 1), Contains("rectangle"));
  sim::TeamBallWorld w({}, kHalf, {0, 0}, 1);
  CHECK_THROWS_WITH(w.teammates(NAN), Contains("time"));
  CHECK_THROWS_WITH(w.seen_by(Pose2d(), NAN, kHalfFov), Contains("yaw"));
}
