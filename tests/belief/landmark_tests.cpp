// The landmark sensor model in the hexagonal arena: C6 equivariance of the likelihood, sensor-resetting
// candidates (the true pose and its five twins), closed-loop tracking, and the errors on bad input.
#include <catch2/catch.hpp>
#include <rapidcheck.h>

#include <cmath>
#include <optional>
#include <random>
#include <string>

#include "belief/landmark_arena.hpp"
#include "belief/mcl_walk.hpp"
#include "reorient/belief/mcl/landmark_sensor_model.hpp"
#include "reorient/sim/landmark_percept_simulator.hpp"
#include "support/generators.hpp"

using namespace reorient;
using namespace reorient::testing;

namespace {

using LandmarkMcl = MonteCarloLocalization<double, OdometryMotionModel<double>, LandmarkSensorModel<double>>;

/// A pose uniformly in a disc of radius `r` about the arena centre with any heading.
rc::Gen<Pose2d> pose_in_arena(double r) {
  return rc::gen::apply(
      [r](double u, double a, double th) {
        const double rr = r * std::sqrt(u);
        return Pose2d(1.0 + rr * std::cos(a), 2.0 + rr * std::sin(a), th);
      },
      scalar_in<double>(0, 1), scalar_in<double>(-pi_v<double>, pi_v<double>), scalar_in<double>(-4, 4));
}

bool near(const Pose2d& a, const Pose2d& b) {
  return (a.translation() - b.translation()).norm() < 0.01 && std::abs(angle_diff(a.heading(), b.heading())) < 0.01;
}

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

TEST_CASE("LandmarkMap: floor containment and classes of the exact arena", "[landmark]") {
  const auto map = exact_arena();
  CHECK(map.landmarks().size() == 12);
  CHECK(map.class_count() == 2);
  CHECK(map.contains(Eigen::Vector2d(1, 2)));
  CHECK(map.contains(Eigen::Vector2d(1 + 4.5, 2)));
  CHECK_FALSE(map.contains(Eigen::Vector2d(1 + 4.8, 2)));
  CHECK_FALSE(map.contains(Eigen::Vector2d(std::nan(""), 2)));
  CHECK(LandmarkMap<double>::signed_area(map.floor()) > 0);
}

TEST_CASE("simulate_landmark_percepts: noiseless observations are exact and in view", "[landmark]") {
  const auto map = exact_arena();
  std::mt19937 rng(3);
  const Pose2d truth(1.0, 2.0, 17 * pi_v<double> / 180);  // facing pillar 0 from the centre
  const auto z = simulate_landmark_percepts(map, truth, LandmarkNoise<double>::noiseless(), rng);
  REQUIRE(z.size() >= 1);
  bool pillar_ahead = false;
  for (const auto& o : z.observations) {
    CHECK(std::abs(o.bearing) <= nao_v4_half_fov<double> + 1e-12);
    if (o.label == 0 && std::abs(o.range - 3.0) < 1e-9 && std::abs(o.bearing) < 1e-9) pillar_ahead = true;
  }
  CHECK(pillar_ahead);
  // Same seed, same frame.
  std::mt19937 a(11), b(11);
  const LandmarkNoise<double> noise;
  const auto za = simulate_landmark_percepts(map, truth, noise, a, 0.3);
  const auto zb = simulate_landmark_percepts(map, truth, noise, b, 0.3);
  REQUIRE(za.size() == zb.size());
  for (std::size_t i = 0; i < za.size(); ++i) {
    CHECK(za.observations[i].range == zb.observations[i].range);
    CHECK(za.observations[i].bearing == zb.observations[i].bearing);
  }
}

TEST_CASE("LandmarkSensorModel: the likelihood is invariant under the arena's C6 group", "[landmark][property]") {
  const auto group = arena_group();
  const LandmarkSensorModel<double> model(exact_arena(group));
  const bool ok = rc::check("log_likelihood(g_m P, z) == log_likelihood(P, z)", [&] {
    const Pose2d truth = *pose_in_arena(4.0);
    const Pose2d p = *pose_in_arena(6.0);
    const double head_yaw = *scalar_in<double>(-1.5, 1.5);
    const int m = *rc::gen::inRange(1, 6);
    const unsigned seed = *rc::gen::arbitrary<unsigned>();
    std::mt19937 rng(seed);
    const auto z = simulate_landmark_percepts(model.map(), truth, LandmarkNoise<double>(), rng, head_yaw);
    const double l0 = model.log_likelihood(p, z);
    const double lm = model.log_likelihood(group.apply(m, p), z);
    RC_ASSERT(std::isfinite(l0));
    RC_ASSERT(std::abs(lm - l0) <= 1e-9);
  });
  CHECK(ok);
}

TEST_CASE("LandmarkSensorModel: candidates from noiseless percepts hold the true pose and its five twins",
          "[landmark]") {
  const auto group = arena_group();
  const LandmarkSensorModel<double> model(exact_arena(group));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int tried = 0;
  for (int k = 0; k < 200 && tried < 40; ++k) {
    const double rr = 3.8 * std::sqrt(u(rng)), a = 2 * pi_v<double> * u(rng);
    const Pose2d truth(1 + rr * std::cos(a), 2 + rr * std::sin(a), pi_v<double> * (2 * u(rng) - 1));
    const double yaw = 2 * u(rng) - 1;
    const auto z = simulate_landmark_percepts(model.map(), truth, LandmarkNoise<double>::noiseless(), rng, yaw);
    // Candidates need two observations at least min_pair_separation apart.
    bool usable = false;
    for (std::size_t i = 0; i < z.size(); ++i)
      for (std::size_t j = i + 1; j < z.size(); ++j)
        if ((z.observations[i].position() - z.observations[j].position()).norm() >= 0.5) usable = true;
    if (!usable) continue;
    ++tried;
    std::vector<Pose2d> cands;
    model.candidate_poses(z, cands);
    CHECK(cands.size() <= model.params().max_candidates);
    for (int m = 0; m < 6; ++m) {
      const Pose2d twin = group.apply(m, truth);
      bool found = false;
      for (const auto& c : cands) found = found || near(c, twin);
      INFO("pose (" << truth.x() << ", " << truth.y() << ", " << truth.heading() << "), twin " << m << ", "
                    << cands.size() << " candidates");
      CHECK(found);
    }
  }
  CHECK(tried >= 20);
}

TEST_CASE("LandmarkSensorModel: MCL tracks a robot walking a circle in the arena for 30 s", "[landmark]") {
  const auto group = arena_group();
  std::mt19937 rng(42);
  LandmarkMcl mcl(OdometryMotionModel<double>(), LandmarkSensorModel<double>(exact_arena(group)), group);
  WalkingRobot<double> robot;
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * pi_v<double> * k / 12;
    robot.waypoints.emplace_back(1 + 1.8 * std::cos(a), 2 + 1.8 * std::sin(a));
  }
  robot.pose = Pose2d(1 + 1.8, 2.0, pi_v<double> / 2);
  mcl.initialize_around(robot.pose, 0.1, 0.1, rng);
  Pose2d estimate = mcl.estimate().pose;
  // Tracking: injected hypotheses go to the twin nearest the current estimate.
  mcl.set_injection_hook([&](const Pose2d& p) -> std::optional<int> { return group.closest_element(p, estimate); });
  LandmarkPercepts<double> z;
  double worst = 0;
  for (int k = 0; k < 300; ++k) {
    const Pose2d delta = robot.move();
    simulate_landmark_percepts(mcl.sensor_model().map(), robot.pose, LandmarkNoise<double>(), rng, z,
                               robot.head_yaw());
    mcl.step(noisy_odometry(delta, rng), z, rng);
    estimate = mcl.estimate().pose;
    if (k >= 50) worst = std::max(worst, (estimate.translation() - robot.pose.translation()).norm());
  }
  const double err = (estimate.translation() - robot.pose.translation()).norm();
  // The time per step is measured by reorient_bench (BM_LandmarkMclStep, arena_bench.cpp).
  WARN("landmark MCL, 300 particles: final error " << err << " m, worst after 5 s " << worst << " m");
  CHECK(err < 0.1);
  CHECK(std::abs(angle_diff(estimate.heading(), robot.pose.heading())) < 0.1);
  CHECK(worst < 0.5);
}

TEST_CASE("Landmark model: bad input throws naming the field", "[landmark]") {
  const auto map = exact_arena();
  const LandmarkSensorModel<double> model(map);
  LandmarkPercepts<double> z;
  z.observations.push_back({0, std::nan(""), 0.1});
  CHECK_THAT(message_of([&] { model.log_likelihood(Pose2d(1, 2, 0), z); }), Catch::Contains("range"));
  std::vector<Pose2d> out;
  CHECK_THAT(message_of([&] { model.candidate_poses(z, out); }), Catch::Contains("range"));
  z.observations[0] = {0, 1.0, std::numeric_limits<double>::infinity()};
  CHECK_THAT(message_of([&] { model.log_likelihood(Pose2d(1, 2, 0), z); }), Catch::Contains("bearing"));

  CHECK_THAT(message_of([] { LandmarkSensorModel<double> m{LandmarkMap<double>()}; }), Catch::Contains("landmarks"));
  CHECK_THAT(message_of([] {
               LandmarkMap<double>({}, {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)});
             }),
             Catch::Contains("landmarks must not be empty"));
  CHECK_THAT(message_of([] { LandmarkMap<double>({{Eigen::Vector2d(0, 0), 0}}, {Eigen::Vector2d(0, 0)}); }),
             Catch::Contains("floor"));

  LandmarkNoise<double> noise;
  noise.range_noise_ratio = -0.1;
  std::mt19937 rng(1);
  CHECK_THAT(message_of([&] { simulate_landmark_percepts(map, Pose2d(1, 2, 0), noise, rng); }),
             Catch::Contains("range_noise_ratio"));
  noise = LandmarkNoise<double>();
  noise.bearing_noise = -1;
  CHECK_THAT(message_of([&] { noise.validate(); }), Catch::Contains("bearing_noise"));
  CHECK_THAT(message_of([&] { simulate_landmark_percepts(map, Pose2d(1, 2, 0), LandmarkNoise<double>(), rng, 0.0, 0.0); }),
             Catch::Contains("half_fov"));

  LandmarkSensorParams<double> params;
  params.range_sigma = -0.1;
  CHECK_THAT(message_of([&] { LandmarkSensorModel<double> m(map, params); }), Catch::Contains("range_sigma"));
  params = LandmarkSensorParams<double>();
  params.outlier_probability = 0;
  CHECK_THAT(message_of([&] { LandmarkSensorModel<double> m(map, params); }), Catch::Contains("outlier_probability"));
}
