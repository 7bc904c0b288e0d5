#include "reorient/plots/map_symmetry.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "reorient/error.hpp"

namespace reorient::plots {

namespace {

const cv::Scalar kMatched(40, 120, 30), kUnmatched(30, 30, 220), kGroup(200, 90, 20), kText(40, 40, 40);

}  // namespace

cv::Mat plot_map_symmetry(const MapDrawing& d, int width_px) {
  REORIENT_CHECK(width_px >= 200 && width_px <= 4000, "plot_map_symmetry: width_px must be in [200, 4000], got ",
                 width_px);
  REORIENT_CHECK(!d.segments.empty() || !d.points.empty(), "plot_map_symmetry: the drawing has no geometry");
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  const auto extend = [&](const Eigen::Vector2d& p, const char* what) {
    REORIENT_CHECK(p.allFinite(), "plot_map_symmetry: a ", what, " has a non-finite coordinate");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& [a, b] : d.segments) {
    extend(a, "segment");
    extend(b, "segment");
  }
  for (const auto& p : d.points) extend(p, "point");
  for (const auto& [c, e] : d.unmatched) {
    REORIENT_CHECK(std::isfinite(e) && e >= 0, "plot_map_symmetry: an unmatched region has extent ", e);
    extend(c, "unmatched region");
  }
  const Eigen::Vector2d span = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-6));
  const double margin = 0.06 * span.maxCoeff();
  lo -= Eigen::Vector2d::Constant(margin);
  hi += Eigen::Vector2d::Constant(margin);
  const double scale = width_px / (hi.x() - lo.x());
  const int title_px = 36;
  const int height_px = std::clamp(static_cast<int>(std::ceil((hi.y() - lo.y()) * scale)), 100, 4000) + title_px;
  cv::Mat img(height_px, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround((p.x() - lo.x()) * scale)),
                     static_cast<int>(std::lround(height_px - (p.y() - lo.y()) * scale)));
  };
  const int thick = std::max(1, width_px / 450);
  const auto draw_geometry = [&](cv::Mat& into, const cv::Scalar& colour) {
    for (const auto& [a, b] : d.segments) cv::line(into, px(a), px(b), colour, thick, cv::LINE_AA);
    for (const auto& p : d.points) cv::circle(into, px(p), 2 * thick + 1, colour, cv::FILLED, cv::LINE_AA);
  };
  draw_geometry(img, kMatched);

  // The geometry inside an unmatched region is redrawn in red through a mask of the regions.
  if (!d.unmatched.empty()) {
    cv::Mat mask(img.size(), CV_8UC1, cv::Scalar(0));
    for (const auto& [c, e] : d.unmatched)
      cv::circle(mask, px(c), std::max(4, static_cast<int>(std::lround(0.5 * e * scale)) + 3 * thick), 255, cv::FILLED);
    cv::Mat red = img.clone();
    draw_geometry(red, kUnmatched);
    red.copyTo(img, mask);
    for (const auto& [c, e] : d.unmatched)
      cv::circle(img, px(c), std::max(4, static_cast<int>(std::lround(0.5 * e * scale)) + 3 * thick), kUnmatched, 1,
                 cv::LINE_AA);
  }

  const double reach = (hi - lo).norm();
  for (double a : d.axis_angles) {
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    const int dashes = 60;
    for (int k = 0; k < dashes; k += 2) {
      const Eigen::Vector2d p = d.axis_point + dir * reach * (2.0 * k / dashes - 1);
      const Eigen::Vector2d q = d.axis_point + dir * reach * (2.0 * (k + 1) / dashes - 1);
      cv::line(img, px(p), px(q), kGroup, 1, cv::LINE_AA);
    }
  }
  if (d.center) {
    const cv::Point c = px(*d.center);
    const int r = 6 * thick + 4;
    cv::line(img, c - cv::Point(r, 0), c + cv::Point(r, 0), kGroup, 2 * thick, cv::LINE_AA);
    cv::line(img, c - cv::Point(0, r), c + cv::Point(0, r), kGroup, 2 * thick, cv::LINE_AA);
  }
  cv::rectangle(img, cv::Rect(0, 0, width_px, title_px), cv::Scalar(255, 255, 255), cv::FILLED);
  cv::putText(img, d.title, cv::Point(8, 24), cv::FONT_HERSHEY_SIMPLEX, 0.6, kText, 1, cv::LINE_AA);
  const std::string legend = "green: matched   red: unmatched   blue: centre, mirror axes";
  int base = 0;
  const cv::Size size = cv::getTextSize(legend, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &base);
  cv::putText(img, legend, cv::Point(width_px - size.width - 8, height_px - 8), cv::FONT_HERSHEY_SIMPLEX, 0.45, kText, 1,
              cv::LINE_AA);
  return img;
}

}  // namespace reorient::plots
