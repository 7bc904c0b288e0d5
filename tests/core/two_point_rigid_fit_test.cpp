// two_point_rigid_fit: it recovers any rigid motion from two points and their images, and for pairs of
// unequal separation it maps midpoint onto midpoint and direction onto direction.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cmath>
#include <type_traits>

#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/geometry/two_point_rigid_fit.hpp"
#include "support/generators.hpp"

using namespace reorient;
using reorient::testing::pose_in;
using reorient::testing::scalar_in;

TEMPLATE_TEST_CASE("two_point_rigid_fit recovers a rigid motion from two points", "[core][rigid_fit]", float,
                   double) {
  using Scalar = TestType;
  using Vector2 = typename Pose2<Scalar>::Vector2;
  const Scalar tol = std::is_same<Scalar, float>::value ? Scalar(2e-3) : Scalar(1e-9);
  const auto point = [] { return Vector2(*scalar_in<Scalar>(-5, 5), *scalar_in<Scalar>(-5, 5)); };
  rc::prop("P(a), P(b) give back P", [&] {
    const Pose2<Scalar> g = *pose_in<Scalar>(10);
    const Vector2 a = point(), b = point();
    RC_PRE((b - a).norm() > Scalar(0.5));
    RC_ASSERT(poses_close(two_point_rigid_fit(a, b, g * a, g * b), g, tol));
  });
  rc::prop("unequal separations: midpoints and directions are aligned", [&] {
    const Pose2<Scalar> g = *pose_in<Scalar>(10);
    const Vector2 a = point(), b = point();
    RC_PRE((b - a).norm() > Scalar(0.5));
    // Stretch the image pair about its midpoint: the best fit is still g.
    const Scalar stretch = *scalar_in<Scalar>(Scalar(0.5), Scalar(2));
    const Vector2 mid = g * (Scalar(0.5) * (a + b)), half = g * b - mid;
    const Vector2 A = mid - stretch * half, B = mid + stretch * half;
    const Pose2<Scalar> p = two_point_rigid_fit(a, b, A, B);
    RC_ASSERT((p * (Scalar(0.5) * (a + b)) - Scalar(0.5) * (A + B)).norm() <= tol);
    const Vector2 d = p * b - p * a, D = B - A;
    RC_ASSERT(std::abs(angle_diff(std::atan2(d.y(), d.x()), std::atan2(D.y(), D.x()))) <= tol);
    RC_ASSERT(poses_close(p, g, tol));
  });
}

TEST_CASE("two_point_rigid_fit: a quarter turn and a shift, known answer", "[core][rigid_fit]") {
  const Pose2d p = two_point_rigid_fit<double>({0, 0}, {1, 0}, {2, 3}, {2, 4});
  CHECK(p.heading() == Approx(pi_v<double> / 2));
  CHECK(p.x() == Approx(2));
  CHECK(p.y() == Approx(3));
}
