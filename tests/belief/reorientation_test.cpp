// Laws of the reorientation commands (thesis §3.3, generalised to n-fold) as RapidCheck properties.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "belief/belief_generators.hpp"
#include "reorient/belief/gaussian_hypothesis.hpp"
#include "reorient/belief/reorientation.hpp"

using namespace reorient;
using reorient::testing::clustered_belief;

namespace {

template <class Scalar>
constexpr Scalar tol() {
  return std::is_same<Scalar, float>::value ? Scalar(5e-4) : Scalar(1e-10);
}

template <class Scalar>
bool same_poses(const std::vector<Particle<Scalar>>& a, const std::vector<Particle<Scalar>>& b, Scalar t) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!poses_close(a[i].pose, b[i].pose, t) || a[i].weight != b[i].weight) return false;
  return true;
}

}  // namespace

TEMPLATE_TEST_CASE("split_by_twin finds the twin every hypothesis was drawn around", "[belief][reorientation]",
                   float, double) {
  rc::prop("far from and on the centre", [] {
    const bool on_center = *rc::gen::arbitrary<bool>();
    const auto b = *clustered_belief<TestType>(on_center);
    RC_ASSERT(split_by_twin(b.particles, b.group, b.estimate) == b.twin);
  });
}

TEMPLATE_TEST_CASE("flip laws hold for a fixed split", "[belief][reorientation]", float, double) {
  using Scalar = TestType;
  rc::prop("flip(m) then flip(n - m) restores every hypothesis", [] {
    const auto b = *clustered_belief<Scalar>();
    const int m = *rc::gen::inRange(0, b.group.order());
    const int cluster = *rc::gen::inRange(0, b.group.order());
    auto particles = b.particles;
    flip(particles, b.group, m, b.twin, cluster);
    flip(particles, b.group, b.group.order() - m, b.twin, cluster);
    RC_ASSERT(same_poses(particles, b.particles, tol<Scalar>()));
  });
  rc::prop("flip(a) then flip(b) equals flip(a + b mod n)", [] {
    const auto b = *clustered_belief<Scalar>();
    const int x = *rc::gen::inRange(0, b.group.order()), y = *rc::gen::inRange(0, b.group.order());
    auto twice = b.particles, once = b.particles;
    flip(twice, b.group, y, b.twin, 0);
    flip(twice, b.group, x, b.twin, 0);
    flip(once, b.group, b.group.compose(x, y), b.twin, 0);
    RC_ASSERT(same_poses(twice, once, tol<Scalar>()));
  });
  rc::prop("a flip keeps relative poses inside the cluster and leaves every other hypothesis untouched", [] {
    const auto b = *clustered_belief<Scalar>();
    const int m = *rc::gen::inRange(1, b.group.order() + 1);
    auto particles = b.particles;
    flip(particles, b.group, m, b.twin, 0);
    for (std::size_t i = 0; i < particles.size(); ++i) {
      RC_ASSERT(particles[i].weight == b.particles[i].weight);
      if (b.twin[i] != 0) {
        RC_ASSERT(particles[i].pose.x() == b.particles[i].pose.x());
        RC_ASSERT(particles[i].pose.heading() == b.particles[i].pose.heading());
        continue;
      }
      RC_ASSERT(poses_close(particles[i].pose, b.group.apply(m, b.particles[i].pose), tol<Scalar>()));
      for (std::size_t j = 0; j < particles.size(); ++j)
        if (b.twin[j] == 0)
          RC_ASSERT(poses_close(particles[i].pose.inverse() * particles[j].pose,
                                b.particles[i].pose.inverse() * b.particles[j].pose, Scalar(10) * tol<Scalar>()));
    }
  });
}

TEST_CASE("the SPL flip (n = 2 about the origin) is exact twice over in position", "[belief][reorientation]") {
  const SymmetryGroupf field(2, Eigen::Vector2f::Zero());
  std::vector<Particlef> particles{{Pose2f(2.1f, -0.4f, 0.3f), 0.5f}, {Pose2f(1.9f, -0.5f, 0.25f), 0.5f}};
  const auto original = particles;
  const Pose2f estimate(2.0f, -0.45f, 0.28f);
  const Pose2f moved = flip(particles, field, 1, estimate);
  CHECK(particles[0].pose.x() == -2.1f);
  CHECK(particles[0].pose.y() == 0.4f);
  CHECK(moved.x() == -2.0f);
  flip(particles, field, 1, moved);
  CHECK(particles[0].pose.x() == original[0].pose.x());
  CHECK(particles[1].pose.y() == original[1].pose.y());
  CHECK(std::abs(angle_diff(particles[0].pose.heading(), original[0].pose.heading())) < 1e-6f);
}

TEMPLATE_TEST_CASE("split_by_twin is equivariant under the group", "[belief][reorientation]", float, double) {
  rc::prop("moving the belief by g_k shifts the split by k; moving the estimate along undoes it", [] {
    const auto b = *clustered_belief<TestType>();
    const int k = *rc::gen::inRange(0, b.group.order());
    auto moved = b.particles;
    for (auto& p : moved) p.pose = b.group.apply(k, p.pose);
    const auto shifted = split_by_twin(moved, b.group, b.estimate);
    for (std::size_t i = 0; i < shifted.size(); ++i) RC_ASSERT(shifted[i] == b.group.compose(b.twin[i], k));
    RC_ASSERT(split_by_twin(moved, b.group, b.group.apply(k, b.estimate)) == b.twin);
  });
}

TEST_CASE("near the centre the split goes by heading", "[belief][reorientation]") {
  // Thesis Fig. 3.6b-c: two clusters on the field centre with opposite headings.
  const SymmetryGroupd field(2, Eigen::Vector2d::Zero());
  std::vector<Particled> particles;
  for (int i = 0; i < 10; ++i) {
    const double d = 0.02 * (i - 5);
    particles.push_back({Pose2d(d, -d, 0.1 + d), 1.0});                 // facing +x
    particles.push_back({Pose2d(-d, d, 0.1 + pi_v<double> + d), 1.0});  // same spot, facing -x
  }
  const auto split = split_by_twin(particles, field, Pose2d(0.01, 0.0, 0.1));
  for (std::size_t i = 0; i < split.size(); ++i) CHECK(split[i] == static_cast<int>(i % 2));
  // A line through the centre (the far-field rule of Fig. 3.6a) could not do this: positions interleave.
}

TEMPLATE_TEST_CASE("purge keeps one reflection, renormalises, and is idempotent", "[belief][reorientation]", float,
                   double) {
  using Scalar = TestType;
  rc::prop("purge(purge(B)) == purge(B), weights sum to one, only the kept twin remains", [] {
    const auto b = *clustered_belief<Scalar>();
    const int keep = b.twin.front();  // a reflection that holds at least one hypothesis
    auto once = b.particles;
    purge(once, b.group, b.estimate, PoseMetric<Scalar>{}, keep);
    for (const auto& p : once) RC_ASSERT(b.group.closest_element(b.estimate, p.pose) == keep);
    Scalar total(0);
    for (const auto& p : once) total += p.weight;
    RC_ASSERT(std::abs(total - Scalar(1)) < Scalar(1e-5));
    auto twice = once;
    purge(twice, b.group, b.estimate, PoseMetric<Scalar>{}, keep);
    RC_ASSERT(twice.size() == once.size());
    for (std::size_t i = 0; i < once.size(); ++i) {
      RC_ASSERT(poses_close(twice[i].pose, once[i].pose, Scalar(0)));
      RC_ASSERT(std::abs(twice[i].weight - once[i].weight) < Scalar(1e-6));
    }
  });
}

TEST_CASE("purge and normalize_weights refuse what would lose information", "[belief][reorientation]") {
  const SymmetryGroupd field(2, Eigen::Vector2d::Zero());
  std::vector<Particled> particles{{Pose2d(2, 0, 0), 1.0}, {Pose2d(2.1, 0, 0), 1.0}};
  const auto before = particles;
  CHECK_THROWS_WITH(purge(particles, field, Pose2d(2, 0, 0), PoseMetricd{}, 1), Catch::Contains("cluster 1 is empty"));
  CHECK(particles.size() == before.size());

  std::vector<Particled> empty;
  CHECK_THROWS_WITH(purge(empty, field, Pose2d()), Catch::Contains("empty"));
  CHECK_THROWS_WITH(normalize_weights(empty), Catch::Contains("empty"));

  std::vector<Particled> zero{{Pose2d(1, 0, 0), 0.0}, {Pose2d(-1, 0, pi_v<double>), 0.0}};
  CHECK_THROWS_WITH(normalize_weights(zero), Catch::Contains("all weights are zero"));
  std::vector<Particled> nan{{Pose2d(1, 0, 0), 1.0}, {Pose2d(1, 0, 0), std::numeric_limits<double>::quiet_NaN()}};
  CHECK_THROWS_WITH(normalize_weights(nan), Catch::Contains("hypothesis 1"));
  CHECK_THROWS_WITH(purge(nan, field, Pose2d(1, 0, 0)), Catch::Contains("hypothesis 1"));

  // All the mass on the purged twin: the kept hypotheses get equal weights, never NaN.
  std::vector<Particled> lopsided{{Pose2d(2, 0, 0), 0.0}, {Pose2d(2.1, 0, 0), 0.0}, {Pose2d(-2, 0, pi_v<double>), 1.0}};
  purge(lopsided, field, Pose2d(2, 0, 0));
  REQUIRE(lopsided.size() == 2);
  CHECK(lopsided[0].weight == 0.5);
  CHECK(lopsided[1].weight == 0.5);
}

TEST_CASE("twin_weights tells how much belief sits on each twin", "[belief][reorientation]") {
  const SymmetryGroupd hexagon(6, Eigen::Vector2d(1, 2));
  std::vector<Particled> particles;
  for (int m : {0, 0, 3, 5}) particles.push_back({hexagon.apply(m, Pose2d(3, 2, 0.4)), 0.25});
  const auto split = split_by_twin(particles, hexagon, Pose2d(3, 2, 0.4));
  const auto w = twin_weights(particles, split, hexagon.order());
  CHECK(w == std::vector<double>{0.5, 0, 0, 0.25, 0, 0.25});
}

TEST_CASE("reset_orientation keeps positions and weights and spreads headings", "[belief][reorientation]") {
  std::vector<Particled> particles(500, Particled{Pose2d(1.5, -0.5, 0.3), 0.002});
  std::mt19937 rng(7);
  reset_orientation(particles, rng);
  CircularAccumulator<double> spread;
  for (const auto& p : particles) {
    CHECK(p.pose.x() == 1.5);
    CHECK(p.pose.y() == -0.5);
    CHECK(p.weight == 0.002);
    spread.add(p.pose.heading());
  }
  CHECK(spread.resultant_length() < 0.15);  // uniform headings: no preferred direction
  std::vector<Particled> again(500, Particled{Pose2d(1.5, -0.5, 0.3), 0.002});
  std::mt19937 same(7);
  reset_orientation(again, same);
  for (std::size_t i = 0; i < again.size(); ++i) CHECK(again[i].pose.heading() == particles[i].pose.heading());
}

TEST_CASE("Gaussian hypotheses flip with their covariance", "[belief][reorientation]") {
  const SymmetryGroupd square(4, Eigen::Vector2d(1, 1));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov(0, 0) = 0.09;  // long along x
  cov(1, 1) = 0.01;
  cov(2, 2) = 0.04;
  cov(0, 2) = cov(2, 0) = 0.03;  // x error correlated with heading error
  std::vector<GaussianHypothesisd> modes{{Pose2d(3, 1, 0), cov, 0.7}, {Pose2d(1, 3, pi_v<double> / 2), cov, 0.3}};
  const auto split = split_by_twin(modes, square, Pose2d(3, 1, 0));
  REQUIRE(split == std::vector<int>{0, 1});
  flip(modes, square, 1, split, 0);
  CHECK(poses_close(modes[0].mean, Pose2d(1, 3, pi_v<double> / 2), 1e-12));
  CHECK(modes[0].covariance(0, 0) == Approx(0.01));  // now long along y
  CHECK(modes[0].covariance(1, 1) == Approx(0.09));
  CHECK(modes[0].covariance(1, 2) == Approx(0.03));
  CHECK(modes[0].covariance(0, 2) == Approx(0.0).margin(1e-15));
  CHECK(modes[1].covariance == cov);  // the other mode is untouched
  CHECK(modes[0].weight == 0.7);
}
