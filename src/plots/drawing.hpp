#pragma once
// What every plot of the wing draws with: colours, text, tick steps, legend entries and the frame of a
// 2-D chart with its grid, ticks and axis labels. Internal to src/plots (not installed).

#include <functional>
#include <string>

#include <opencv2/core.hpp>

namespace reorient::plots::drawing {

extern const cv::Scalar kBlack, kWhite, kGrey, kLightGrey;

/// Distinct line colours, repeating after six.
cv::Scalar series_colour(int i);

/// `v` with `decimals` digits after the point.
std::string fmt(double v, int decimals);

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& colour, int thick = 1);
/// Text centred on at.x.
void text_centered(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& colour);
/// Text turned 90° counter-clockwise, centred vertically on `center_y`, its left edge at x.
void text_vertical(cv::Mat& img, const std::string& s, int x, int center_y, double scale, const cv::Scalar& colour);

/// A "nice" tick step (1, 2 or 5 × 10^k) giving roughly `target` ticks over `span`.
double nice_step(double span, int target);

void dashed_vline(cv::Mat& img, int x, int y0, int y1, const cv::Scalar& c, int thick);

/// The shade of a chart's training phase (the pose trusted, §4.3).
extern const cv::Scalar kTrainingShade;

/// The legend entry of that shade: a framed swatch and "training phase".
void legend_training(cv::Mat& img, cv::Point at);

/// Width of legend_entry(…, label) from its left end, in pixels.
int legend_entry_width(const std::string& label);

/// A legend line (or dot) in colour c and its label to the right.
void legend_entry(cv::Mat& img, cv::Point at, const cv::Scalar& c, const std::string& label, bool dot = false);

/// The plotting area of a chart: [x0, x1] × [y0, y1] in data units onto the pixel rectangle `area`.
struct Chart {
  cv::Rect area;
  double x0{0}, x1{1}, y0{0}, y1{1};
  int x(double v) const;
  int y(double v) const;
};

/// Grid lines and ticks every nice step (about `x_ticks`, `y_ticks` of them; x_ticks 0: none along x),
/// the frame, the axis labels and the title above.
void draw_frame(cv::Mat& img, const Chart& c, const std::string& x_label, const std::string& y_label,
                const std::string& title, int x_ticks = 10, int y_ticks = 5);

}  // namespace reorient::plots::drawing
