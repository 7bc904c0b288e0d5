#pragma once
/// @file
/// CameraMount: where a pan-tilt head carries the camera on the robot, and head_extrinsics(), the camera
/// extrinsics (CameraExtrinsics, pinhole_camera.hpp) of that mount for given head joints.
///
/// One mount for everything that places the camera: the renderer's image, the room-awareness' camera
/// views (camera_view() in features/room_awareness/view_particle.hpp) and the tile projection of
/// ReorientingLocalization; a mount given to all three makes the rendered image and the feature's views
/// agree. Head yaw left positive, head pitch down positive (the NAO's HeadYaw/HeadPitch signs), radians.

#include <cmath>

#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pinhole_camera.hpp"

namespace reorient {

/// Where the camera sits on the robot: a pan-tilt head (yaw about the robot's z, then pitch) whose joint
/// is `neck_height` above the ground; the optical centre is `forward` ahead of and `up` above the joint.
/// Defaults are the NAO v4+ top camera (the values CameraExtrinsics::nao_top_camera uses).
template <class Scalar>
struct CameraMount {
  Scalar neck_height{0.43636};                                    ///< m, head joint above the ground
  Scalar forward{0.05871};                                        ///< m, optical centre ahead of the joint, head frame
  Scalar up{0.06364};                                             ///< m, optical centre above the joint, head frame
  Scalar camera_pitch{Scalar(1.2) * pi_v<Scalar> / Scalar(180)};  ///< rad, axis pitched down in the head
  /// rad, the camera turned left in the head (about its own −y axis, after the pitch); 0 on the nominal
  /// NAO, a calibration's estimate on a real one (docs/calibration.md)
  Scalar camera_yaw{0};
  /// rad, the camera rolled clockwise seen from behind (about its optical axis, after the yaw)
  Scalar camera_roll{0};

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(neck_height) && isfinite(forward) && isfinite(up) && isfinite(camera_pitch) &&
                       isfinite(camera_yaw) && isfinite(camera_roll),
                   "CameraMount: all fields must be finite, got neck_height ", neck_height, ", forward ", forward,
                   ", up ", up, ", camera_pitch ", camera_pitch, ", camera_yaw ", camera_yaw, ", camera_roll ",
                   camera_roll);
  }
  bool operator==(const CameraMount& o) const {
    return neck_height == o.neck_height && forward == o.forward && up == o.up && camera_pitch == o.camera_pitch &&
           camera_yaw == o.camera_yaw && camera_roll == o.camera_roll;
  }
};

/// How far a camera sits from a mount: its yaw, pitch and roll in the head (rad; yaw left, pitch down,
/// roll clockwise seen from behind) and the neck height (m). A calibration's estimate, or the simulated
/// world's calibration errors.
template <class Scalar>
struct CameraMountOffsets {
  Scalar yaw{0}, pitch{0}, roll{0}, neck_height{0};
};

/// `mount` moved by `o`.
template <class Scalar>
CameraMount<Scalar> offset_mount(CameraMount<Scalar> mount, const CameraMountOffsets<Scalar>& o) {
  mount.camera_yaw += o.yaw;
  mount.camera_pitch += o.pitch;
  mount.camera_roll += o.roll;
  mount.neck_height += o.neck_height;
  return mount;
}

/// The extrinsics (M_ext, thesis eq. 3.8–3.9) of the camera on `mount` for the head joints: the same
/// camera camera_view() describes, for projecting tiles into the image.
template <class Scalar>
CameraExtrinsics<Scalar> head_extrinsics(const CameraMount<Scalar>& mount, Scalar head_yaw, Scalar head_pitch) {
  mount.validate();
  return CameraExtrinsics<Scalar>::from_head(mount.neck_height, mount.forward, mount.up, head_yaw, head_pitch,
                                             mount.camera_pitch, mount.camera_yaw, mount.camera_roll);
}

}  // namespace reorient
