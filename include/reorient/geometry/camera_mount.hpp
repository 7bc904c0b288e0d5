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

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(neck_height) && isfinite(forward) && isfinite(up) && isfinite(camera_pitch),
                   "CameraMount: all fields must be finite, got neck_height ", neck_height, ", forward ", forward,
                   ", up ", up, ", camera_pitch ", camera_pitch);
  }
};

/// The extrinsics (M_ext, thesis eq. 3.8–3.9) of the camera on `mount` for the head joints: the same
/// camera camera_view() describes, for projecting tiles into the image.
template <class Scalar>
CameraExtrinsics<Scalar> head_extrinsics(const CameraMount<Scalar>& mount, Scalar head_yaw, Scalar head_pitch) {
  mount.validate();
  return CameraExtrinsics<Scalar>::from_head(mount.neck_height, mount.forward, mount.up, head_yaw, head_pitch,
                                             mount.camera_pitch);
}

}  // namespace reorient
