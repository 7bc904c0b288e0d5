// Grouped bars: a bar's height follows its value (a higher value colours pixels higher up), a NaN value
// draws no bar, and tables that cannot be drawn are refused with the reason.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/error.hpp"
#include "reorient/plots/bars.hpp"

using Catch::Contains;
using reorient::InvalidArgument;
using reorient::plots::BarChart;
using reorient::plots::plot_bars;

namespace {

BarChart one_bar(double v) {
  BarChart c;
  c.title = "t";
  c.y_label = "%";
  c.groups = {"a"};
  c.series = {"s"};
  c.values = {{v}};
  return c;
}

/// The topmost row holding the first series' colour (BGR 160, 110, 0) in the plotting area, or -1.
int top_of_bar(const cv::Mat& img) {
  for (int r = 61; r < 600 - 110; ++r)
    for (int c = 81; c < 1200 - 170; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      if (p[0] == 160 && p[1] == 110 && p[2] == 0) return r;
    }
  return -1;
}

}  // namespace

TEST_CASE("A bar is as high as its value, and a NaN value draws none", "[plots][bars]") {
  const cv::Mat low = plot_bars(one_bar(20)), high = plot_bars(one_bar(80));
  CHECK(low.cols == 1200);
  CHECK(low.rows == 600);
  CHECK(low.type() == CV_8UC3);
  const int top_low = top_of_bar(low), top_high = top_of_bar(high);
  REQUIRE(top_low > 0);
  REQUIRE(top_high > 0);
  // 60 percentage points of the 430 px axis (0 … 100) lie between the two tops.
  CHECK(std::abs((top_low - top_high) - 0.6 * 430) <= 2);
  CHECK(top_of_bar(plot_bars(one_bar(std::nan("")))) == -1);
}

TEST_CASE("The legend is as wide as its longest entry and never cut at the image's edge", "[plots][bars]") {
  for (const std::string name : {"s", "a-rather-long-system-name", "an-even-longer-name-for-a-system-of-ours"}) {
    INFO(name);
    BarChart c = one_bar(50);
    c.series = {name};
    const cv::Mat img = plot_bars(c);
    // The rightmost 10 columns stay white.
    bool white = true;
    for (int r = 0; r < img.rows; ++r)
      for (int col = img.cols - 10; col < img.cols; ++col) white = white && img.at<cv::Vec3b>(r, col) == cv::Vec3b(255, 255, 255);
    CHECK(white);
    // The bar is still drawn.
    bool bar = false;
    for (int r = 0; r < img.rows && !bar; ++r)
      for (int col = 0; col < img.cols && !bar; ++col) {
        const cv::Vec3b p = img.at<cv::Vec3b>(r, col);
        bar = p[0] == 160 && p[1] == 110 && p[2] == 0;
      }
    CHECK(bar);
  }
}

TEST_CASE("Bar tables that cannot be drawn are refused with the reason", "[plots][bars]") {
  BarChart c = one_bar(50);
  c.groups.clear();
  CHECK_THROWS_WITH(plot_bars(c), Contains("no groups"));
  c = one_bar(50);
  c.values = {{1}, {2}};
  CHECK_THROWS_WITH(plot_bars(c), Contains("2 rows of values for 1 groups"));
  c = one_bar(50);
  c.values = {{1, 2}};
  CHECK_THROWS_WITH(plot_bars(c), Contains("group 'a' has 2 values for 1 series"));
  CHECK_THROWS_AS(plot_bars(one_bar(101)), InvalidArgument);
  CHECK_THROWS_WITH(plot_bars(one_bar(-1)), Contains("outside [0, 100]"));
  c = one_bar(50);
  c.y_max = 0;
  CHECK_THROWS_WITH(plot_bars(c), Contains("y_max must be finite and > 0"));
}
