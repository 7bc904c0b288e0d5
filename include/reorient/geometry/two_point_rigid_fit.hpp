#pragma once
/// @file
/// two_point_rigid_fit: the rigid motion of the plane that maps two points onto two others, in the
/// least-squares sense.
///
/// Sensor resetting draws candidate poses from pairs of percepts matched to pairs of map features (two goal
/// posts, two landmarks of an arena): one point fixes a pose only up to its heading, two fix it. For
/// P(p) = R(θ) p + t and the pairs (a → A, b → B), the heading aligns the direction a → b with A → B,
///
///     θ = wrap(atan2(B − A) − atan2(b − a)),   t = ½ (A + B) − R(θ) · ½ (a + b),
///
/// and the translation aligns the midpoints, which minimises |P(a) − A|² + |P(b) − B|² for that θ. When
/// |b − a| = |B − A| the fit is exact. The direction b − a must not be zero (its heading is undefined).

#include <cmath>

#include <Eigen/Core>

#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pose2.hpp"

namespace reorient {

/// The pose P with P(a) ≈ A and P(b) ≈ B (exact for equal separations): heading from the directions
/// a → b and A → B, translation from the midpoints.
template <class Scalar>
Pose2<Scalar> two_point_rigid_fit(const Eigen::Matrix<Scalar, 2, 1>& a, const Eigen::Matrix<Scalar, 2, 1>& b,
                                  const Eigen::Matrix<Scalar, 2, 1>& A, const Eigen::Matrix<Scalar, 2, 1>& B) {
  using std::atan2;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  const Vector2 d_to = B - A, d_from = b - a;
  const Scalar heading = wrap_angle(atan2(d_to.y(), d_to.x()) - atan2(d_from.y(), d_from.x()));
  const Pose2<Scalar> rotation(Vector2::Zero(), heading);
  const Vector2 mid_from = Scalar(0.5) * (a + b);
  const Vector2 t = Scalar(0.5) * (A + B) - rotation * mid_from;
  return Pose2<Scalar>(t, heading);
}

}  // namespace reorient
