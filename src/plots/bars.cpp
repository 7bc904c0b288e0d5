#include "reorient/plots/bars.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "reorient/error.hpp"
#include "drawing.hpp"

namespace reorient::plots {

using namespace drawing;

cv::Mat plot_bars(const BarChart& c) {
  REORIENT_CHECK(!c.groups.empty() && !c.series.empty(), "plot_bars: no groups or no series");
  REORIENT_CHECK(std::isfinite(c.y_max) && c.y_max > 0, "plot_bars: y_max must be finite and > 0, got ", c.y_max);
  REORIENT_CHECK(c.values.size() == c.groups.size(), "plot_bars: ", c.values.size(), " rows of values for ",
                 c.groups.size(), " groups");
  for (std::size_t g = 0; g < c.values.size(); ++g) {
    REORIENT_CHECK(c.values[g].size() == c.series.size(), "plot_bars: group '", c.groups[g], "' has ",
                   c.values[g].size(), " values for ", c.series.size(), " series");
    for (double v : c.values[g])
      REORIENT_CHECK(std::isnan(v) || (v >= 0 && v <= c.y_max), "plot_bars: group '", c.groups[g], "': value ", v,
                     " outside [0, ", c.y_max, "]");
  }
  // The legend sits right of the chart: as wide as its longest entry.
  int legend_w = 0;
  for (const std::string& s : c.series) legend_w = std::max(legend_w, legend_entry_width(s));
  const int W = 1200, H = 600, left = 80, right = std::max(170, legend_w + 30), top = 60, bottom = 110;
  cv::Mat img(H, W, CV_8UC3, kWhite);
  const Chart chart{cv::Rect(left, top, W - left - right, H - top - bottom), 0.0, static_cast<double>(c.groups.size()),
                    0.0, c.y_max};
  draw_frame(img, chart, "", c.y_label, c.title, 0, 5);
  const double group_w = static_cast<double>(chart.area.width) / static_cast<double>(c.groups.size());
  const double bar_w = group_w * 0.8 / static_cast<double>(c.series.size());
  for (std::size_t g = 0; g < c.groups.size(); ++g) {
    const double x0 = chart.area.x + group_w * (static_cast<double>(g) + 0.1);
    for (std::size_t s = 0; s < c.series.size(); ++s) {
      const double v = c.values[g][s];
      if (std::isnan(v)) continue;
      const int xa = static_cast<int>(std::lround(x0 + bar_w * static_cast<double>(s)));
      const int xb = static_cast<int>(std::lround(x0 + bar_w * static_cast<double>(s + 1))) - 2;
      cv::rectangle(img, {xa, chart.y(v)}, {xb, chart.y(0)}, series_colour(static_cast<int>(s)), cv::FILLED);
      text_centered(img, fmt(v, 0), {(xa + xb) / 2, chart.y(v) - 4}, 0.35, kBlack);
    }
    // Group labels in two lines when long: scenario names are.
    const std::string& label = c.groups[g];
    const int cx = static_cast<int>(std::lround(chart.area.x + group_w * (static_cast<double>(g) + 0.5)));
    const auto cut = label.size() > 14 ? label.find('-', label.size() / 2 - 2) : std::string::npos;
    if (cut == std::string::npos) {
      text_centered(img, label, {cx, chart.area.y + chart.area.height + 22}, 0.38, kBlack);
    } else {
      text_centered(img, label.substr(0, cut + 1), {cx, chart.area.y + chart.area.height + 22}, 0.38, kBlack);
      text_centered(img, label.substr(cut + 1), {cx, chart.area.y + chart.area.height + 40}, 0.38, kBlack);
    }
  }
  for (std::size_t s = 0; s < c.series.size(); ++s)
    legend_entry(img, {chart.area.x + chart.area.width + 15, top + 20 + 24 * static_cast<int>(s)},
                 series_colour(static_cast<int>(s)), c.series[s]);
  return img;
}

}  // namespace reorient::plots
