// Series charts: the size and type every chart has, a line drawn where its values put it, and the
// inputs that cannot be drawn refused with the reason.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/error.hpp"
#include "reorient/plots/series.hpp"

using Catch::Contains;
using reorient::InvalidArgument;
using reorient::plots::plot_series;
using reorient::plots::Series;
using reorient::plots::SeriesChart;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The plotting area of every chart (series.cpp: 80 px left, 260 right, 60 top, 70 bottom of 1200 × 560).
const cv::Rect kArea(80, 60, 1200 - 80 - 260, 560 - 60 - 70);

/// Pixels of the first series' colour (BGR 160, 110, 0; antialiased edges included) in `rows` of the area.
int first_colour_pixels(const cv::Mat& img, int row_begin, int row_end) {
  int n = 0;
  for (int r = row_begin; r < row_end; ++r)
    for (int c = kArea.x + 1; c < kArea.x + kArea.width - 1; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      if (p[0] > 120 && p[1] > 70 && p[1] < 150 && p[2] < 60) ++n;
    }
  return n;
}

Series flat(double y) { return Series{"flat", {0.0, 1.0, 2.0, 3.0}, {y, y, y, y}}; }

SeriesChart unit_range() {
  SeriesChart chart;
  chart.y_min = 0.0;
  chart.y_max = 1.0;
  return chart;
}

}  // namespace

TEST_CASE("plot_series draws a 1200 x 560 BGR chart", "[plots][series]") {
  SeriesChart chart;
  chart.title = "e_mtheta";
  chart.shade_negative_x = true;
  const cv::Mat img = plot_series({Series{"a", {-2, -1, 0, 1}, {3, kNaN, 1, 2}}, flat(0.5)}, chart);
  CHECK(img.cols == 1200);
  CHECK(img.rows == 560);
  CHECK(img.type() == CV_8UC3);
  // One value the same everywhere, one point alone: still a chart.
  CHECK(plot_series({Series{"one", {4}, {7}}}, SeriesChart{}).size() == cv::Size(1200, 560));
}

TEST_CASE("plot_series draws a line at the height its values give on a fixed y range", "[plots][series]") {
  const int middle = kArea.y + kArea.height / 2;
  const cv::Mat low = plot_series({flat(0.2)}, unit_range());
  const cv::Mat high = plot_series({flat(0.8)}, unit_range());
  INFO("low: " << first_colour_pixels(low, kArea.y, middle) << " above, "
               << first_colour_pixels(low, middle, kArea.y + kArea.height) << " below");
  // The line spans the area's width: hundreds of pixels in one half, none in the other.
  CHECK(first_colour_pixels(low, middle, kArea.y + kArea.height) > 500);
  CHECK(first_colour_pixels(low, kArea.y, middle) == 0);
  CHECK(first_colour_pixels(high, kArea.y, middle) > 500);
  CHECK(first_colour_pixels(high, middle, kArea.y + kArea.height) == 0);
  // A value beyond the fixed range is drawn on its edge, inside the area.
  const cv::Mat clamped = plot_series({flat(5.0)}, unit_range());
  CHECK(first_colour_pixels(clamped, kArea.y, kArea.y + 4) > 500);
  // NaN values are gaps: a series whose every other value is NaN draws no segment.
  const cv::Mat gaps = plot_series({Series{"gaps", {0, 1, 2, 3}, {0.5, kNaN, 0.5, kNaN}}}, unit_range());
  CHECK(first_colour_pixels(gaps, kArea.y, kArea.y + kArea.height) == 0);
}

TEST_CASE("plot_series refuses what it cannot draw, naming the series", "[plots][series][errors]") {
  CHECK_THROWS_AS(plot_series({}, SeriesChart{}), InvalidArgument);
  CHECK_THROWS_WITH(plot_series({}, SeriesChart{}), Contains("no series"));
  CHECK_THROWS_WITH(plot_series({Series{"short", {0, 1, 2}, {0, 1}}}, SeriesChart{}),
                    Contains("'short'") && Contains("3 x and 2 y"));
  CHECK_THROWS_WITH(plot_series({Series{"bad x", {0, kNaN}, {0, 1}}}, SeriesChart{}),
                    Contains("'bad x'") && Contains("x[1] is not finite"));
  CHECK_THROWS_WITH(plot_series({Series{"bad x", {0, std::numeric_limits<double>::infinity()}, {0, 1}}}, SeriesChart{}),
                    Contains("x[1]"));
  CHECK_THROWS_WITH(plot_series({flat(0.5), Series{"empty", {0, 1}, {kNaN, kNaN}}}, SeriesChart{}),
                    Contains("'empty' has no finite point"));
  CHECK_THROWS_AS(plot_series({Series{"none", {}, {}}}, SeriesChart{}), InvalidArgument);
  SeriesChart empty_range = unit_range();
  empty_range.y_max = 0.0;
  CHECK_THROWS_WITH(plot_series({flat(0.5)}, empty_range), Contains("y range [0, 0]"));
  SeriesChart reversed = unit_range();
  reversed.y_min = 2.0;
  CHECK_THROWS_AS(plot_series({flat(0.5)}, reversed), InvalidArgument);
  SeriesChart infinite;
  infinite.y_max = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(plot_series({flat(0.5)}, infinite), InvalidArgument);
}
