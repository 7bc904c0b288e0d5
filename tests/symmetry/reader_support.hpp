#pragma once
// Helpers shared by the map model and reader tests: the message of an expected InputError, point
// comparison, a temporary folder that removes itself, and a map_server grid written into one.

#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <system_error>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "reorient/error.hpp"

namespace reorient::testing {

/// The message of the InputError `f` throws; fails the test if it throws nothing (any other exception
/// escapes and fails the test too).
inline std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("expected reorient::InputError, nothing was thrown");
  return {};
}

inline bool near(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double tol = 1e-9) {
  return (a - b).norm() <= tol;
}

/// A fresh folder under the system's temporary directory, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = std::filesystem::temp_directory_path() /
            ("reorient_readers_" + std::to_string(rd()) + "_" + std::to_string(stamp));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

 private:
  std::filesystem::path path_;
};

/// The map_server keys of a grid at 0.1 m per cell with its origin at the world origin.
inline constexpr const char* kGridKeys =
    "resolution: 0.1\n"
    "origin: [0.0, 0.0, 0.0]\n"
    "negate: 0\n"
    "occupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";

/// Writes `image` and a map_server YAML naming it; returns the YAML path.
inline std::string write_grid(const TempDir& dir, const cv::Mat& image, const std::string& keys = kGridKeys,
                              const std::string& image_name = "map.pgm") {
  REQUIRE(cv::imwrite((dir.path() / image_name).string(), image));
  return dir.write("map.yaml", "image: " + image_name + "\n" + keys);
}

}  // namespace reorient::testing
