#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cmath>
#include <set>

#include "reorient/error.hpp"
#include "reorient/symmetry/symmetry_group.hpp"
#include "reorient/symmetry/symmetry_group_laws.hpp"
#include "support/generators.hpp"

using namespace reorient;
using reorient::testing::group_up_to;
using reorient::testing::pose_in;
using reorient::testing::scalar_in;

TEMPLATE_TEST_CASE("SymmetryGroup satisfies the group laws", "[core][symmetry_group]", float, double) {
  using Scalar = TestType;
  const Scalar tol = std::is_same<Scalar, float>::value ? Scalar(5e-3) : Scalar(1e-9);
  rc::prop("check_symmetry_group_laws holds for every C_n, n <= 16, and every pose", [tol] {
    const auto g = *group_up_to<Scalar>(16, 10);
    const auto p = *pose_in<Scalar>(12);
    const std::string why = check_symmetry_group_laws(g, p, tol);
    RC_ASSERT(why == "");
  });
  rc::prop("the orbit of a pose standing on the centre still has n distinct elements", [tol] {
    const auto g = *group_up_to<Scalar>(16, 10);
    const Pose2<Scalar> at_center(g.center(), *scalar_in<Scalar>(-4, 4));
    const auto orbit = g.orbit(at_center);
    RC_ASSERT(static_cast<int>(orbit.size()) == g.order());
    for (int a = 0; a < g.order(); ++a) {
      RC_ASSERT((orbit[a].translation() - g.center()).norm() <= tol);
      for (int b = a + 1; b < g.order(); ++b)
        RC_ASSERT(std::abs(angle_diff(orbit[a].heading(), orbit[b].heading())) > Scalar(0.1));
    }
  });
}

TEST_CASE("The thesis' 2-fold field is the instance n = 2, c = 0 (eq. 3.15)", "[core][symmetry_group]") {
  const SymmetryGroupd g(2, Eigen::Vector2d::Zero());
  const Pose2d p(1.5, -0.7, 0.4);
  const Pose2d twin = g.apply(1, p);
  // Eq. 3.15: M_r = diag(-1, -1, 1) applied to the pose matrix.
  Eigen::Matrix3d mr = Eigen::Matrix3d::Identity();
  mr(0, 0) = mr(1, 1) = -1;
  CHECK(poses_close(twin, Pose2d::from_matrix(mr * p.matrix()), 1e-12));
  CHECK(twin.x() == Approx(-1.5));
  CHECK(twin.y() == Approx(0.7));
  CHECK(twin.heading() == Approx(0.4 - pi_v<double>));
}

TEST_CASE("General n-fold reflection matches thesis eq. 3.14 as matrices", "[core][symmetry_group]") {
  rc::prop("g_m P = T(c) R(alpha_m) T(-c) P", [] {
    const auto g = *group_up_to<double>(12, 5);
    const auto p = *pose_in<double>(8);
    const int m = *rc::gen::inRange(0, g.order());
    Eigen::Matrix3d tc = Eigen::Matrix3d::Identity(), tmc = Eigen::Matrix3d::Identity();
    tc.block<2, 1>(0, 2) = g.center();
    tmc.block<2, 1>(0, 2) = -g.center();
    const Eigen::Matrix3d mrm = tc * Pose2d(0, 0, 2 * pi_v<double> * m / g.order()).matrix() * tmc;
    RC_ASSERT(poses_close(g.apply(m, p), Pose2d::from_matrix(mrm * p.matrix()), 1e-9));
  });
}

TEST_CASE("distance_modulo_orbit is a group-invariant pseudo-metric", "[core][symmetry_group]") {
  rc::prop("invariance, symmetry, triangle inequality, zero on the orbit", [] {
    const auto g = *group_up_to<double>(12, 5);
    const PoseMetricd metric(*scalar_in(0.0, 3.0));
    const auto p = *pose_in<double>(8), q = *pose_in<double>(8), r = *pose_in<double>(8);
    const int a = *rc::gen::inRange(0, g.order()), b = *rc::gen::inRange(0, g.order());
    const double d = g.distance_modulo_orbit(p, q, metric);
    RC_ASSERT(std::abs(g.distance_modulo_orbit(g.apply(a, p), g.apply(b, q), metric) - d) < 1e-9);
    RC_ASSERT(std::abs(g.distance_modulo_orbit(q, p, metric) - d) < 1e-9);
    RC_ASSERT(g.distance_modulo_orbit(p, r, metric) <= d + g.distance_modulo_orbit(q, r, metric) + 1e-9);
    RC_ASSERT(g.distance_modulo_orbit(g.apply(a, p), p, metric) < 1e-9);
    RC_ASSERT(d <= metric(p, q) + 1e-12);
  });
  rc::prop("closest_element finds the twin a pose was moved to", [] {
    const auto g = *group_up_to<double>(12, 5);
    const auto p = *pose_in<double>(8);
    const int m = *rc::gen::inRange(0, g.order());
    const Pose2d noisy(g.apply(m, p).translation() + Eigen::Vector2d(0.01, -0.02), g.apply(m, p).heading() + 0.02);
    RC_ASSERT(g.closest_element(p, noisy, PoseMetricd(1.0)) == m);
  });
}

TEST_CASE("canonical picks one representative per orbit", "[core][symmetry_group]") {
  rc::prop("canonical(g_k P) == canonical(P), and it lies in the orbit", [] {
    const auto g = *group_up_to<double>(12, 5);
    const auto p = *pose_in<double>(8);
    const int k = *rc::gen::inRange(0, g.order());
    const double half = pi_v<double> / g.order();
    // Stay away from the boundary of the fundamental interval, where rounding decides.
    const double offset = std::remainder(p.heading() + half, 2 * half);
    RC_PRE(std::abs(offset) > 1e-6);
    const Pose2d c = g.canonical(p);
    RC_ASSERT(poses_close(g.canonical(g.apply(k, p)), c, 1e-9));
    RC_ASSERT(poses_close(g.apply(g.canonical_element(p), p), c, 1e-12));
    RC_ASSERT(c.heading() >= -half - 1e-12);
    RC_ASSERT(c.heading() < half);
  });
}

TEST_CASE("SymmetryGroup rejects invalid parameters and normalises indices", "[core][symmetry_group]") {
  CHECK_THROWS_WITH(SymmetryGroupd(0, Eigen::Vector2d::Zero()), Catch::Contains("rotation order"));
  CHECK_THROWS_AS(SymmetryGroupd(2, Eigen::Vector2d(std::nan(""), 0)), InvalidArgument);
  const SymmetryGroupd g(5, Eigen::Vector2d(1, 2));
  CHECK(g.index(-1) == 4);
  CHECK(g.index(12) == 2);
  CHECK(g.inverse(2) == 3);
  CHECK(g.compose(3, 4) == 2);
  const SymmetryGroupd trivial;
  CHECK(trivial.order() == 1);
  CHECK(trivial.orbit(Pose2d(1, 1, 1)).size() == 1);
  CHECK(trivial.distance_modulo_orbit(Pose2d(0, 0, 0), Pose2d(3, 4, 0)) == Approx(5.0));
}
