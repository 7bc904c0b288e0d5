#include "drawing.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <opencv2/imgproc.hpp>

namespace reorient::plots::drawing {

const cv::Scalar kBlack{0, 0, 0}, kWhite{255, 255, 255}, kGrey{150, 150, 150}, kLightGrey{225, 225, 225};
const cv::Scalar kTrainingShade{245, 238, 230};

namespace {
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
}

cv::Scalar series_colour(int i) {
  static const cv::Scalar palette[] = {{160, 110, 0}, {30, 30, 220}, {40, 160, 40},
                                       {0, 150, 230}, {160, 60, 160}, {90, 90, 90}};
  return palette[((i % 6) + 6) % 6];
}

std::string fmt(double v, int decimals) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0;  // no "-0"
  std::ostringstream o;
  o << std::fixed << std::setprecision(decimals) << v;
  return o.str();
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& colour, int thick) {
  cv::putText(img, s, at, kFont, scale, colour, thick, cv::LINE_AA);
}

void text_centered(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& colour) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, 1, &base);
  text(img, s, {at.x - sz.width / 2, at.y}, scale, colour);
}

void text_vertical(cv::Mat& img, const std::string& s, int x, int center_y, double scale, const cv::Scalar& colour) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, 1, &base);
  cv::Mat label(sz.height + base + 4, sz.width + 4, img.type(), kWhite);
  text(label, s, {2, sz.height + 2}, scale, colour);
  cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int y = std::clamp(center_y - label.rows / 2, 0, std::max(0, img.rows - label.rows));
  const int w = std::min(label.cols, img.cols - x), h = std::min(label.rows, img.rows - y);
  if (w > 0 && h > 0) label(cv::Rect(0, 0, w, h)).copyTo(img(cv::Rect(x, y, w, h)));
}

double nice_step(double span, int target) {
  const double raw = span / std::max(1, target);
  if (!(raw > 0) || !std::isfinite(raw)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if (f * p >= raw) return f * p;
  return 10 * p;
}

void dashed_vline(cv::Mat& img, int x, int y0, int y1, const cv::Scalar& c, int thick) {
  for (int y = y0; y < y1; y += 10) cv::line(img, {x, y}, {x, std::min(y + 6, y1)}, c, thick, cv::LINE_AA);
}

int legend_entry_width(const std::string& label) {
  int base = 0;
  return 32 + cv::getTextSize(label, kFont, 0.5, 1, &base).width;
}

void legend_entry(cv::Mat& img, cv::Point at, const cv::Scalar& c, const std::string& label, bool dot) {
  if (dot) cv::circle(img, {at.x + 12, at.y - 5}, 4, c, cv::FILLED, cv::LINE_AA);
  else cv::line(img, {at.x, at.y - 5}, {at.x + 24, at.y - 5}, c, 3, cv::LINE_AA);
  text(img, label, {at.x + 32, at.y}, 0.5, kBlack);
}

void legend_training(cv::Mat& img, cv::Point at) {
  cv::rectangle(img, {at.x, at.y - 12}, {at.x + 24, at.y}, kTrainingShade, cv::FILLED);
  cv::rectangle(img, {at.x, at.y - 12}, {at.x + 24, at.y}, kGrey, 1);
  text(img, "training phase", {at.x + 32, at.y}, 0.5, kBlack);
}

int Chart::x(double v) const {
  return area.x + static_cast<int>(std::lround((v - x0) / (x1 - x0) * area.width));
}

int Chart::y(double v) const {
  return area.y + static_cast<int>(std::lround((1.0 - (v - y0) / (y1 - y0)) * area.height));
}

void draw_frame(cv::Mat& img, const Chart& c, const std::string& x_label, const std::string& y_label,
                const std::string& title, int x_ticks, int y_ticks) {
  const int left = c.area.x, top = c.area.y, right = c.area.x + c.area.width, bottom = c.area.y + c.area.height;
  const double ys = nice_step(c.y1 - c.y0, y_ticks);
  for (double v = std::ceil(c.y0 / ys - 1e-9) * ys; v <= c.y1 + 1e-9 * ys; v += ys) {
    cv::line(img, {left, c.y(v)}, {right, c.y(v)}, kLightGrey, 1);
    cv::line(img, {left - 5, c.y(v)}, {left, c.y(v)}, kBlack, 1);
    text(img, fmt(v, ys < 1 ? (ys < 0.1 ? 2 : 1) : 0), {left - 48, c.y(v) + 5}, 0.45, kBlack);
  }
  const double xs = nice_step(c.x1 - c.x0, std::max(1, x_ticks));
  for (double v = std::ceil(c.x0 / xs - 1e-9) * xs; x_ticks > 0 && v <= c.x1 + 1e-9 * xs; v += xs) {
    cv::line(img, {c.x(v), top}, {c.x(v), bottom}, kLightGrey, 1);
    cv::line(img, {c.x(v), bottom}, {c.x(v), bottom + 5}, kBlack, 1);
    text_centered(img, fmt(v, xs < 1 ? 1 : 0), {c.x(v), bottom + 22}, 0.45, kBlack);
  }
  cv::rectangle(img, {left, top}, {right, bottom}, kBlack, 1);
  text_centered(img, x_label, {left + c.area.width / 2, bottom + 52}, 0.55, kBlack);
  text_vertical(img, y_label, 8, top + c.area.height / 2, 0.55, kBlack);
  text(img, title, {left, 30}, 0.65, kBlack, 2);
}

}  // namespace reorient::plots::drawing
