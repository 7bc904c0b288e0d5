#pragma once
/// @file
/// PinholeCamera (intrinsics, thesis §3.1 eq. 3.10–3.12) and CameraExtrinsics (the camera's pose on the
/// robot and the world → camera chain M_ext = M_C^R · M_R^W of eq. 3.8–3.9).
///
/// Frames (right-handed, metres, radians):
///  - world W: the map's frame, z up; a robot's 2-D pose (Pose2) lives in its xy-plane.
///  - robot R: origin on the ground below the robot, x forward, y left, z up; P(p^R) = p^W for the pose P.
///  - camera C: origin at the optical centre, x right, y down, z forward along the optical axis (the usual
///    computer-vision convention, the one OpenCV uses).
///  - image: u right, v down, in pixels; pixel (c, r) covers [c, c+1) × [r, r+1), so its centre is at
///    (c + ½, r + ½) and the image spans [0, width] × [0, height].
///
/// Projection: u = fx·x/z + ox, v = fy·y/z + oy. Eq. 3.10 writes the same map with minus signs because the
/// thesis' camera frame has x left and y up; ours is that frame turned by π about the optical axis
/// (x_ours = −x_thesis, y_ours = −y_thesis, z the same), which cancels both signs and leaves fx, fy > 0.

#include <cmath>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pose2.hpp"

namespace reorient {

template <class Scalar>
class PinholeCamera {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  /// Focal lengths and principal point in pixels, image size in pixels. Throws InvalidArgument naming
  /// the first bad value.
  PinholeCamera(Scalar fx, Scalar fy, Scalar ox, Scalar oy, int width, int height)
      : fx_(fx), fy_(fy), ox_(ox), oy_(oy), width_(width), height_(height) {
    using std::isfinite;
    REORIENT_CHECK(width >= 1 && height >= 1, "PinholeCamera: image size must be >= 1 x 1 pixels, got ", width, " x ",
                   height);
    REORIENT_CHECK(isfinite(fx) && fx > 0, "PinholeCamera: fx must be > 0 pixels, got ", fx);
    REORIENT_CHECK(isfinite(fy) && fy > 0, "PinholeCamera: fy must be > 0 pixels, got ", fy);
    REORIENT_CHECK(isfinite(ox) && isfinite(oy), "PinholeCamera: principal point must be finite, got (", ox, ", ", oy,
                   ")");
  }

  /// A camera with principal point at the image centre and the given full fields of view (radians).
  /// fx = (width/2) / tan(hfov/2), fy = (height/2) / tan(vfov/2).
  static PinholeCamera from_fov(int width, int height, Scalar hfov, Scalar vfov) {
    using std::isfinite;
    using std::tan;
    REORIENT_CHECK(isfinite(hfov) && hfov > 0 && hfov < pi_v<Scalar>,
                   "PinholeCamera::from_fov: hfov must be in (0, pi) rad, got ", hfov);
    REORIENT_CHECK(isfinite(vfov) && vfov > 0 && vfov < pi_v<Scalar>,
                   "PinholeCamera::from_fov: vfov must be in (0, pi) rad, got ", vfov);
    REORIENT_CHECK(width >= 1 && height >= 1, "PinholeCamera::from_fov: image size must be >= 1 x 1 pixels, got ",
                   width, " x ", height);
    const Scalar w = Scalar(width), h = Scalar(height);
    return PinholeCamera(w / Scalar(2) / tan(hfov / Scalar(2)), h / Scalar(2) / tan(vfov / Scalar(2)), w / Scalar(2),
                         h / Scalar(2), width, height);
  }

  /// NAO v4 and later (OV5640): 60.97° × 47.64°. The field of view does not depend on the resolution chosen.
  static PinholeCamera nao_v4(int width = 640, int height = 480) {
    return from_fov(width, height, degrees(Scalar(60.97)), degrees(Scalar(47.64)));
  }
  /// NAO v3.3, the thesis' robot: 47.8° × 36.8°.
  static PinholeCamera nao_v3_3(int width = 640, int height = 480) {
    return from_fov(width, height, degrees(Scalar(47.8)), degrees(Scalar(36.8)));
  }

  Scalar fx() const { return fx_; }
  Scalar fy() const { return fy_; }
  Scalar ox() const { return ox_; }
  Scalar oy() const { return oy_; }
  int width() const { return width_; }
  int height() const { return height_; }

  /// The intrinsic matrix K (the upper-left 3 × 3 of eq. 3.11's M_int, in our sign convention).
  Matrix3 matrix() const {
    Matrix3 k;
    k << fx_, 0, ox_, 0, fy_, oy_, 0, 0, 1;
    return k;
  }

  /// Image point of a camera-frame point (eq. 3.10/3.12); nullopt on or behind the camera plane (z <= 0),
  /// or when the division overflows.
  std::optional<Vector2> project(const Vector3& p) const {
    using std::isfinite;
    if (!(p.z() > Scalar(0))) return std::nullopt;
    const Vector2 uv(fx_ * p.x() / p.z() + ox_, fy_ * p.y() / p.z() + oy_);
    if (!isfinite(uv.x()) || !isfinite(uv.y())) return std::nullopt;
    return uv;
  }

  /// Direction (camera frame, z = 1, not normalised) of the ray through image point uv.
  Vector3 ray(const Vector2& uv) const { return Vector3((uv.x() - ox_) / fx_, (uv.y() - oy_) / fy_, Scalar(1)); }

  /// Whether uv lies in the image shrunk by `margin` pixels on every side (edges included).
  bool contains(const Vector2& uv, Scalar margin = Scalar(0)) const {
    return uv.x() >= margin && uv.x() <= Scalar(width_) - margin && uv.y() >= margin &&
           uv.y() <= Scalar(height_) - margin;
  }

 private:
  static Scalar degrees(Scalar d) { return d * pi_v<Scalar> / Scalar(180); }

  Scalar fx_, fy_, ox_, oy_;
  int width_, height_;
};

/// The camera's pose on the robot: camera_to_robot maps camera-frame points into the robot frame (its
/// translation is the optical centre in robot coordinates). Its inverse is the thesis' M_C^R (eq. 3.9).
template <class Scalar>
class CameraExtrinsics {
 public:
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Isometry3 = Eigen::Transform<Scalar, 3, Eigen::Isometry>;

  /// From the camera's pose in the robot frame; the rotation must be orthonormal with determinant +1.
  explicit CameraExtrinsics(const Isometry3& camera_to_robot) : camera_to_robot_(camera_to_robot) {
    using std::abs;
    REORIENT_CHECK(camera_to_robot.matrix().allFinite(), "CameraExtrinsics: camera_to_robot must be finite");
    const Matrix3 r = camera_to_robot.linear();
    const Scalar tol = Scalar(1e3) * Eigen::NumTraits<Scalar>::epsilon();
    REORIENT_CHECK((r.transpose() * r - Matrix3::Identity()).cwiseAbs().maxCoeff() <= tol &&
                       abs(r.determinant() - Scalar(1)) <= tol,
                   "CameraExtrinsics: camera_to_robot rotation must be orthonormal with determinant +1, got det ",
                   r.determinant());
    robot_to_camera_ = camera_to_robot_.inverse(Eigen::Isometry);
  }

  /// A camera on a pan-tilt head: the head joint (yaw about the robot's z, then pitch about the turned y)
  /// sits `neck_height` above the ground on the robot's z axis; the optical centre is `forward` ahead of
  /// and `up` above the joint in the head frame; the camera is pitched a further `camera_pitch` in the head,
  /// then turned by `camera_yaw` about its own −y axis and rolled by `camera_roll` about its optical axis.
  /// Positive pitch looks down, positive yaw looks left (the NAO's HeadPitch/HeadYaw signs).
  static CameraExtrinsics from_head(Scalar neck_height, Scalar forward, Scalar up, Scalar head_yaw, Scalar head_pitch,
                                    Scalar camera_pitch = Scalar(0), Scalar camera_yaw = Scalar(0),
                                    Scalar camera_roll = Scalar(0)) {
    using std::isfinite;
    REORIENT_CHECK(isfinite(neck_height), "CameraExtrinsics::from_head: neck_height must be finite, got ", neck_height);
    REORIENT_CHECK(isfinite(forward) && isfinite(up),
                   "CameraExtrinsics::from_head: camera offset must be finite, got (", forward, ", ", up, ")");
    REORIENT_CHECK(isfinite(head_yaw), "CameraExtrinsics::from_head: head_yaw must be finite, got ", head_yaw);
    REORIENT_CHECK(isfinite(head_pitch), "CameraExtrinsics::from_head: head_pitch must be finite, got ", head_pitch);
    REORIENT_CHECK(isfinite(camera_pitch) && isfinite(camera_yaw) && isfinite(camera_roll),
                   "CameraExtrinsics::from_head: camera pitch, yaw and roll must be finite, got ", camera_pitch, ", ",
                   camera_yaw, ", ", camera_roll);
    using AngleAxis = Eigen::AngleAxis<Scalar>;
    // A rotation by +pitch about y turns x (forward) towards −z: looking down.
    const Matrix3 head =
        (AngleAxis(head_yaw, Vector3::UnitZ()) * AngleAxis(head_pitch, Vector3::UnitY())).toRotationMatrix();
    const Matrix3 tilt = AngleAxis(camera_pitch, Vector3::UnitY()).toRotationMatrix();
    Isometry3 t = Isometry3::Identity();
    // In the camera frame (x right, y down, z forward): yaw left is a turn about −y, roll about z.
    const Matrix3 turn =
        (AngleAxis(-camera_yaw, Vector3::UnitY()) * AngleAxis(camera_roll, Vector3::UnitZ())).toRotationMatrix();
    t.linear() = head * tilt * optical_axes() * turn;
    t.translation() = Vector3(0, 0, neck_height) + head * Vector3(forward, 0, up);
    return CameraExtrinsics(t);
  }

  /// The NAO's top camera (v4 and later): 5.871 cm ahead of and 6.364 cm above the head-pitch joint,
  /// pitched 1.2° down. The default neck height puts the optical centre 0.5 m above the ground with the
  /// head level, about where it is in a standing posture with bent knees.
  static CameraExtrinsics nao_top_camera(Scalar head_yaw = Scalar(0), Scalar head_pitch = Scalar(0),
                                         Scalar neck_height = Scalar(0.43636)) {
    return from_head(neck_height, Scalar(0.05871), Scalar(0.06364), head_yaw, head_pitch,
                     Scalar(1.2) * pi_v<Scalar> / Scalar(180));
  }

  /// Maps camera-frame points into the robot frame.
  const Isometry3& camera_to_robot() const { return camera_to_robot_; }
  /// M_C^R of eq. 3.9: robot frame → camera frame.
  const Isometry3& robot_to_camera() const { return robot_to_camera_; }
  /// The optical centre in the robot frame.
  Vector3 center_in_robot() const { return camera_to_robot_.translation(); }

  /// The 2-D pose lifted to 3-D: robot frame → world frame (heading about z, on the ground).
  static Isometry3 robot_to_world(const Pose2<Scalar>& robot) {
    Isometry3 t = Isometry3::Identity();
    t.linear() = Eigen::AngleAxis<Scalar>(robot.heading(), Vector3::UnitZ()).toRotationMatrix();
    t.translation() = Vector3(robot.x(), robot.y(), Scalar(0));
    return t;
  }

  /// M_ext = M_C^R · M_R^W (eq. 3.9): world frame → camera frame for a robot at `robot`.
  Isometry3 world_to_camera(const Pose2<Scalar>& robot) const {
    return robot_to_camera_ * robot_to_world(robot).inverse(Eigen::Isometry);
  }

  /// The optical centre in the world frame (eq. 3.20).
  Vector3 center_in_world(const Pose2<Scalar>& robot) const { return robot_to_world(robot) * center_in_robot(); }

  /// The optical axis (camera +z), a unit vector in the world frame; with center_in_world it is what
  /// camera_view_from_axis (view_particle.hpp) needs.
  Vector3 optical_axis_in_world(const Pose2<Scalar>& robot) const {
    return robot_to_world(robot).linear() * camera_to_robot_.linear().col(2);
  }

  /// Columns: the camera's x (right), y (down), z (forward) axes in a forward-left-up frame.
  static Matrix3 optical_axes() {
    Matrix3 b;
    b << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    return b;
  }

 private:
  Isometry3 camera_to_robot_;
  Isometry3 robot_to_camera_;
};

using PinholeCamerad = PinholeCamera<double>;
using PinholeCameraf = PinholeCamera<float>;
using CameraExtrinsicsd = CameraExtrinsics<double>;
using CameraExtrinsicsf = CameraExtrinsics<float>;

}  // namespace reorient
