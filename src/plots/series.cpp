#include "reorient/plots/series.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "reorient/error.hpp"
#include "drawing.hpp"

namespace reorient::plots {

using namespace drawing;

cv::Mat plot_series(const std::vector<Series>& series, const SeriesChart& chart) {
  REORIENT_CHECK(!series.empty(), "plot_series: no series");
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Series& s : series) {
    REORIENT_CHECK(s.x.size() == s.y.size(), "plot_series: series '", s.label, "' has ", s.x.size(), " x and ",
                   s.y.size(), " y values");
    std::size_t finite = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      REORIENT_CHECK(std::isfinite(s.x[i]), "plot_series: series '", s.label, "': x[", i, "] is not finite");
      if (!std::isfinite(s.y[i])) continue;
      ++finite;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
    REORIENT_CHECK(finite > 0, "plot_series: series '", s.label, "' has no finite point");
  }
  if (y0 > 0) y0 = 0;
  if (chart.y_min) y0 = *chart.y_min;
  if (chart.y_max) y1 = *chart.y_max;
  const bool given = chart.y_min || chart.y_max;
  REORIENT_CHECK(std::isfinite(y0) && std::isfinite(y1) && (y0 < y1 || !given), "plot_series: the y range [", y0,
                 ", ", y1, "] is empty or not finite");
  if (y1 <= y0) y1 = y0 + 1;  // every value the same
  if (x1 <= x0) x1 = x0 + 1;

  const int W = 1200, H = 560, left = 80, right = 260, top = 60, bottom = 70;
  cv::Mat img(H, W, CV_8UC3, kWhite);
  const Chart c{cv::Rect(left, top, W - left - right, H - top - bottom), x0, x1, y0, y1};
  if (chart.shade_negative_x && x0 < 0)
    cv::rectangle(img, {c.x(x0), top}, {c.x(std::min(0.0, x1)), top + c.area.height}, kTrainingShade, cv::FILLED);
  draw_frame(img, c, chart.x_label, chart.y_label, chart.title);
  if (chart.shade_negative_x && x0 < 0 && x1 > 0) dashed_vline(img, c.x(0), top, top + c.area.height, kBlack, 2);

  // Values outside a fixed y range are drawn on its edge.
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const cv::Scalar colour = series_colour(static_cast<int>(k));
    for (std::size_t i = 1; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i - 1]) || !std::isfinite(s.y[i])) continue;
      const cv::Point a{c.x(s.x[i - 1]), c.y(std::clamp(s.y[i - 1], y0, y1))};
      const cv::Point b{c.x(s.x[i]), c.y(std::clamp(s.y[i], y0, y1))};
      cv::line(img, a, b, colour, 2, cv::LINE_8);  // thousands of segments: no antialiasing keeps the PNG small
    }
    legend_entry(img, {left + c.area.width + 15, top + 20 + 24 * static_cast<int>(k)}, colour, s.label);
  }
  if (chart.shade_negative_x && x0 < 0)
    legend_training(img, {left + c.area.width + 15, top + 20 + 24 * static_cast<int>(series.size())});
  return img;
}

}  // namespace reorient::plots
