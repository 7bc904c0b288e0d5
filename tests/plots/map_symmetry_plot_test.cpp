// The map-symmetry picture: matched geometry in one colour, unmatched regions in another, and bad
// drawings refused with the reason.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <opencv2/core.hpp>

#include "reorient/error.hpp"
#include "reorient/plots/map_symmetry.hpp"

using reorient::plots::MapDrawing;
using reorient::plots::plot_map_symmetry;
using Catch::Contains;

namespace {

MapDrawing square_hall() {
  MapDrawing d;
  const Eigen::Vector2d c[4] = {{-5, -5}, {5, -5}, {5, 5}, {-5, 5}};
  for (int k = 0; k < 4; ++k) d.segments.emplace_back(c[k], c[(k + 1) % 4]);
  d.segments.emplace_back(Eigen::Vector2d(2, 1.5), Eigen::Vector2d(3, 1.5));  // a desk
  d.center = Eigen::Vector2d::Zero();
  d.axis_angles = {0.0, 0.785};
  d.title = "square hall";
  return d;
}

/// Pixels of exactly this BGR colour's dominant channel: red (B, G < 80, R > 180) or green (G > 90, R, B < 80).
int count(const cv::Mat& img, bool red) {
  int n = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      if (red ? (p[2] > 180 && p[1] < 80 && p[0] < 80) : (p[1] > 90 && p[2] < 80 && p[0] < 80)) ++n;
    }
  return n;
}

}  // namespace

TEST_CASE("plot_map_symmetry draws unmatched regions red and the rest green", "[plots]") {
  MapDrawing d = square_hall();
  const cv::Mat all_matched = plot_map_symmetry(d, 600);
  CHECK(all_matched.cols == 600);
  CHECK(all_matched.type() == CV_8UC3);
  CHECK(count(all_matched, true) == 0);
  const int green = count(all_matched, false);
  CHECK(green > 0);
  d.unmatched.emplace_back(Eigen::Vector2d(2.5, 1.5), 1.0);
  const cv::Mat with_desk = plot_map_symmetry(d, 600);
  CHECK(count(with_desk, true) > 20);
  CHECK(count(with_desk, false) < green);
}

TEST_CASE("plot_map_symmetry refuses empty or broken drawings", "[plots]") {
  CHECK_THROWS_WITH(plot_map_symmetry(MapDrawing{}), Contains("no geometry"));
  MapDrawing d = square_hall();
  CHECK_THROWS_WITH(plot_map_symmetry(d, 50), Contains("width_px"));
  d.segments.emplace_back(Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0), Eigen::Vector2d(1, 1));
  CHECK_THROWS_WITH(plot_map_symmetry(d), Contains("non-finite"));
}
