#include "reorient/vision/opencv_image.hpp"

#include <array>
#include <cstdint>
#include <string>

#include <opencv2/imgproc.hpp>

#include "reorient/error.hpp"

namespace reorient {
namespace {

std::string type_name(const cv::Mat& m) { return cv::typeToString(m.type()); }

void check_bgr(const cv::Mat& bgr, const char* function) {
  REORIENT_CHECK(!bgr.empty(), function, ": image is empty");
  REORIENT_CHECK(bgr.dims == 2 && bgr.type() == CV_8UC3, function, ": expected a 2-D CV_8UC3 BGR image, got ",
                 type_name(bgr));
}

void check_yuyv(const cv::Mat& yuyv, const char* function) {
  REORIENT_CHECK(!yuyv.empty(), function, ": image is empty");
  REORIENT_CHECK(yuyv.dims == 2 && yuyv.type() == CV_8UC2, function, ": expected a 2-D CV_8UC2 YUYV image, got ",
                 type_name(yuyv));
  REORIENT_CHECK(yuyv.cols % 2 == 0, function, ": YUYV needs an even width (pixel pairs share chroma), got width ",
                 yuyv.cols);
}

/// Swaps channels 1 and 2 of a 3-channel 8-bit image: Y Cr Cb ↔ Y Cb Cr.
cv::Mat swap_chroma(const cv::Mat& in) {
  cv::Mat out(in.size(), CV_8UC3);
  const std::array<int, 6> from_to{0, 0, 1, 2, 2, 1};
  cv::mixChannels(&in, 1, &out, 1, from_to.data(), 3);
  return out;
}

template <class Scalar>
void draw(cv::Mat& bgr, const std::vector<ProjectedTile<Scalar>>& visible,
          const std::vector<ProjectedTile<Scalar>>& excluded, const TileDrawStyle& style) {
  REORIENT_CHECK(!bgr.empty() && bgr.dims == 2 && bgr.type() == CV_8UC3,
                 "draw_tiles: expected a 2-D CV_8UC3 BGR image, got ", bgr.empty() ? "an empty image" : type_name(bgr));
  REORIENT_CHECK(style.visible_thickness >= 1 && style.excluded_thickness >= 1,
                 "draw_tiles: line thicknesses must be >= 1, got ", style.visible_thickness, " and ",
                 style.excluded_thickness);
  // cv::polylines takes integer points; a shift of 4 fractional bits keeps sub-pixel corners.
  constexpr int shift_bits = 4;
  const auto outline = [&](const ProjectedTile<Scalar>& t, const cv::Scalar& colour, int thickness, bool is_visible) {
    if (!t.has_corners) return;
    std::array<cv::Point, 4> pts;
    cv::Point2d mid(0, 0);
    for (std::size_t k = 0; k < 4; ++k) {
      const double u = double(t.corners[k].x()), v = double(t.corners[k].y());
      // Off-image corners of excluded tiles can be far away; clamp so the fixed-point coordinates fit an int.
      const double lim = 1e6;
      pts[k] = cv::Point(cvRound(std::max(-lim, std::min(lim, u)) * (1 << shift_bits)),
                         cvRound(std::max(-lim, std::min(lim, v)) * (1 << shift_bits)));
      mid += cv::Point2d(u, v) / 4.0;
    }
    const cv::Point* poly = pts.data();
    const int n = 4;
    cv::polylines(bgr, &poly, &n, 1, /*isClosed=*/true, colour, thickness, cv::LINE_AA, shift_bits);
    if (style.labels && mid.x >= 0 && mid.x < bgr.cols && mid.y >= 0 && mid.y < bgr.rows) {
      const std::string text =
          is_visible ? std::to_string(t.tile) : std::to_string(t.tile) + " " + to_string(t.exclusion);
      cv::putText(bgr, text, cv::Point(cvRound(mid.x), cvRound(mid.y)), cv::FONT_HERSHEY_PLAIN, 0.8, colour, 1,
                  cv::LINE_AA);
    }
  };
  // Excluded first, so that shared edges show the visible tile's colour.
  for (const auto& t : excluded) outline(t, style.excluded, style.excluded_thickness, false);
  for (const auto& t : visible) outline(t, style.visible, style.visible_thickness, true);
}

}  // namespace

ImageView view_of(const cv::Mat& image, PixelFormat format) {
  REORIENT_CHECK(!image.empty(), "view_of: image is empty");
  REORIENT_CHECK(image.dims == 2, "view_of: image must be 2-D, got ", image.dims, " dimensions");
  const int expected = format == PixelFormat::ycbcr444 ? CV_8UC3 : CV_8UC2;
  REORIENT_CHECK(image.type() == expected, "view_of: ", to_string(format), " needs a ", cv::typeToString(expected),
                 " image, got ", type_name(image));
  // Pixels of one row are contiguous in every 2-D Mat; rows may be padded or belong to a larger Mat.
  REORIENT_CHECK(image.step[1] == image.elemSize(),
                 "view_of: pixels of a row are not contiguous (step[1] = ", image.step[1], ", element size ",
                 image.elemSize(), ")");
  return ImageView(image.ptr<std::uint8_t>(0), image.cols, image.rows, static_cast<std::ptrdiff_t>(image.step[0]),
                   format);
}

cv::Mat bgr_to_ycbcr444(const cv::Mat& bgr) {
  check_bgr(bgr, "bgr_to_ycbcr444");
  cv::Mat ycrcb;
  cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);  // Y Cr Cb order
  return swap_chroma(ycrcb);
}

cv::Mat bgr_to_yuyv(const cv::Mat& bgr) {
  check_bgr(bgr, "bgr_to_yuyv");
  REORIENT_CHECK(bgr.cols % 2 == 0, "bgr_to_yuyv: YUYV needs an even width (pixel pairs share chroma), got width ",
                 bgr.cols);
  cv::Mat ycrcb;
  cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);
  cv::Mat out(bgr.size(), CV_8UC2);
  for (int r = 0; r < bgr.rows; ++r) {
    const std::uint8_t* in = ycrcb.ptr<std::uint8_t>(r);
    std::uint8_t* o = out.ptr<std::uint8_t>(r);
    for (int x = 0; x < bgr.cols; x += 2, in += 6, o += 4) {
      o[0] = in[0];
      o[1] = static_cast<std::uint8_t>((in[2] + in[5] + 1) / 2);  // Cb
      o[2] = in[3];
      o[3] = static_cast<std::uint8_t>((in[1] + in[4] + 1) / 2);  // Cr
    }
  }
  return out;
}

cv::Mat yuyv_to_ycbcr444(const cv::Mat& yuyv) {
  check_yuyv(yuyv, "yuyv_to_ycbcr444");
  cv::Mat out(yuyv.size(), CV_8UC3);
  for (int r = 0; r < yuyv.rows; ++r) {
    const std::uint8_t* in = yuyv.ptr<std::uint8_t>(r);
    std::uint8_t* o = out.ptr<std::uint8_t>(r);
    for (int x = 0; x < yuyv.cols; x += 2, in += 4, o += 6) {
      o[0] = in[0], o[1] = in[1], o[2] = in[3];
      o[3] = in[2], o[4] = in[1], o[5] = in[3];
    }
  }
  return out;
}

cv::Mat ycbcr444_to_bgr(const cv::Mat& ycbcr) {
  REORIENT_CHECK(!ycbcr.empty(), "ycbcr444_to_bgr: image is empty");
  REORIENT_CHECK(ycbcr.dims == 2 && ycbcr.type() == CV_8UC3,
                 "ycbcr444_to_bgr: expected a 2-D CV_8UC3 Y Cb Cr image, got ", type_name(ycbcr));
  cv::Mat bgr;
  cv::cvtColor(swap_chroma(ycbcr), bgr, cv::COLOR_YCrCb2BGR);
  return bgr;
}

cv::Mat yuyv_to_bgr(const cv::Mat& yuyv) { return ycbcr444_to_bgr(yuyv_to_ycbcr444(yuyv)); }

void draw_tiles(cv::Mat& bgr, const std::vector<ProjectedTile<double>>& visible,
                const std::vector<ProjectedTile<double>>& excluded, const TileDrawStyle& style) {
  draw(bgr, visible, excluded, style);
}

void draw_tiles(cv::Mat& bgr, const std::vector<ProjectedTile<float>>& visible,
                const std::vector<ProjectedTile<float>>& excluded, const TileDrawStyle& style) {
  draw(bgr, visible, excluded, style);
}

}  // namespace reorient
