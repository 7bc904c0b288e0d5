#pragma once
/// @file
/// ViewParticle: one hypothesis of the point on the cylinder wall at which the camera's optical axis
/// points (thesis §3.5.1, Fig. 3.14), and the geometry that links a camera to the wall: the view vector
/// of a wall point (eq. 3.19) and the wall point of a view direction (the ray–cylinder intersection set
/// up by eq. 3.28–3.30, derived anew at intersect_wall because the printed quadratic is wrong).
///
/// A particle is stored in the cylinder's polar coordinates (θ about the cylinder centre, height z; the
/// radius is the cylinder's), with the id of the tile containing it and its weight. Heights are kept on
/// the tile band [z_min, z_max): a view ray that meets the wall above or below the band is represented by
/// the nearest band point, so that every particle has a tile to be measured against. The polar angle is
/// what the confidences use; z only selects the row.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Core>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/camera_mount.hpp"
#include "reorient/geometry/pose2.hpp"

namespace reorient {

/// A point on the cylinder wall in polar coordinates about the cylinder centre (thesis eq. 3.7).
template <class Scalar>
struct WallPoint {
  Scalar theta{0};  ///< rad, polar angle about the cylinder centre, in [−π, π)
  Scalar z{0};      ///< m, height above the ground
};

/// A view hypothesis (thesis §3.5.1): wall point, its tile t_i and its weight ρ_i.
template <class Scalar>
struct ViewParticle {
  Scalar theta{0};   ///< rad, polar angle of the wall point about the cylinder centre, in [−π, π)
  Scalar z{0};       ///< m, height of the wall point, on the band [z_min, z_max)
  int tile{0};       ///< the tile containing (θ, z); kept in step by place_view_particle
  Scalar weight{1};  ///< importance weight; the filter keeps the set's weights summing to 1
};

/// Clamps a height onto the tile band [z_min, z_max) (the upper edge itself belongs to no tile).
template <class Scalar>
Scalar clamp_to_band(const Cylinder<Scalar>& cylinder, Scalar z) {
  const Scalar lo = cylinder.params().z_min;
  const Scalar hi = std::nextafter(cylinder.params().z_max, lo);
  return std::min(std::max(z, lo), hi);
}

/// A particle at (θ, z): θ wrapped, z clamped onto the band, tile looked up.
template <class Scalar>
ViewParticle<Scalar> place_view_particle(const Cylinder<Scalar>& cylinder, Scalar theta, Scalar z,
                                         Scalar weight = Scalar(1)) {
  using std::isfinite;
  REORIENT_CHECK(isfinite(theta) && isfinite(z), "place_view_particle: theta and z must be finite, got (", theta, ", ",
                 z, ")");
  ViewParticle<Scalar> p;
  p.theta = wrap_angle(theta);
  p.z = clamp_to_band(cylinder, z);
  p.tile = cylinder.tile_at(p.theta, p.z);
  p.weight = weight;
  return p;
}

/// The particle's wall point p_s in world coordinates (thesis eq. 3.7).
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> wall_point(const Cylinder<Scalar>& cylinder, const ViewParticle<Scalar>& p) {
  return cylinder.point(p.theta, p.z);
}

/// The view vector v_s = p_s − p_c from the camera centre to the particle (thesis eq. 3.19).
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> view_vector(const Cylinder<Scalar>& cylinder, const ViewParticle<Scalar>& p,
                                        const Eigen::Matrix<Scalar, 3, 1>& camera_center) {
  return wall_point(cylinder, p) - camera_center;
}

/// Where a camera is and where its optical axis points, in the world frame.
///
/// This is the filter's whole knowledge of the camera: the centre p_c of eq. 3.20 and the axis as a
/// heading and an elevation. Build it with camera_view (2-D robot pose + head joints, the NAO case) or
/// camera_view_from_axis (any 3-D centre and axis, e.g. from CameraExtrinsics).
template <class Scalar>
struct CameraView {
  Eigen::Matrix<Scalar, 3, 1> center{Eigen::Matrix<Scalar, 3, 1>::Zero()};  ///< m, optical centre, world
  Scalar yaw{0};        ///< rad, world heading of the optical axis (about z, from x)
  Scalar elevation{0};  ///< rad, angle of the optical axis above the horizontal (up positive)

  /// Throws InvalidArgument naming the first non-finite field.
  void validate() const {
    using std::abs;
    using std::isfinite;
    REORIENT_CHECK(center.allFinite(), "CameraView: centre must be finite, got (", center.x(), ", ", center.y(), ", ",
                   center.z(), ")");
    REORIENT_CHECK(isfinite(yaw), "CameraView: yaw must be finite, got ", yaw);
    REORIENT_CHECK(isfinite(elevation) && abs(elevation) < pi_v<Scalar> / Scalar(2),
                   "CameraView: elevation must be in (-pi/2, pi/2) rad, got ", elevation);
  }
};

/// The camera's view in the previous and the current frame.
template <class Scalar>
struct CameraMotion {
  CameraView<Scalar> previous;
  CameraView<Scalar> current;

  /// No motion: the first frame, or a camera that did not move.
  static CameraMotion stationary(const CameraView<Scalar>& view) { return CameraMotion{view, view}; }

  Scalar yaw_change() const { return angle_diff(current.yaw, previous.yaw); }
  Scalar elevation_change() const { return current.elevation - previous.elevation; }
  Scalar translation() const { return (current.center - previous.center).template head<2>().norm(); }

  void validate() const {
    previous.validate();
    current.validate();
  }
};

/// The camera view of a robot at `robot` with head joints `head_yaw` (left positive) and `head_pitch`
/// (down positive, the NAO's HeadYaw/HeadPitch signs).
template <class Scalar>
CameraView<Scalar> camera_view(const Pose2<Scalar>& robot, Scalar head_yaw, Scalar head_pitch,
                               const CameraMount<Scalar>& mount = {}) {
  using std::cos;
  using std::isfinite;
  using std::sin;
  REORIENT_CHECK(isfinite(head_yaw), "camera_view: head_yaw must be finite, got ", head_yaw);
  REORIENT_CHECK(isfinite(head_pitch), "camera_view: head_pitch must be finite, got ", head_pitch);
  mount.validate();
  // The joint offset (forward, up) turned by the head pitch about y (down positive), then by yaw.
  const Scalar ahead = mount.forward * cos(head_pitch) + mount.up * sin(head_pitch);
  const Scalar above = -mount.forward * sin(head_pitch) + mount.up * cos(head_pitch);
  const Scalar yaw = robot.heading() + head_yaw;
  CameraView<Scalar> v;
  const Eigen::Matrix<Scalar, 2, 1> xy = robot.translation() + ahead * Eigen::Matrix<Scalar, 2, 1>(cos(yaw), sin(yaw));
  v.center << xy.x(), xy.y(), mount.neck_height + above;
  v.yaw = wrap_angle(yaw);
  v.elevation = -(head_pitch + mount.camera_pitch);
  v.validate();
  return v;
}

/// The camera view of an optical centre and an axis direction, both in the world frame.
template <class Scalar>
CameraView<Scalar> camera_view_from_axis(const Eigen::Matrix<Scalar, 3, 1>& center,
                                         const Eigen::Matrix<Scalar, 3, 1>& axis) {
  using std::atan2;
  using std::hypot;
  REORIENT_CHECK(axis.allFinite() && axis.template head<2>().norm() > Scalar(0),
                 "camera_view_from_axis: the axis must be finite and not vertical, got (", axis.x(), ", ", axis.y(),
                 ", ", axis.z(), ")");
  CameraView<Scalar> v;
  v.center = center;
  v.yaw = atan2(axis.y(), axis.x());
  v.elevation = atan2(axis.z(), hypot(axis.x(), axis.y()));
  v.validate();
  return v;
}

/// Horizontal range t > 0 at which the ray from `origin` (xy) with heading ψ meets the wall, or nullopt
/// when the origin is not strictly inside the cylinder (or not finite).
///
/// Derivation (replaces thesis eq. 3.28–3.30). Let q = origin − the wall's centre (Cylinder::wall_center) and d = (cos ψ, sin ψ), |d| = 1.
/// The ray point origin + t·d is on the wall iff |q + t·d|² = r², i.e.
///
///     t² + 2 (q·d) t + (|q|² − r²) = 0.
///
/// With b = q·d and k = r² − |q|²: t = −b ± √(b² + k). Inside the cylinder k > 0, so the two roots have
/// product −k < 0: exactly one is positive, t = −b + √(b² + k), and no choice between roots is needed.
/// For b > 0 that difference cancels; the equal form t = k / (b + √(b² + k)) is used there instead.
///
/// The thesis' eq. 3.29 writes the linear coefficient as v·p, dropping the factor 2, and eq. 3.30 writes
/// (b ± √(b² − 4ac)) / 2a, with the sign of b flipped; eq. 3.28 also puts the centre at the origin.
template <class Scalar>
std::optional<Scalar> intersect_wall(const Cylinder<Scalar>& cylinder, const Eigen::Matrix<Scalar, 2, 1>& origin,
                                     Scalar heading) {
  using std::cos;
  using std::isfinite;
  using std::sin;
  using std::sqrt;
  if (!origin.allFinite() || !isfinite(heading)) return std::nullopt;
  // The wall's own centre (cylinder.hpp, "Wall offset"); the polar angle of the hit stays about center().
  const Eigen::Matrix<Scalar, 2, 1> q = origin - cylinder.wall_center();
  const Scalar r = cylinder.radius();
  const Scalar k = r * r - q.squaredNorm();
  if (!(k > Scalar(0))) return std::nullopt;
  const Scalar b = q.x() * cos(heading) + q.y() * sin(heading);
  const Scalar s = sqrt(b * b + k);
  return b > Scalar(0) ? k / (b + s) : s - b;
}

/// The wall point hit by the ray from `centre` with heading ψ and elevation e (not clamped onto the
/// band), or nullopt when the centre is not inside the cylinder.
template <class Scalar>
std::optional<WallPoint<Scalar>> wall_point_of_ray(const Cylinder<Scalar>& cylinder,
                                                   const Eigen::Matrix<Scalar, 3, 1>& center, Scalar heading,
                                                   Scalar elevation) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::tan;
  const Eigen::Matrix<Scalar, 2, 1> origin = center.template head<2>();
  const auto t = intersect_wall(cylinder, origin, heading);
  if (!t) return std::nullopt;
  const Eigen::Matrix<Scalar, 2, 1> hit =
      origin + *t * Eigen::Matrix<Scalar, 2, 1>(cos(heading), sin(heading)) - cylinder.center();
  return WallPoint<Scalar>{atan2(hit.y(), hit.x()), center.z() + *t * tan(elevation)};
}

/// The expected view point of a camera: where its optical axis meets the wall (nullopt when the camera
/// is not inside the cylinder). This is what the pose estimate says the robot looks at (§3.6).
template <class Scalar>
std::optional<WallPoint<Scalar>> expected_view_point(const Cylinder<Scalar>& cylinder, const CameraView<Scalar>& view) {
  return wall_point_of_ray(cylinder, view.center, view.yaw, view.elevation);
}

}  // namespace reorient
