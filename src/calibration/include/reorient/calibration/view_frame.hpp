#pragma once
/// @file
/// ViewFrame: one camera image of the hall with where it was taken from — the input of the cylinder's
/// calibration (docs/calibration.md, "The cylinder"). A recorded stream carries the training phase's
/// views (trials/stream.hpp, record 'V').

#include <cstdint>
#include <vector>

#include "reorient/geometry/pose2.hpp"

namespace reorient::calibration {

struct ViewFrame {
  Pose2d pose;                       ///< the pose the localization held (trusted: the training phase), world frame
  double head_yaw{0}, head_pitch{0};  ///< rad, the head joints' readings
  int width{0}, height{0};           ///< px; the image is width × height YUYV 4:2:2
  std::vector<std::uint8_t> yuyv;    ///< 2 · width · height bytes, row-major, Y0 U Y1 V per pixel pair
};

}  // namespace reorient::calibration
