#pragma once
/// @file
/// The perceived histogram of a projected tile (thesis §3.4.1–3.4.2): the pixels whose centres lie inside
/// the tile's image quadrilateral, counted per colour_bin(), optionally on a sub-sampled pixel grid,
/// normalised to sum 1, optionally blurred over each bin's four neighbours; and perceive(), which does
/// this for every visible tile of one camera frame.
///
/// Pixel rule: pixel (c, r) belongs to a quadrilateral when its centre (c + ½, r + ½) does, with the
/// half-open convention of scan conversion (left and top edges in, right and bottom edges out), so tiles
/// that share an edge never count a pixel twice. Sub-sampling keeps the pixels with c and r multiples of
/// `step` — a grid fixed to the image, not to the tile, so the same pixel is sampled whichever tile it
/// falls in.
///
/// Blur neighbourhood (§3.4.2 says only "four neighbours"; this is our concrete graph). A colour bin is
/// (q, l), bin 2 + 3q + l, chroma quadrant q = [Cb > 0] + 2·[Cr > 0], luminance layer l = 0, 1, 2. Its
/// neighbours are
///  - the adjacent layers of the same quadrant, (q, l − 1) and (q, l + 1), where black stands below
///    layer 0 and white above layer 2;
///  - the adjacent quadrants of the same layer, i.e. those across one chroma axis: (q xor 1, l) (Cb sign
///    flipped) and (q xor 2, l) (Cr sign flipped); the opposite quadrant q xor 3 is not adjacent.
/// Black's neighbours are the four layer-0 bins, white's the four layer-2 bins. Every bin has exactly
/// four neighbours and the relation is symmetric, so the blur h'_b = (1 − w)·h_b + (w/4)·Σ_{n∈N(b)} h_n is
/// doubly stochastic: it conserves the sum (1 stays 1) and the uniform histogram.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/colour_histogram.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/image_view.hpp"
#include "reorient/features/room_awareness/tile_projection.hpp"
#include "reorient/geometry/pinhole_camera.hpp"
#include "reorient/geometry/pose2.hpp"

namespace reorient {

/// The floor patch of LightNormalisationParams::floor, in the robot frame of the camera's heading.
template <class Scalar>
struct FloorReferenceParams {
  Scalar near{1.3};        ///< m ahead of the optical centre along its heading, > 0: the patch's near edge
  Scalar far{2.5};         ///< m, > near: its far edge
  Scalar half_width{0.3};  ///< m, > 0: half its width across the heading
  Scalar y{96}, cb{97}, cr{81};  ///< levels in (0, 255]: the floor's colour under the nominal light (SPL carpet)
  int min_samples{30};     ///< sampled pixels, ≥ 1: with fewer the patch is not used
  /// levels, > 0: a patch whose median chroma lies farther than this from (cb, cr) is not the floor of
  /// reference (the hall's floor beyond the carpet, a robot in the way) and is not used
  Scalar max_chroma_offset{24};

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(near) && near > 0, "FloorReferenceParams: near must be > 0 m, got ", near);
    REORIENT_CHECK(isfinite(far) && far > near, "FloorReferenceParams: far must exceed near (", near, " m), got ", far);
    REORIENT_CHECK(isfinite(half_width) && half_width > 0, "FloorReferenceParams: half_width must be > 0 m, got ",
                   half_width);
    const auto level = [](const char* name, Scalar v) {
      REORIENT_CHECK(isfinite(v) && v > 0 && v <= 255, "FloorReferenceParams: ", name, " must be in (0, 255], got ", v);
    };
    level("y", y);
    level("cb", cb);
    level("cr", cr);
    REORIENT_CHECK(min_samples >= 1, "FloorReferenceParams: min_samples must be >= 1, got ", min_samples);
    REORIENT_CHECK(isfinite(max_chroma_offset) && max_chroma_offset > 0,
                   "FloorReferenceParams: max_chroma_offset must be > 0 levels, got ", max_chroma_offset);
  }
  bool operator==(const FloorReferenceParams& o) const {
    return near == o.near && far == o.far && half_width == o.half_width && y == o.y && cb == o.cb && cr == o.cr &&
           min_samples == o.min_samples && max_chroma_offset == o.max_chroma_offset;
  }
};

/// Per-frame light normalisation, an addition to Listing 3.1 (absent = the thesis' fixed thresholds on
/// absolute YCbCr). A cloud, a switched lamp or the camera's auto exposure and white balance move every
/// pixel of the frame; with fixed thresholds the pixels near them change bins and a tile stops looking
/// like itself. With this section, each frame's wall pixels (those of the visible tiles, sampled every
/// `sample_step` px) give the frame's light: mean luma Ȳ, mean chroma (C̄b, C̄r) and luma deviation σ_Y.
/// Every pixel is binned as
///
///     y' = g (Y − Ȳ),  cb' = g (Cb − C̄b),  cr' = g (Cr − C̄r),  g = spread / max(σ_Y, min_spread),
///
/// with the thresholds of Listing 3.1 applied to (y', cb', cr'): an exposure change (Y, Cb − 128 and
/// Cr − 128 scaled by k) and a white-balance shift (Cb, Cr offset) leave the bins unchanged, up to
/// clipping at 0 and 255 (grey-world colour constancy). The price: a tile's histogram depends a little on
/// what else is in view, since the light is estimated from the whole band in the frame.
///
/// With a `floor` section the light comes instead from a reference surface: a patch of the floor ahead of
/// the camera (FloorReferenceParams), whose colour is the same wherever the robot looks — the carpet of
/// a field. Its median (Ỹ, C̃b, C̃r) in this frame against its colour under the nominal light (y, cb, cr)
/// gives
///
///     g = y / Ỹ,  Y' = g Y,  Cb' = g (Cb − C̃b) + cb,  Cr' = g (Cr − C̃r) + cr,
///
/// binned with the thresholds of Listing 3.1 as they are: the floor always looks like its nominal self, so
/// an exposure change and a white-balance shift cancel as with the grey world, while a tile's histogram
/// no longer depends on what else is in view (the floor patch is the same in every view). A frame whose
/// patch is not usable (off the image, too few pixels, not the reference's colour) keeps the light of the
/// last frame whose patch was: perceive() holds it in its reused Perception.
template <class Scalar>
struct LightNormalisationParams {
  Scalar spread{40};     ///< luma levels, > 0: σ_Y is scaled to this (the thresholds c1, c2 = ∓40 then cut at ∓1 σ)
  Scalar min_spread{8};  ///< luma levels, > 0: a flatter frame is not amplified beyond spread / min_spread
  int sample_step{4};    ///< px, ≥ 1: the grid the light is estimated on
  /// Present: the light of a floor patch instead of the visible band's grey world (spread and min_spread
  /// then unused).
  std::optional<FloorReferenceParams<Scalar>> floor;

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(spread) && spread > 0, "LightNormalisationParams: spread must be finite and > 0, got ", spread);
    REORIENT_CHECK(isfinite(min_spread) && min_spread > 0,
                   "LightNormalisationParams: min_spread must be finite and > 0, got ", min_spread);
    REORIENT_CHECK(sample_step >= 1, "LightNormalisationParams: sample_step must be >= 1 px, got ", sample_step);
    if (floor) floor->validate();
  }
  bool operator==(const LightNormalisationParams& o) const {
    return spread == o.spread && min_spread == o.min_spread && sample_step == o.sample_step && floor == o.floor;
  }
};

/// A frame's light (LightNormalisationParams): the pixel transform y' = gain (Y − y_mean), … in 0…255 units.
template <class Scalar>
struct FrameLight {
  Scalar y_mean{128}, cb_mean{128}, cr_mean{128};
  Scalar gain{1};
};

template <class Scalar>
struct HistogramParams {
  ColourBinThresholds thresholds{};
  /// px, sample every step-th pixel of every step-th row (1 = every pixel). Tiles at 4 m are ~100 px
  /// wide on a 640 × 480 NAO image, so steps of 2–4 keep hundreds of samples per tile.
  int step{1};
  /// Fraction of each bin's mass spread equally over its four neighbours, in [0, 1]; 0 disables the blur.
  /// Off by default: the thesis' experiments (§4, Fig. 4.17) found the filter did worse with it.
  Scalar blur{0};
  /// A visible tile with fewer sampled pixels is not perceived (at least 1: an empty tile has no histogram).
  int min_samples{1};
  /// Absent: the thesis' absolute thresholds.
  std::optional<LightNormalisationParams<Scalar>> normalise;

  void validate() const {
    using std::isfinite;
    if (normalise) normalise->validate();
    REORIENT_CHECK(step >= 1, "HistogramParams: step must be >= 1 px, got ", step);
    REORIENT_CHECK(isfinite(blur) && blur >= 0 && blur <= 1, "HistogramParams: blur must be in [0, 1], got ", blur);
    REORIENT_CHECK(min_samples >= 1, "HistogramParams: min_samples must be >= 1, got ", min_samples);
    REORIENT_CHECK(thresholds.c1 <= thresholds.c2,
                   "HistogramParams: thresholds need c1 <= c2, got c1 = ", thresholds.c1, ", c2 = ", thresholds.c2);
    REORIENT_CHECK(thresholds.c3 >= 0, "HistogramParams: threshold c3 (squared chroma radius) must be >= 0, got ",
                   thresholds.c3);
  }
};

/// The four blur neighbours of `bin` (see the file comment).
inline std::array<int, 4> colour_bin_neighbours(int bin) {
  REORIENT_CHECK(bin >= 0 && bin < kColourBins, "colour_bin_neighbours: bin ", bin, " outside [0, ", kColourBins, ")");
  const auto colour = [](int q, int l) { return 2 + 3 * q + l; };
  if (bin == 0) return {colour(0, 0), colour(1, 0), colour(2, 0), colour(3, 0)};
  if (bin == 1) return {colour(0, 2), colour(1, 2), colour(2, 2), colour(3, 2)};
  const int q = (bin - 2) / 3, l = (bin - 2) % 3;
  return {l == 0 ? 0 : colour(q, l - 1), l == 2 ? 1 : colour(q, l + 1), colour(q ^ 1, l), colour(q ^ 2, l)};
}

/// h'_b = (1 − w)·h_b + (w/4)·Σ_{n∈N(b)} h_n.
template <class Scalar>
ColourHistogram<Scalar> blur_histogram(const ColourHistogram<Scalar>& h, Scalar w) {
  using std::isfinite;
  REORIENT_CHECK(isfinite(w) && w >= 0 && w <= 1, "blur_histogram: weight must be in [0, 1], got ", w);
  ColourHistogram<Scalar> out;
  for (int b = 0; b < kColourBins; ++b) {
    Scalar s = 0;
    for (int n : colour_bin_neighbours(b)) s += h[n];
    out[b] = (Scalar(1) - w) * h[b] + w / Scalar(4) * s;
  }
  return out;
}

namespace detail {

/// Both pixels of a YUYV pair share Cb and Cr: classify the chroma once and each luma separately
/// (colour_bin split in two; about 1.8× faster than classifying pixel by pixel at step 1).
inline void count_yuyv_pairs(const std::uint8_t* row, int x0, int x1, const ColourBinThresholds& t,
                             std::array<int, kColourBins>& counts) {
  auto count_luma = [&](int y, bool grey, int base) {
    y -= 128;
    ++counts[static_cast<std::size_t>(grey ? (y < 0 ? 0 : 1) : base + (y >= t.c2 ? 2 : (y >= t.c1 ? 1 : 0)))];
  };
  auto pair = [&](const std::uint8_t* p, bool first, bool second) {
    const int cb = p[1] - 128, cr = p[3] - 128;
    const bool grey = cb * cb + cr * cr < t.c3;
    const int base = 2 + 3 * ((cb > 0 ? 1 : 0) + (cr > 0 ? 2 : 0));
    if (first) count_luma(p[0], grey, base);
    if (second) count_luma(p[2], grey, base);
  };
  int x = x0;
  if (x < x1 && (x & 1)) {
    pair(row + 2 * static_cast<std::ptrdiff_t>(x - 1), false, true);
    ++x;
  }
  for (; x + 1 < x1; x += 2) pair(row + 2 * static_cast<std::ptrdiff_t>(x), true, true);
  if (x < x1) pair(row + 2 * static_cast<std::ptrdiff_t>(x), true, false);
}

/// fn(Y, Cb, Cr) (0…255) for the pixels x0, x0 + step, … < x1 of one row of format F.
template <PixelFormat F, class Fn>
void for_each_pixel(const std::uint8_t* row, int x0, int x1, int step, Fn&& fn) {
  for (int x = x0; x < x1; x += step) {
    if constexpr (F == PixelFormat::ycbcr444) {
      const std::uint8_t* p = row + 3 * static_cast<std::ptrdiff_t>(x);
      fn(p[0], p[1], p[2]);
    } else {
      const std::uint8_t* p = row + 4 * static_cast<std::ptrdiff_t>(x / 2);
      fn(p[(x & 1) * 2], p[1], p[3]);
    }
  }
}

/// for_each_pixel for a format known at run time.
template <class Fn>
void for_each_pixel(PixelFormat format, const std::uint8_t* row, int x0, int x1, int step, Fn&& fn) {
  if (format == PixelFormat::ycbcr444) for_each_pixel<PixelFormat::ycbcr444>(row, x0, x1, step, fn);
  else for_each_pixel<PixelFormat::yuyv>(row, x0, x1, step, fn);
}

template <PixelFormat F>
void count_span(const std::uint8_t* row, int x0, int x1, int step, const ColourBinThresholds& t,
                std::array<int, kColourBins>& counts) {
  if constexpr (F == PixelFormat::yuyv) {
    if (step == 1) {
      count_yuyv_pairs(row, x0, x1, t, counts);
      return;
    }
  }
  for_each_pixel<F>(row, x0, x1, step, [&](int y, int cb, int cr) {
    ++counts[static_cast<std::size_t>(colour_bin(y - 128, cb - 128, cr - 128, t))];
  });
}

/// Smallest multiple of `step` that is >= v (v >= 0).
inline int align_up(int v, int step) { return (v + step - 1) / step * step; }

/// Calls span(row pointer, first column, end column) for each sampled row of the pixels of `image` inside
/// the convex quadrilateral `quad` (the pixel rule of the file comment); columns are multiples of `step`.
template <class Scalar, class Span>
void scan_quad(const ImageView& image, const std::array<Eigen::Matrix<Scalar, 2, 1>, 4>& quad, int step, Span&& span) {
  using std::ceil;
  using std::max;
  using std::min;
  Scalar ymin = quad[0].y(), ymax = ymin;
  for (const auto& p : quad) {
    ymin = min(ymin, p.y());
    ymax = max(ymax, p.y());
  }
  // Rows whose centre r + ½ lies in [ymin, ymax), clamped to the image.
  const Scalar rows = Scalar(image.height()), cols = Scalar(image.width());
  const int row_begin = static_cast<int>(min(rows, max(Scalar(0), ceil(ymin - Scalar(0.5)))));
  const int row_end = static_cast<int>(min(rows, max(Scalar(0), ceil(ymax - Scalar(0.5)))));
  for (int r = align_up(row_begin, step); r < row_end; r += step) {
    const Scalar yc = Scalar(r) + Scalar(0.5);
    Scalar xl = std::numeric_limits<Scalar>::infinity(), xr = -xl;
    for (std::size_t k = 0; k < 4; ++k) {
      const auto& a = quad[k];
      const auto& b = quad[(k + 1) % 4];
      // Half-open in y, so a row through a vertex meets each of its two edges once, and horizontal edges never.
      if ((a.y() <= yc && yc < b.y()) || (b.y() <= yc && yc < a.y())) {
        const Scalar x = a.x() + (yc - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
        xl = min(xl, x);
        xr = max(xr, x);
      }
    }
    if (!(xl < xr)) continue;
    // Columns whose centre c + ½ lies in [xl, xr), clamped to the image.
    const int c0 = static_cast<int>(min(cols, max(Scalar(0), ceil(xl - Scalar(0.5)))));
    const int c1 = static_cast<int>(min(cols, max(Scalar(0), ceil(xr - Scalar(0.5)))));
    const int start = align_up(c0, step);
    if (start < c1) span(image.row(r), start, c1);
  }
}

}  // namespace detail

/// Counts the pixels of `image` inside the convex quadrilateral `quad` (image coordinates, either
/// orientation) into `out`, normalised to sum 1, then blurred with params.blur. Returns the number of
/// sampled pixels; when it is 0, `out` is all zeros. Parts of the quadrilateral outside the image are
/// ignored. With `light`, pixels are binned after the frame's light transform (LightNormalisationParams).
template <class Scalar>
int tile_histogram(const ImageView& image, const std::array<Eigen::Matrix<Scalar, 2, 1>, 4>& quad,
                   const HistogramParams<Scalar>& params, ColourHistogram<Scalar>& out,
                   const FrameLight<Scalar>* light = nullptr) {
  using std::isfinite;
  using std::lround;
  params.validate();
  for (const auto& p : quad)
    REORIENT_CHECK(isfinite(p.x()) && isfinite(p.y()), "tile_histogram: quadrilateral corner (", p.x(), ", ", p.y(),
                   ") is not finite");
  const int step = params.step;
  std::array<int, kColourBins> counts{};
  if (light) {
    const FrameLight<Scalar> l = *light;
    const auto level = [](Scalar v) {
      return static_cast<int>(std::clamp<long>(lround(v), -100000L, 100000L));
    };
    detail::scan_quad(image, quad, step, [&](const std::uint8_t* row, int x0, int x1) {
      detail::for_each_pixel(image.format(), row, x0, x1, step, [&](int y, int cb, int cr) {
        ++counts[static_cast<std::size_t>(colour_bin(level(l.gain * (Scalar(y) - l.y_mean)),
                                                     level(l.gain * (Scalar(cb) - l.cb_mean)),
                                                     level(l.gain * (Scalar(cr) - l.cr_mean)), params.thresholds))];
      });
    });
  } else {
    detail::scan_quad(image, quad, step, [&](const std::uint8_t* row, int x0, int x1) {
      if (image.format() == PixelFormat::ycbcr444)
        detail::count_span<PixelFormat::ycbcr444>(row, x0, x1, step, params.thresholds, counts);
      else
        detail::count_span<PixelFormat::yuyv>(row, x0, x1, step, params.thresholds, counts);
    });
  }

  int total = 0;
  for (int c : counts) total += c;
  if (total == 0) {
    out.setZero();
    return 0;
  }
  for (int b = 0; b < kColourBins; ++b) out[b] = Scalar(counts[static_cast<std::size_t>(b)]) / Scalar(total);
  if (params.blur > Scalar(0)) out = blur_histogram(out, params.blur);
  return total;
}

template <class Scalar>
struct PerceptionParams {
  TileProjectionParams<Scalar> projection{};
  HistogramParams<Scalar> histogram{};

  void validate() const {
    projection.validate();
    histogram.validate();
  }
};

/// The per-frame output of perceive(); reuse one instance across frames and perceive does not allocate.
template <class Scalar>
struct Perception {
  /// Every tile, visible or excluded with its reason (for drawing and diagnostics).
  TileProjection<Scalar> projection;
  /// (tile id, normalised histogram) of the perceived tiles — the visible tiles with at least min_samples
  /// sampled pixels — in ascending tile id. The type is that of PerceivedTiles<Scalar> (distances.hpp),
  /// so it goes to the view filter and RoomAwareness::update as it is.
  std::vector<std::pair<int, ColourHistogram<Scalar>>> tiles;
  /// samples[i]: the sampled pixels behind tiles[i].
  std::vector<int> samples;
  /// The frame's light the histograms were binned under (identity without normalisation; with a floor
  /// reference, the last usable patch's when this frame's is not).
  FrameLight<Scalar> light{};

  void reserve(int n) {
    projection.reserve(n);
    tiles.reserve(static_cast<std::size_t>(n));
    samples.reserve(static_cast<std::size_t>(n));
  }
};

/// The light of a frame over the pixels of the `tiles` (LightNormalisationParams); the identity
/// transform (gain 1 about 128) when they hold no pixel.
template <class Scalar>
FrameLight<Scalar> frame_light(const ImageView& image, const std::vector<ProjectedTile<Scalar>>& tiles,
                               const LightNormalisationParams<Scalar>& p) {
  using std::sqrt;
  p.validate();
  double n = 0, sy = 0, syy = 0, scb = 0, scr = 0;
  for (const auto& tile : tiles)
    detail::scan_quad(image, tile.corners, p.sample_step, [&](const std::uint8_t* row, int x0, int x1) {
      detail::for_each_pixel(image.format(), row, x0, x1, p.sample_step, [&](int y, int cb, int cr) {
        n += 1;
        sy += y;
        syy += double(y) * y;
        scb += cb;
        scr += cr;
      });
    });
  FrameLight<Scalar> out;
  if (n == 0) return out;
  out.y_mean = Scalar(sy / n);
  out.cb_mean = Scalar(scb / n);
  out.cr_mean = Scalar(scr / n);
  const Scalar sigma = Scalar(sqrt(std::max(0.0, syy / n - (sy / n) * (sy / n))));
  out.gain = p.spread / std::max(sigma, p.min_spread);
  return out;
}

/// The light of a frame from the floor patch ahead of the camera (FloorReferenceParams): the per-channel
/// medians of its pixels, sampled every p.sample_step px. Empty when the patch is behind the camera, holds
/// fewer than min_samples pixels (looking up, the patch off the image) or its median chroma is more than
/// max_chroma_offset from the reference's.
template <class Scalar>
std::optional<FrameLight<Scalar>> floor_light(const ImageView& image, const CameraExtrinsics<Scalar>& extrinsics,
                               const PinholeCamera<Scalar>& camera, const LightNormalisationParams<Scalar>& p) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  p.validate();
  REORIENT_CHECK(p.floor.has_value(), "floor_light: the normalisation has no floor section");
  const FloorReferenceParams<Scalar>& f = *p.floor;
  FrameLight<Scalar> out;
  const Vector3 c = extrinsics.center_in_robot();
  const Vector3 axis = extrinsics.camera_to_robot().linear() * Vector3::UnitZ();
  const Scalar heading = atan2(axis.y(), axis.x());
  const Vector2 ahead(cos(heading), sin(heading)), left(-ahead.y(), ahead.x());
  const std::array<Vector2, 4> ground{c.template head<2>() + f.near * ahead - f.half_width * left,
                                      c.template head<2>() + f.near * ahead + f.half_width * left,
                                      c.template head<2>() + f.far * ahead + f.half_width * left,
                                      c.template head<2>() + f.far * ahead - f.half_width * left};
  std::array<Vector2, 4> quad;
  for (std::size_t k = 0; k < 4; ++k) {
    const auto uv = camera.project(extrinsics.robot_to_camera() * Vector3(ground[k].x(), ground[k].y(), Scalar(0)));
    if (!uv) return std::nullopt;
    quad[k] = *uv;
  }
  std::array<int, 256> hy{}, hcb{}, hcr{};
  int n = 0;
  detail::scan_quad(image, quad, p.sample_step, [&](const std::uint8_t* row, int x0, int x1) {
    detail::for_each_pixel(image.format(), row, x0, x1, p.sample_step, [&](int y, int cb, int cr) {
      ++hy[static_cast<std::size_t>(y)];
      ++hcb[static_cast<std::size_t>(cb)];
      ++hcr[static_cast<std::size_t>(cr)];
      ++n;
    });
  });
  if (n < f.min_samples) return std::nullopt;
  const auto median = [n](const std::array<int, 256>& h) {
    int below = 0;
    for (int v = 0; v < 256; ++v)
      if ((below += h[static_cast<std::size_t>(v)]) * 2 >= n) return Scalar(v);
    return Scalar(255);
  };
  const Scalar my = std::max(Scalar(1), median(hy)), mcb = median(hcb), mcr = median(hcr);
  if (std::hypot(mcb - f.cb, mcr - f.cr) > f.max_chroma_offset) return std::nullopt;
  // In the form g (v − mean) of FrameLight, with the thresholds' 128 offset folded in (file comment).
  out.gain = f.y / my;
  out.y_mean = Scalar(128) / out.gain;
  out.cb_mean = mcb - (f.cb - Scalar(128)) / out.gain;
  out.cr_mean = mcr - (f.cr - Scalar(128)) / out.gain;
  return out;
}

/// Projects the cylinder's tiles for a robot at `robot_pose` and computes the histogram of every visible
/// tile in `image`, which must have the camera's size. `obstacles` are in the robot frame (ObstacleDisc).
/// A non-finite pose cannot reach here: Pose2 rejects it when it is constructed.
template <class Scalar>
void perceive(const ImageView& image, const Cylinder<Scalar>& cylinder, const Pose2<Scalar>& robot_pose,
              const CameraExtrinsics<Scalar>& extrinsics, const PinholeCamera<Scalar>& camera,
              const PerceptionParams<Scalar>& params, const std::vector<ObstacleDisc<Scalar>>& obstacles,
              Perception<Scalar>& out) {
  params.validate();
  REORIENT_CHECK(image.width() == camera.width() && image.height() == camera.height(), "perceive: image size ",
                 image.width(), " x ", image.height(), " does not match the camera's ", camera.width(), " x ",
                 camera.height());
  out.tiles.clear();
  out.samples.clear();
  project_tiles(cylinder, robot_pose, extrinsics, camera, params.projection, obstacles, out.projection);
  const auto& normalise = params.histogram.normalise;
  if (!normalise)
    out.light = FrameLight<Scalar>{};
  else if (!normalise->floor)
    out.light = frame_light(image, out.projection.visible, *normalise);
  else if (auto l = floor_light(image, extrinsics, camera, *normalise))
    out.light = *l;  // otherwise the last usable patch's light stays (LightNormalisationParams)
  ColourHistogram<Scalar> h;
  for (const auto& pt : out.projection.visible) {
    const int n = tile_histogram(image, pt.corners, params.histogram, h, normalise ? &out.light : nullptr);
    if (n < params.histogram.min_samples) continue;
    out.tiles.emplace_back(pt.tile, h);
    out.samples.push_back(n);
  }
}

/// perceive without obstacles.
template <class Scalar>
void perceive(const ImageView& image, const Cylinder<Scalar>& cylinder, const Pose2<Scalar>& robot_pose,
              const CameraExtrinsics<Scalar>& extrinsics, const PinholeCamera<Scalar>& camera,
              const PerceptionParams<Scalar>& params, Perception<Scalar>& out) {
  static const std::vector<ObstacleDisc<Scalar>> none;
  perceive(image, cylinder, robot_pose, extrinsics, camera, params, none, out);
}

}  // namespace reorient
