#pragma once
/// @file
/// A chart of series over a common x axis (e.g. e_mθ over time from `reorient replay --csv`, one series
/// per configuration): the filter experiments' figures (docs/experiments.md). NaN in y is a gap.

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace reorient::plots {

struct Series {
  std::string label;
  std::vector<double> x, y;  ///< equal lengths; NaN y values are not drawn
};

struct SeriesChart {
  std::string title, x_label, y_label;
  /// The y range; absent: from the data (with 0 included when all values are positive).
  std::optional<double> y_min, y_max;
  /// Shade x < 0 (the training phase of a trial's time axis) and mark x = 0.
  bool shade_negative_x{false};
};

/// The series (BGR, 8 bit, 1200 × 560): lines in distinct colours, a legend on the right. InvalidArgument
/// for no series, a series whose x and y differ in length or hold no finite point, non-finite x, or a
/// y range that is empty or not finite.
cv::Mat plot_series(const std::vector<Series>& series, const SeriesChart& chart);

}  // namespace reorient::plots
