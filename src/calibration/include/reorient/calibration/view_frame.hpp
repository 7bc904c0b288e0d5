#pragma once
/// @file
/// ViewFrame: one camera image of the hall with where it was taken from — the input of the cylinder's
/// calibration (docs/calibration.md, "The cylinder"). A recorded stream carries the training phase's
/// views (trials/stream.hpp, record 'V').

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "reorient/error.hpp"
#include "reorient/geometry/pinhole_camera.hpp"
#include "reorient/geometry/pose2.hpp"

namespace reorient::calibration {

struct ViewFrame {
  Pose2d pose;                       ///< the pose the localization held (trusted: the training phase), world frame
  double head_yaw{0}, head_pitch{0};  ///< rad, the head joints' readings
  int width{0}, height{0};           ///< px; the image is width × height YUYV 4:2:2
  std::vector<std::uint8_t> yuyv;    ///< 2 · width · height bytes, row-major, Y0 U Y1 V per pixel pair
};

/// A view of `width` × `height` YUYV pixels copied from `yuyv` (2 · width · height bytes, rows packed).
inline ViewFrame view_frame(const Pose2d& pose, double head_yaw, double head_pitch, int width, int height,
                            const std::uint8_t* yuyv) {
  ViewFrame v;
  v.pose = pose;
  v.head_yaw = head_yaw;
  v.head_pitch = head_pitch;
  v.width = width;
  v.height = height;
  v.yuyv.assign(yuyv, yuyv + 2 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  return v;
}

/// Why an image of `width` × `height` px cannot be a view of `camera` (another size), or nullopt.
inline std::optional<std::string> view_size_defect(int width, int height, const PinholeCamerad& camera) {
  if (width == camera.width() && height == camera.height()) return std::nullopt;
  return detail::concat("view of ", width, " x ", height, " px, the camera's images are ", camera.width(), " x ",
                        camera.height());
}

/// Why `v` cannot be a view of `camera` (another size, or not 2 bytes per pixel), or nullopt.
inline std::optional<std::string> view_frame_defect(const ViewFrame& v, const PinholeCamerad& camera) {
  if (auto size = view_size_defect(v.width, v.height, camera)) return size;
  const std::size_t bytes = 2 * static_cast<std::size_t>(v.width) * static_cast<std::size_t>(v.height);
  if (v.yuyv.size() != bytes) return detail::concat("view holds ", v.yuyv.size(), " bytes, YUYV needs ", bytes);
  return std::nullopt;
}

}  // namespace reorient::calibration
