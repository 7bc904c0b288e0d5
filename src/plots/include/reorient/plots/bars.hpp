#pragma once
/// @file
/// Grouped bars: one group per row of a table (e.g. a trial scenario), one bar per series within it
/// (e.g. a system), for the closed-loop figure of docs/experiments.md.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace reorient::plots {

struct BarChart {
  std::string title, y_label;
  std::vector<std::string> groups;  ///< labels along the x axis
  std::vector<std::string> series;  ///< legend labels, one colour each
  /// values[g][s]: group g's bar of series s; NaN: no bar (not measured).
  std::vector<std::vector<double>> values;
  double y_max{100};  ///< the axis runs from 0 to y_max
};

/// The chart (BGR, 8 bit, 1200 × 600), each bar labelled with its value. InvalidArgument for no group or
/// series, a values table whose shape is not groups × series, a value outside [0, y_max] or a y_max that
/// is not finite and positive.
cv::Mat plot_bars(const BarChart& chart);

}  // namespace reorient::plots
