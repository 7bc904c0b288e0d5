// The sampled line distance of SplSensorModel's line_distance_grid component: DistanceGrid answers within
// resolution/√2 of the exact distance, keeps the half-turn symmetry, saturates outside; the tabulated
// outlier factor matches the exact one; the gridded sensor model stays within the bound the grid implies,
// keeps a pose and its twin equally likely, weighs a belief at once exactly as pose by pose, and the
// filter uses that batch.
#include <rapidcheck/catch.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "reorient/belief/mcl/monte_carlo_localization.hpp"
#include "reorient/belief/mcl/odometry_motion_model.hpp"
#include "reorient/belief/mcl/outlier_mixture.hpp"
#include "reorient/belief/mcl/spl_sensor_model.hpp"
#include "reorient/error.hpp"
#include "reorient/sim/spl_percept_simulator.hpp"
#include "reorient/world/distance_grid.hpp"
#include "reorient/world/spl_field.hpp"
#include "support/generators.hpp"
#include "support/spl_sensor_properties.hpp"

using namespace reorient;
using reorient::testing::relative_equal;
using reorient::testing::scalar_in;

namespace {

DistanceGrid<double> field_grid(const SplFieldModel<double>& field, const DistanceGridParams<double>& params) {
  return DistanceGrid<double>(field.carpet_half_extent(), params,
                              [&](const Eigen::Vector2d& p) { return field.distance_to_nearest_line(p); });
}

SplSensorParams<double> gridded(double resolution) {
  SplSensorParams<double> p;
  p.line_distance_grid.emplace();
  p.line_distance_grid->resolution = resolution;
  return p;
}

}  // namespace

TEST_CASE("DistanceGrid answers within resolution/sqrt(2) of the exact distance", "[belief][mcl][distance_grid]") {
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  for (const double resolution : {0.01, 0.02, 0.05}) {
    DistanceGridParams<double> params;
    params.resolution = resolution;
    const DistanceGrid<double> grid = field_grid(field, params);
    const Eigen::Vector2d h = field.carpet_half_extent() + Eigen::Vector2d::Constant(params.margin);
    // The grid covers the carpet and the margin, in whole cells.
    CHECK(-grid.origin().x() >= h.x());
    CHECK(-grid.origin().y() >= h.y());
    CHECK(double(grid.cols()) * resolution < 2 * h.x() + resolution);
    rc::prop("|sqrt(grid) - d| <= resolution / sqrt(2) inside the grid", [&] {
      const Eigen::Vector2d p(*scalar_in(-h.x(), h.x()), *scalar_in(-h.y(), h.y()));
      const double exact = field.distance_to_nearest_line(p);
      RC_ASSERT(std::abs(std::sqrt(grid.squared_distance(p)) - exact) <= resolution / std::sqrt(2.0) + 1e-6);
    });
  }
}

TEST_CASE("DistanceGrid keeps the half-turn symmetry and saturates outside", "[belief][mcl][distance_grid]") {
  const SplFieldModel<double> field(SplFieldDimensions::spl_current());
  DistanceGridParams<double> params;
  params.resolution = 0.03;  // 2·h / resolution is not a whole number of cells for this field
  const DistanceGrid<double> grid = field_grid(field, params);
  rc::prop("the cell of -p holds what the cell of p holds", [&] {
    const Eigen::Vector2d p(*scalar_in(-8.0, 8.0), *scalar_in(-6.0, 6.0));
    RC_ASSERT(relative_equal(grid.squared_distance(p), grid.squared_distance(-p), 1e-6));
  });
  rc::prop("a point beyond the grid reads the nearest border cell, at least the margin from every line", [&] {
    const double angle = *scalar_in(-pi_v<double>, pi_v<double>);
    const Eigen::Vector2d far = 50.0 * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    const double d2 = grid.squared_distance(far);
    RC_ASSERT(d2 >= std::pow(params.margin - params.resolution, 2));
    const Eigen::Vector2d inside(std::clamp(far.x(), grid.origin().x() + 1e-9, -grid.origin().x() - 1e-9),
                                 std::clamp(far.y(), grid.origin().y() + 1e-9, -grid.origin().y() - 1e-9));
    RC_ASSERT(d2 == grid.squared_distance(inside));
  });
}

TEST_CASE("DistanceGrid refuses bad parameters and distances naming them", "[belief][mcl][distance_grid]") {
  const auto zero = [](const Eigen::Vector2d&) { return 0.0; };
  const Eigen::Vector2d box(1, 1);
  DistanceGridParams<double> p;
  p.resolution = 0;
  CHECK_THROWS_WITH(DistanceGrid<double>(box, p, zero), Catch::Contains("resolution"));
  p.resolution = std::nan("");
  CHECK_THROWS_AS(DistanceGrid<double>(box, p, zero), InvalidArgument);
  p = {};
  p.margin = -1;
  CHECK_THROWS_WITH(DistanceGrid<double>(box, p, zero), Catch::Contains("margin"));
  p = {};
  CHECK_THROWS_WITH(DistanceGrid<double>(Eigen::Vector2d(0, 1), p, zero), Catch::Contains("half extents"));
  CHECK_THROWS_WITH(DistanceGrid<double>(Eigen::Vector2d(1e4, 1e4), p, zero), Catch::Contains("2^26"));
  CHECK_THROWS_WITH(DistanceGrid<double>(box, p, [](const Eigen::Vector2d&) { return -1.0; }),
                    Catch::Contains("must be finite and >= 0"));
  CHECK_THROWS_WITH(DistanceGrid<double>(box, p, [](const Eigen::Vector2d&) { return std::nan(""); }),
                    Catch::Contains("must be finite and >= 0"));
  SplSensorParams<double> sensor = gridded(-0.02);
  CHECK_THROWS_WITH(sensor.validate(), Catch::Contains("resolution"));
}

TEMPLATE_TEST_CASE("OutlierMixtureTable matches OutlierMixture", "[belief][outlier_mixture]", float, double) {
  using Scalar = TestType;
  rc::prop("within 1e-5 for any m2 and outlier probability", [] {
    const Scalar eps = *scalar_in<Scalar>(Scalar(1e-3), Scalar(1));
    const Scalar m2 = *scalar_in<Scalar>(Scalar(0), Scalar(120));
    const OutlierMixture<Scalar> exact(eps);
    const OutlierMixtureTable<Scalar> table(eps);
    RC_ASSERT(std::abs(double(table(m2)) - double(exact(m2))) <= 1e-5);
  });
  const OutlierMixtureTable<Scalar> table(Scalar(0.1));
  CHECK(table(std::numeric_limits<Scalar>::infinity()) == table.log_floor());
  CHECK(table(std::numeric_limits<Scalar>::quiet_NaN()) == table.log_floor());
  CHECK(table(Scalar(-1)) == table(Scalar(0)));
  CHECK(std::abs(table(Scalar(0))) <= Scalar(1e-6));
  CHECK_THROWS_WITH(OutlierMixtureTable<Scalar>(Scalar(0.1), 1), Catch::Contains("entries"));
}

TEST_CASE("the gridded SPL sensor model stays within the bound the grid implies", "[belief][mcl][sensor]") {
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  const double resolution = 0.02;
  const SplSensorModel<double> exact(field), grid(field, gridded(resolution));
  const SplSensorParams<double>& p = exact.params();
  // |d log f / dm| ≤ 1.2 for ε = 0.1, m = d/σ moves by at most resolution/(√2 σ_min) per point: the
  // bound on the difference per line point, weighted, plus the table's error.
  const double per_point = p.line_point_weight * 1.2 * resolution / (std::sqrt(2.0) * p.line_point_sigma) + 1e-5;
  rc::prop("|ll_grid - ll_exact| <= per-point bound x line points", [&] {
    const Pose2d truth(*scalar_in(-4.5, 4.5), *scalar_in(-3.0, 3.0), *scalar_in(-pi_v<double>, pi_v<double>));
    const Pose2d particle = truth * Pose2d(*scalar_in(-0.3, 0.3), *scalar_in(-0.3, 0.3), *scalar_in(-0.2, 0.2));
    std::mt19937 rng(*rc::gen::inRange(0, 1 << 30));
    const auto z = simulate_percepts(field, truth, PerceptNoise<double>(), rng, *scalar_in(-1.5, 1.5));
    const double a = exact.log_likelihood(particle, z), b = grid.log_likelihood(particle, z);
    RC_ASSERT(std::abs(a - b) <= per_point * double(z.line_points.size()) + 1e-9);
  });
}

TEST_CASE("the gridded SPL sensor model keeps a pose and its twin equally likely", "[belief][mcl][sensor]") {
  for (const auto& dims : {SplFieldDimensions::spl_2012(), SplFieldDimensions::spl_current()}) {
    const SplFieldModel<double> field(dims);
    const SplSensorModel<double> model(field, gridded(0.02));
    const auto group = field.symmetry_group();
    rc::prop("log-likelihoods agree to 1e-6 relative", [&] {
      const Pose2d truth(*scalar_in(-4.0, 4.0), *scalar_in(-2.5, 2.5), *scalar_in(-pi_v<double>, pi_v<double>));
      const Pose2d particle(*scalar_in(-4.5, 4.5), *scalar_in(-3.0, 3.0), *scalar_in(-pi_v<double>, pi_v<double>));
      std::mt19937 rng(*rc::gen::inRange(0, 1 << 30));
      const auto z = simulate_percepts(field, truth, PerceptNoise<double>(), rng, *scalar_in(-1.5, 1.5));
      RC_ASSERT(relative_equal(model.log_likelihood(particle, z), model.log_likelihood(group.apply(1, particle), z),
                               1e-6));
    });
  }
}

TEST_CASE("the gridded SPL sensor model weighs a belief at once as pose by pose", "[belief][mcl][sensor]") {
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  for (const bool with_grid : {false, true}) {
    const SplSensorModel<double> model(field, with_grid ? gridded(0.02) : SplSensorParams<double>{});
    std::mt19937 rng(3);
    std::vector<Pose2d> poses;
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 200; ++i) poses.emplace_back(4 * u(rng), 3 * u(rng), 3 * u(rng));
    const Pose2d truth(1.0, -1.5, 0.7);
    const auto z = simulate_percepts(field, truth, PerceptNoise<double>(), rng, 0.4);
    REQUIRE(z.line_points.size() >= 5);
    std::vector<double> batch(poses.size());
    model.log_likelihoods(poses.size(), [&](std::size_t i) -> const Pose2d& { return poses[i]; }, z, batch.data());
    for (std::size_t i = 0; i < poses.size(); ++i) CHECK(batch[i] == model.log_likelihood(poses[i], z));
  }
}

TEST_CASE("the filter weighs with the sensor model's batch and tracks with the grid", "[belief][mcl][sensor]") {
  using Mcl = MonteCarloLocalization<double, OdometryMotionModel<double>, SplSensorModel<double>>;
  static_assert(detail::HasBatchLogLikelihood<SplSensorModel<double>, SplPercepts<double>, double>::value,
                "SplSensorModel weighs a belief at once");
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  MclParams<double> params;
  params.particle_count = 300;
  Mcl mcl(OdometryMotionModel<double>(), SplSensorModel<double>(field, gridded(0.02)), field.symmetry_group(), params);
  std::mt19937 rng(8);
  Pose2d truth(-1.0, -2.0, 1.2);
  mcl.initialize_around(truth, 0.4, 0.3, rng);
  const std::vector<Particle<double>> before = mcl.particles();
  const auto z0 = simulate_percepts(field, truth, PerceptNoise<double>(), rng, 0.0);
  mcl.update(z0);
  // update() normalised exp(log w + ℓ) with ℓ from the batch: the ratios are the sensor model's.
  const SplSensorModel<double>& sensor = mcl.sensor_model();
  const double l0 = sensor.log_likelihood(before[0].pose, z0);
  for (std::size_t i = 1; i < 20; ++i)
    CHECK(std::log(mcl.particles()[i].weight / mcl.particles()[0].weight) ==
          Approx(sensor.log_likelihood(before[i].pose, z0) - l0).margin(1e-9));
  const Pose2d step(0.05, 0.0, 0.02);
  for (int k = 0; k < 60; ++k) {
    truth = truth * step;
    const auto z = simulate_percepts(field, truth, PerceptNoise<double>(), rng, 0.6 * std::sin(0.3 * k));
    mcl.step(step, z, rng);
  }
  const Pose2d e = mcl.estimate().pose;
  CHECK((e.translation() - truth.translation()).norm() < 0.15);
  CHECK(std::abs(angle_diff(e.heading(), truth.heading())) < 0.1);
}
