// The camera deviation of the SPL sensor model: the tilt's covariance is the first-order motion of the
// pitched ground point, the pitch quadrature integrates the normal density, and the sensor model with the
// component keeps the laws of the exact one (a pose and its twin alike, the batch equal to single calls)
// while weighing a tilted frame's true pose above displaced ones.
#include <rapidcheck/catch.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "reorient/belief/mcl/camera_deviation.hpp"
#include "reorient/belief/mcl/spl_sensor_model.hpp"
#include "reorient/sim/spl_percept_simulator.hpp"
#include "reorient/world/spl_field.hpp"
#include "support/generators.hpp"
#include "support/spl_sensor_properties.hpp"

using namespace reorient;
using reorient::testing::field_pose;
using reorient::testing::relative_equal;
using reorient::testing::scalar_in;

namespace {

SplSensorParams<double> deviating(int nodes, bool grid) {
  SplSensorParams<double> p;
  p.camera_deviation = CameraDeviationParams<double>{};
  p.camera_deviation->pitch_nodes = nodes;
  if (grid) p.line_distance_grid = DistanceGridParams<double>{};
  return p;
}

/// The frame `z` as a camera pitched by `delta` reports it: every ground point moved (the world's tilt).
SplPercepts<double> pitched(SplPercepts<double> z, double delta, double h) {
  for (auto& lp : z.line_points) lp.position = pitched_ground_point(lp.position, delta, h);
  for (auto& gp : z.goal_posts) {
    const Eigen::Vector2d q = pitched_ground_point(gp.position(), delta, h);
    gp.bearing = std::atan2(q.y(), q.x());
    gp.distance = q.norm();
  }
  for (auto& ip : z.intersections) ip.position = pitched_ground_point(ip.position, delta, h);
  if (z.center_circle) z.center_circle->center = pitched_ground_point(z.center_circle->center, delta, h);
  for (auto& pm : z.penalty_marks) pm.position = pitched_ground_point(pm.position, delta, h);
  return z;
}

}  // namespace

TEST_CASE("the tilt's covariance is the first-order motion of the pitched ground point", "[belief][mcl][camera_deviation]") {
  rc::prop("Σ with the roll at 0 is σ² d dᵀ, d the derivative of pitched_ground_point in the pitch", [] {
    const Eigen::Vector2d p(*scalar_in(-5.0, 5.0), *scalar_in(-5.0, 5.0));
    const double h = *scalar_in(0.3, 1.0), sigma = *scalar_in(0.01, 0.1), e = 1e-6;
    const Eigen::Vector2d d = (pitched_ground_point(p, e, h) - pitched_ground_point(p, -e, h)) / (2 * e);
    const Eigen::Matrix2d cov = camera_deviation_covariance(p, 0.0, sigma, h);
    const Eigen::Matrix2d expected = sigma * sigma * d * d.transpose();
    RC_ASSERT((cov - expected).norm() <= 1e-5 * (1 + expected.norm()));
  });
  // A point straight ahead moves along its ray by d²/h per radian of pitch and, to first order, not at all
  // with the roll; a point to the side the other way round.
  const Eigen::Matrix2d ahead = camera_deviation_covariance(Eigen::Vector2d(3, 0), 0.02, 0.06, 0.5);
  CHECK(std::sqrt(ahead(0, 0)) == Approx(9 / 0.5 * 0.06));
  CHECK(ahead(1, 1) == Approx(0).margin(1e-15));
  CHECK(ahead(0, 1) == Approx(0).margin(1e-15));
  const Eigen::Matrix2d side = camera_deviation_covariance(Eigen::Vector2d(0, 2), 0.02, 0.06, 0.5);
  CHECK(std::sqrt(side(1, 1)) == Approx(4 / 0.5 * 0.02));
  CHECK(side(0, 0) == Approx(0).margin(1e-15));
}

TEST_CASE("a ray turned above the horizon puts its point out of reach along its bearing",
          "[belief][mcl][camera_deviation]") {
  const Eigen::Vector2d p(3, 4);
  CHECK(pitched_ground_point(p, 0.0, 0.5).isApprox(p, 1e-12));
  // Turned back the point returns to within a small fraction of its motion (the camera's centre turns
  // too, so the reverse turn is not the exact inverse).
  const Eigen::Vector2d there = pitched_ground_point(p, 0.07, 0.5);
  CHECK((pitched_ground_point(there, -0.07, 0.5) - p).norm() <= 0.05 * (there - p).norm());
  const Eigen::Vector2d far = pitched_ground_point(p, 0.5, 0.5);  // the ray to 5 m turned by 0.5 rad
  CHECK(far.norm() == Approx(100));
  CHECK(far.normalized().isApprox(p.normalized(), 1e-12));
  // Turned the other way a point ahead comes nearer and stays ahead; a point on the axis of the turn
  // stays where it is, and any other moves in both coordinates.
  const Eigen::Vector2d near = pitched_ground_point(Eigen::Vector2d(3, 0), -0.1, 0.5);
  CHECK(near.x() < 3);
  CHECK(near.y() == 0);
  CHECK(pitched_ground_point(Eigen::Vector2d(0, 2), 0.05, 0.5).isApprox(Eigen::Vector2d(0, 2), 1e-12));
  const Eigen::Vector2d aside = pitched_ground_point(Eigen::Vector2d(2, 2), 0.05, 0.5);
  CHECK(aside.x() != Approx(2));
  CHECK(aside.y() != Approx(2));
}

TEST_CASE("the pitch quadrature integrates the normal density", "[belief][mcl][camera_deviation]") {
  double nodes[41], weights[41];
  pitch_quadrature(1, nodes, weights);
  CHECK(nodes[0] == 0);
  CHECK(weights[0] == 1);
  for (int n : {3, 13, 25, 41}) {
    pitch_quadrature(n, nodes, weights);
    double sum = 0, first = 0, second = 0;
    for (int k = 0; k < n; ++k) {
      sum += weights[k];
      first += weights[k] * nodes[k];
      second += weights[k] * nodes[k] * nodes[k];
      CHECK(nodes[k] == Approx(-nodes[n - 1 - k]));
      CHECK(weights[k] == Approx(weights[n - 1 - k]));
    }
    CHECK(sum == Approx(1));
    CHECK(first == Approx(0).margin(1e-12));
    if (n >= 13) CHECK(second == Approx(1).epsilon(0.05));  // the normal's variance, within the ±3σ cut
  }
  CHECK_THROWS_WITH(pitch_quadrature(4, nodes, weights), Catch::Contains("n must be odd and >= 1, got 4"));
}

TEST_CASE("camera deviation parameters out of their domain are refused by name", "[belief][mcl][camera_deviation]") {
  SplSensorParams<double> p = deviating(25, false);
  p.camera_deviation->pitch_nodes = 4;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("pitch_nodes must be odd and in [1, 41], got 4"));
  p = deviating(25, false);
  p.camera_deviation->pitch_sigma = 0;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("pitch_sigma must be in (0, 0.5) rad, got 0"));
  p = deviating(25, false);
  p.camera_deviation->roll_sigma = std::nan("");
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("roll_sigma must be in (0, 0.5) rad, got nan"));
  p = deviating(25, false);
  p.camera_deviation->camera_height = 0;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("camera_height must be in (0.05, 5) m, got 0"));
}

TEST_CASE("with camera deviation a pose and its twin stay equally likely, the batch equal to single calls",
          "[belief][mcl][camera_deviation]") {
  const auto dims = SplFieldDimensions::spl_2012();
  const SplFieldModel<double> field(dims);
  const auto group = field.symmetry_group();
  for (const int nodes : {1, 13})
    for (const bool grid : {false, true}) {
      const SplSensorModel<double> model(field, deviating(nodes, grid));
      rc::prop("twin and batch, nodes " + std::to_string(nodes) + (grid ? ", gridded" : ""), [&] {
        const Pose2d truth = *field_pose(dims);
        std::mt19937 rng(*rc::gen::inRange(0, 1 << 30));
        const auto z = simulate_percepts(field, truth, PerceptNoise<double>(), rng, *scalar_in(-1.5, 1.5));
        std::vector<Pose2d> poses;
        for (int k = 0; k < 4; ++k) poses.push_back(*field_pose(dims));
        std::vector<double> batch(poses.size());
        model.log_likelihoods(poses.size(), [&](std::size_t i) -> const Pose2d& { return poses[i]; }, z, batch.data());
        for (std::size_t i = 0; i < poses.size(); ++i) {
          const double a = model.log_likelihood(poses[i], z);
          RC_ASSERT(std::isfinite(a));
          RC_ASSERT(batch[i] == a);
          RC_ASSERT(relative_equal(a, model.log_likelihood(group.apply(1, poses[i]), z), 1e-9));
        }
      });
    }
}

TEST_CASE("with camera deviation a tilted frame's true pose outranks displaced poses", "[belief][mcl][camera_deviation]") {
  // Frames seen through a camera pitched by 2σ of the walking deviation (0.12 rad), either way: far
  // points move by metres. The protocol of "SPL sensor model prefers the true pose over displaced ones"
  // (mcl_models_test.cpp): the true pose against one shifted 0.5 m in a random direction and one
  // turned by 0.3 rad. The exact model, which takes every point for where it is reported, loses that
  // comparison on most tilted frames; with the pitch integrated out the true pose stays the more likely.
  const auto dims = SplFieldDimensions::spl_2012();
  const SplFieldModel<double> field(dims);
  const SplSensorModel<double> exact(field), deviation(field, deviating(CameraDeviationParams<double>{}.pitch_nodes, false));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-dims.field_length / 2, dims.field_length / 2),
      uy(-dims.field_width / 2, dims.field_width / 2), uth(-pi_v<double>, pi_v<double>);
  int frames = 0, exact_shifted = 0, exact_turned = 0, shifted = 0, turned = 0;
  for (int k = 0; k < 200; ++k) {
    const Pose2d truth(ux(rng), uy(rng), uth(rng));
    const auto seen = simulate_percepts(field, truth, PerceptNoise<double>(), rng, uth(rng) / 3);
    if (seen.size() < 3) continue;
    const auto z = pitched(seen, k % 2 ? 0.12 : -0.12, 0.5);
    ++frames;
    const double a = uth(rng);
    const Pose2d moved(truth.x() + 0.5 * std::cos(a), truth.y() + 0.5 * std::sin(a), truth.heading());
    const Pose2d rotated = truth * Pose2d(0, 0, a > 0 ? 0.3 : -0.3);
    exact_shifted += exact.log_likelihood(truth, z) > exact.log_likelihood(moved, z);
    exact_turned += exact.log_likelihood(truth, z) > exact.log_likelihood(rotated, z);
    shifted += deviation.log_likelihood(truth, z) > deviation.log_likelihood(moved, z);
    turned += deviation.log_likelihood(truth, z) > deviation.log_likelihood(rotated, z);
  }
  INFO("frames " << frames << "; exact: shifted " << exact_shifted << ", turned " << exact_turned
                 << "; with camera deviation: shifted " << shifted << ", turned " << turned);
  CHECK(frames >= 100);
  CHECK(shifted >= frames * 9 / 10);
  CHECK(turned >= frames * 9 / 10);
  CHECK(shifted > exact_shifted);
  CHECK(turned > exact_turned);
}
