#pragma once
/// @file
/// ImageView: a non-owning view of a camera image in one of the two YCbCr layouts the room-awareness
/// histograms read (thesis §3.4.2 classifies pixels in YCbCr):
///  - YCbCr444: 3 bytes per pixel, Y Cb Cr, each 0…255 (Cb, Cr offset by 128);
///  - YUYV (YUV 4:2:2, the NAO camera's native format): 4 bytes per horizontal pixel pair, Y0 U Y1 V, the
///    two pixels sharing U = Cb and V = Cr. The width must therefore be even.
/// Rows are `stride` bytes apart (≥ the packed row size), so padded buffers and sub-images work.
///
/// The view never copies or frees; the caller keeps the buffer alive while the view is used.

#include <cstddef>
#include <cstdint>

#include "reorient/enum_names.hpp"
#include "reorient/error.hpp"

namespace reorient {

enum class PixelFormat { ycbcr444, yuyv };

template <>
struct EnumNames<PixelFormat> {
  static constexpr std::array<std::pair<const char*, PixelFormat>, 2> values{{
    {"YCbCr444", PixelFormat::ycbcr444},
    {"YUYV", PixelFormat::yuyv},
  }};
};

/// One pixel, each channel 0…255 as stored (not centred).
struct YCbCr {
  std::uint8_t y, cb, cr;
};

class ImageView {
 public:
  /// Throws InvalidArgument for null data, a size ≤ 0, a stride below the packed row size, or an odd
  /// width in YUYV.
  ImageView(const std::uint8_t* data, int width, int height, std::ptrdiff_t stride, PixelFormat format)
      : data_(data), width_(width), height_(height), stride_(stride), format_(format) {
    REORIENT_CHECK(data != nullptr, "ImageView: data is null");
    REORIENT_CHECK(width > 0 && height > 0, "ImageView: width and height must be > 0, got ", width, " x ", height);
    REORIENT_CHECK(format != PixelFormat::yuyv || width % 2 == 0,
                   "ImageView: YUYV needs an even width (pixel pairs share chroma), got width ", width);
    const std::ptrdiff_t packed = row_bytes(format, width);
    REORIENT_CHECK(stride >= packed, "ImageView: stride ", stride, " bytes is smaller than a ", to_string(format),
                   " row of ", width, " pixels (", packed, " bytes)");
  }

  /// Bytes of one packed row.
  static std::ptrdiff_t row_bytes(PixelFormat format, int width) {
    return static_cast<std::ptrdiff_t>(width) * (format == PixelFormat::ycbcr444 ? 3 : 2);
  }

  const std::uint8_t* data() const { return data_; }
  int width() const { return width_; }
  int height() const { return height_; }
  std::ptrdiff_t stride() const { return stride_; }
  PixelFormat format() const { return format_; }

  const std::uint8_t* row(int y) const { return data_ + static_cast<std::ptrdiff_t>(y) * stride_; }

  /// Pixel (x, y) without bounds check (the per-pixel path of the histograms).
  YCbCr pixel(int x, int y) const {
    const std::uint8_t* r = row(y);
    if (format_ == PixelFormat::ycbcr444) {
      const std::uint8_t* p = r + 3 * static_cast<std::ptrdiff_t>(x);
      return {p[0], p[1], p[2]};
    }
    const std::uint8_t* p = r + 4 * static_cast<std::ptrdiff_t>(x / 2);
    return {p[(x & 1) * 2], p[1], p[3]};
  }

  /// Pixel (x, y); InvalidArgument outside the image.
  YCbCr at(int x, int y) const {
    REORIENT_CHECK(x >= 0 && x < width_ && y >= 0 && y < height_, "ImageView::at: pixel (", x, ", ", y,
                   ") outside the ", width_, " x ", height_, " image");
    return pixel(x, y);
  }

 private:
  const std::uint8_t* data_;
  int width_, height_;
  std::ptrdiff_t stride_;
  PixelFormat format_;
};

}  // namespace reorient
