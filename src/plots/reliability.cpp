#include "reorient/plots/reliability.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "reorient/error.hpp"
#include "drawing.hpp"

namespace reorient::plots {

namespace {

using namespace drawing;

cv::Scalar curve_colour(std::size_t i) {
  static const cv::Scalar palette[] = {{30, 30, 220}, {160, 110, 0}, {40, 160, 40}, {180, 0, 180}, {0, 140, 255}};
  return palette[i % (sizeof(palette) / sizeof(palette[0]))];
}

}  // namespace

cv::Mat plot_reliability(const std::vector<ReliabilityCurve>& curves, int bins, const std::string& title) {
  REORIENT_CHECK(!curves.empty(), "plot_reliability: no curves");
  REORIENT_CHECK(bins >= 1, "plot_reliability: bins must be >= 1, got ", bins);
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const auto& c = curves[i];
    const auto b = static_cast<std::size_t>(bins);
    REORIENT_CHECK(c.predicted.size() == b && c.frequency.size() == b && c.count.size() == b, "plot_reliability: curve ",
                   i, " ('", c.label, "') must have ", bins, " bins of predicted, frequency and count");
  }
  const int W = 760, left = 80, right = 30, top = 60, side = W - left - right, hist = 120, gap = 70;
  const int H = top + side + gap + hist + 36;
  cv::Mat img(H, W, CV_8UC3, kWhite);
  const auto X = [&](double p) { return left + static_cast<int>(std::lround(p * side)); };
  const auto Y = [&](double f) { return top + static_cast<int>(std::lround((1.0 - f) * side)); };

  for (int i = 0; i <= 10; ++i) {
    const double v = i * 0.1;
    cv::line(img, {X(v), top}, {X(v), top + side}, kLightGrey, 1);
    cv::line(img, {left, Y(v)}, {left + side, Y(v)}, kLightGrey, 1);
    if (i % 2 == 0) {
      text(img, fmt(v, 1), {X(v) - 12, top + side + 20}, 0.45, kBlack);
      text(img, fmt(v, 1), {left - 38, Y(v) + 5}, 0.45, kBlack);
    }
  }
  cv::rectangle(img, {left, top}, {left + side, top + side}, kBlack, 1);
  // The diagonal: a calibrated predictor's frequency equals its prediction.
  cv::line(img, {X(0), Y(0)}, {X(1), Y(1)}, kGrey, 1, cv::LINE_AA);
  text(img, "predicted probability of the twin", {left + side / 2 - 150, top + side + 42}, 0.55, kBlack);
  text(img, "observed frequency", {8, top - 12}, 0.5, kBlack);
  text(img, title, {left, 30}, 0.6, kBlack, 2);

  for (std::size_t i = 0; i < curves.size(); ++i) {
    const auto& c = curves[i];
    const cv::Scalar colour = curve_colour(i);
    cv::Point last{-1, -1};
    for (int b = 0; b < bins; ++b) {
      const auto k = static_cast<std::size_t>(b);
      if (c.count[k] == 0) continue;
      const cv::Point p{X(c.predicted[k]), Y(c.frequency[k])};
      if (last.x >= 0) cv::line(img, last, p, colour, 2, cv::LINE_AA);
      cv::circle(img, p, 5, colour, cv::FILLED, cv::LINE_AA);
      last = p;
    }
    const int ly = top + 24 + static_cast<int>(i) * 24;
    cv::line(img, {left + 14, ly - 5}, {left + 40, ly - 5}, colour, 2, cv::LINE_AA);
    text(img, c.label, {left + 48, ly}, 0.5, kBlack);
  }

  // How many predictions fall in each bin (of the first curve): where the diagram has data.
  const int hy = top + side + gap, hb = hy + hist;
  const auto& first = curves.front();
  const std::size_t most = std::max<std::size_t>(1, *std::max_element(first.count.begin(), first.count.end()));
  for (int b = 0; b < bins; ++b) {
    const double h = std::log1p(static_cast<double>(first.count[static_cast<std::size_t>(b)])) /
                     std::log1p(static_cast<double>(most));
    const int x0 = X(static_cast<double>(b) / bins) + 2, x1 = X(static_cast<double>(b + 1) / bins) - 2;
    cv::rectangle(img, {x0, hb - static_cast<int>(std::lround(h * hist))}, {x1, hb}, curve_colour(0), cv::FILLED);
  }
  cv::rectangle(img, {left, hy}, {left + side, hb}, kBlack, 1);
  text(img, "predictions per bin (" + first.label.substr(0, first.label.find(':')) + ", log scale)", {left, hb + 20},
       0.45, kBlack);
  return img;
}

}  // namespace reorient::plots
