#pragma once
/// @file
/// SymmetryGroup: the proper symmetry group C_n of a map about its rotation centre c.
///
/// Elements g_m, m = 0 … n−1, are the rotations by α_m = 2πm/n about c. The m-th twin of a pose
/// P is g_m ∘ P (thesis eq. 3.14; eq. 3.15 is the instance n = 2, c = 0). "Reflection" is the thesis'
/// word for a twin pose; it is a rotation, not a mirror image. Mirror axes found in the map are
/// carried along for reporting only (see mirror_axis.hpp).
///
/// Laws (property-tested in tests/core/symmetry_group_test.cpp, checkable for any instance with
/// check_symmetry_group_laws):
///  - g_m^n = id;  g_a ∘ g_b = g_{(a+b) mod n};  g_m ∘ g_{inverse(m)} = id.
///  - The action on SE(2) is free: the orbit of every pose, also one standing on c, has exactly n
///    distinct elements (the headings of g_m P differ by 2πm/n).
///  - distance_modulo_orbit is a pseudo-metric on SE(2) (a metric on the quotient SE(2)/C_n), and
///    invariant under g_a on either argument.
///  - canonical(g_k P) = canonical(P) ∈ orbit(P).
///
/// n = 1 is the trivial group of a map without rotational symmetry; every operation then degenerates
/// gracefully (orbit of size 1, distance_modulo_orbit = the pose metric).

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/geometry/pose_metric.hpp"
#include "reorient/symmetry/mirror_axis.hpp"

namespace reorient {

template <class Scalar>
class SymmetryGroup {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Pose = Pose2<Scalar>;
  using Axis = MirrorAxis<Scalar>;
  using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;

  /// The trivial group (n = 1, centre at the origin).
  SymmetryGroup() : SymmetryGroup(1, Vector2::Zero()) {}

  /// C_n about `center`. Throws InvalidArgument for n < 1 or a non-finite centre.
  SymmetryGroup(int n, const Vector2& center, std::vector<Axis> mirror_axes = {})
      : n_(n), center_(center), mirror_axes_(std::move(mirror_axes)) {
    REORIENT_CHECK(n >= 1, "SymmetryGroup: rotation order n must be >= 1, got ", n);
    REORIENT_CHECK(center.allFinite(), "SymmetryGroup: centre must be finite, got (", center.x(), ", ",
                   center.y(), ")");
    // The per-call paths (twin of a particle, orbit-nearest assignment) use tabulated rotations.
    angles_.reserve(static_cast<std::size_t>(n));
    rotations_.reserve(static_cast<std::size_t>(n));
    for (int m = 0; m < n; ++m) {
      angles_.push_back(wrap_angle(Scalar(2) * pi_v<Scalar> * Scalar(m) / Scalar(n)));
      Matrix2 r = Eigen::Rotation2D<Scalar>(angles_.back()).toRotationMatrix();
      if ((4 * m) % n == 0) {
        // Quarter turns are exact (cos π = −1, sin π = 0), so that e.g. the SPL field's flip is exact.
        const int q = 4 * m / n;
        const Scalar c = q == 0 ? 1 : q == 2 ? -1 : 0, s = q == 1 ? 1 : q == 3 ? -1 : 0;
        r << c, -s, s, c;
      }
      rotations_.push_back(r);
    }
  }

  /// Rotation order n (number of twin poses of every pose, itself included).
  int order() const { return n_; }
  const Vector2& center() const { return center_; }
  const std::vector<Axis>& mirror_axes() const { return mirror_axes_; }

  /// α_m = 2πm/n, wrapped into [−π, π).
  Scalar angle(int m) const { return angles_[static_cast<std::size_t>(index(m))]; }

  /// R(α_m) as a 2×2 matrix.
  const Matrix2& rotation(int m) const { return rotations_[static_cast<std::size_t>(index(m))]; }

  /// g_m as a rigid motion of the plane (thesis eq. 3.14: translate c to the origin, rotate, translate back).
  Pose element(int m) const { return Pose::rotation_about(center_, angle(m)); }

  /// g_m applied to a point.
  Vector2 apply(int m, const Vector2& p) const { return rotation(m) * (p - center_) + center_; }

  /// The m-th twin of a pose, P_m = g_m ∘ P (thesis eq. 3.14).
  Pose apply(int m, const Pose& p) const { return Pose(apply(m, p.translation()), p.heading() + angle(m)); }

  /// Index of g_a ∘ g_b.
  int compose(int a, int b) const { return index(index(a) + index(b)); }

  /// Index of g_m⁻¹.
  int inverse(int m) const { return index(n_ - index(m)); }

  /// Normalises any integer to its element index in [0, n).
  int index(int m) const { return ((m % n_) + n_) % n_; }

  /// The orbit [P] = { g_m P : m = 0 … n−1 }, in order of m.
  std::vector<Pose> orbit(const Pose& p) const {
    std::vector<Pose> out;
    out.reserve(static_cast<std::size_t>(n_));
    for (int m = 0; m < n_; ++m) out.push_back(apply(m, p));
    return out;
  }

  /// The m that brings g_m P closest to Q under `metric`; ties go to the smallest m.
  int closest_element(const Pose& p, const Pose& q, const PoseMetric<Scalar>& metric = {}) const {
    int best = 0;
    Scalar best_d = std::numeric_limits<Scalar>::infinity();
    const Vector2 r = p.translation() - center_, target = q.translation() - center_;
    const Scalar lambda2 = metric.lambda * metric.lambda;
    for (int m = 0; m < n_; ++m) {
      const Scalar dth = angle_diff(p.heading() + angles_[static_cast<std::size_t>(m)], q.heading());
      const Scalar d = (rotations_[static_cast<std::size_t>(m)] * r - target).squaredNorm() + lambda2 * dth * dth;
      if (d < best_d) {
        best_d = d;
        best = m;
      }
    }
    return best;
  }

  /// min_m d(g_m P, Q): the distance between the orbits of P and Q, what map-based sensing can identify.
  Scalar distance_modulo_orbit(const Pose& p, const Pose& q, const PoseMetric<Scalar>& metric = {}) const {
    return metric(apply(closest_element(p, q, metric), p), q);
  }

  /// The element of the orbit of P whose heading lies in the fundamental interval [−π/n, π/n).
  ///
  /// Since g_m adds 2πm/n to the heading and leaves nothing else fixed, the set of poses with heading in
  /// [−π/n, π/n) is a fundamental domain of the action on SE(2) — well defined also on the centre,
  /// where a wedge of positions would not be.
  Pose canonical(const Pose& p) const { return apply(canonical_element(p), p); }

  /// The m with g_m P = canonical(P).
  int canonical_element(const Pose& p) const {
    using std::floor;
    const Scalar step = Scalar(2) * pi_v<Scalar> / Scalar(n_);
    // Shift so that the fundamental interval starts at 0, then count whole steps.
    const Scalar shifted = wrap_angle_positive(p.heading() + step / Scalar(2));
    int k = static_cast<int>(floor(shifted / step));
    if (k >= n_) k = n_ - 1;  // shifted can round to exactly 2π
    return inverse(k);
  }

  template <class Other>
  SymmetryGroup<Other> cast() const {
    std::vector<MirrorAxis<Other>> axes;
    for (const auto& a : mirror_axes_) axes.emplace_back(a.point.template cast<Other>(), Other(a.angle));
    return SymmetryGroup<Other>(n_, center_.template cast<Other>(), std::move(axes));
  }

 private:
  int n_;
  Vector2 center_;
  std::vector<Axis> mirror_axes_;
  std::vector<Scalar> angles_;
  std::vector<Matrix2, Eigen::aligned_allocator<Matrix2>> rotations_;
};

using SymmetryGroupd = SymmetryGroup<double>;
using SymmetryGroupf = SymmetryGroup<float>;

}  // namespace reorient
