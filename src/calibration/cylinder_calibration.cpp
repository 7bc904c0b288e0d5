#include "reorient/calibration/cylinder_calibration.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <numeric>
#include <sstream>
#include <tuple>
#include <utility>

#include <ceres/ceres.h>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/distances.hpp"
#include "reorient/features/room_awareness/image_view.hpp"

namespace reorient::calibration {

void CylinderCalibrationParams::validate() const {
  using std::isfinite;
  perception.validate();
  REORIENT_CHECK(isfinite(radius_min) && radius_min > 0 && isfinite(radius_max) && radius_max > radius_min,
                 "CylinderCalibrationParams: need 0 < radius_min < radius_max, got [", radius_min, ", ", radius_max,
                 "] m");
  REORIENT_CHECK(radius_steps >= 2, "CylinderCalibrationParams: radius_steps must be >= 2, got ", radius_steps);
  REORIENT_CHECK(isfinite(max_offset) && max_offset >= 0, "CylinderCalibrationParams: max_offset must be >= 0 m, got ",
                 max_offset);
  REORIENT_CHECK(offset_steps >= 0 && offset_steps <= 10,
                 "CylinderCalibrationParams: offset_steps must be in [0, 10], got ", offset_steps);
  REORIENT_CHECK(isfinite(radius_step) && radius_step > 0 && radius_step < radius_min,
                 "CylinderCalibrationParams: radius_step must be in (0, radius_min), got ", radius_step);
  REORIENT_CHECK(isfinite(band_step) && band_step > 0, "CylinderCalibrationParams: band_step must be > 0 m, got ",
                 band_step);
  REORIENT_CHECK(isfinite(offset_step) && offset_step > 0,
                 "CylinderCalibrationParams: offset_step must be > 0 m, got ", offset_step);
  // Every cylinder the search or a difference step may ask for must keep the symmetry centre inside the
  // wall (CylinderParams::validate).
  REORIENT_CHECK(std::sqrt(2.0) * (max_offset + offset_step) < radius_min - radius_step,
                 "CylinderCalibrationParams: max_offset (", max_offset, " m) plus offset_step (", offset_step,
                 " m) must stay inside radius_min - radius_step (", radius_min - radius_step, " m) in both axes");
  REORIENT_CHECK(isfinite(min_band_height) && min_band_height > band_step,
                 "CylinderCalibrationParams: min_band_height must exceed band_step (", band_step, " m), got ",
                 min_band_height);
  REORIENT_CHECK(isfinite(band_floor) && isfinite(band_ceiling) && band_ceiling - band_floor >= min_band_height,
                 "CylinderCalibrationParams: band_ceiling - band_floor must be >= min_band_height (", min_band_height,
                 " m), got [", band_floor, ", ", band_ceiling, "]");
  REORIENT_CHECK(isfinite(outlier_ssd) && outlier_ssd > 0,
                 "CylinderCalibrationParams: outlier_ssd must be > 0, got ", outlier_ssd);
  REORIENT_CHECK(max_iterations >= 1, "CylinderCalibrationParams: max_iterations must be >= 1, got ", max_iterations);
  REORIENT_CHECK(min_frames >= 1, "CylinderCalibrationParams: min_frames must be >= 1, got ", min_frames);
  REORIENT_CHECK(min_places >= 2, "CylinderCalibrationParams: min_places must be >= 2, got ", min_places);
  REORIENT_CHECK(isfinite(place_separation) && place_separation > 0,
                 "CylinderCalibrationParams: place_separation must be > 0 m, got ", place_separation);
  REORIENT_CHECK(min_views >= 2, "CylinderCalibrationParams: min_views must be >= 2, got ", min_views);
  REORIENT_CHECK(min_tiles >= 1, "CylinderCalibrationParams: min_tiles must be >= 1, got ", min_tiles);
  if (const auto& e = elevation_band)
    REORIENT_CHECK(isfinite(e->min) && isfinite(e->max) && e->min > -1.0 && e->min < e->max && e->max < 1.4,
                   "CylinderCalibrationParams: elevation_band needs -1 < min < max < 1.4 rad, got [", e->min, ", ",
                   e->max, "]");
}

namespace {

using Histogram = ColourHistogram<double>;

/// A frame ready to be cut into tiles.
struct Frame {
  const ViewFrame* source{nullptr};
  ImageView image;
  CameraExtrinsicsd extrinsics;
  Eigen::Isometry3d world_to_camera;
  Eigen::Vector3d centre;  ///< the optical centre in the world frame (eq. 3.20)
  int place{0};
};

/// The image quadrilateral of `tile` in frame f: its corners on the wall (Cylinder::tile_corners), or
/// with an elevation band the wall's vertical lines at the tile's two polar angles cut at the row's
/// elevations from f's camera; nullopt when a corner does not project.
std::optional<std::array<Eigen::Vector2d, 4>> tile_quad(const Frame& f, const Cylinderd& cylinder, int tile,
                                                        const PinholeCamerad& camera,
                                                        const CylinderCalibrationParams::ElevationBand* band) {
  std::array<Eigen::Vector3d, 4> corners = cylinder.tile_corners(tile);
  if (band) {
    const Eigen::Vector3d& c = f.centre;
    const double rows = cylinder.params().rows, row = cylinder.row_of(tile);
    const double step = (band->max - band->min) / rows;
    const std::array<double, 4> elevation{band->min + row * step, band->min + row * step,
                                          band->min + (row + 1) * step, band->min + (row + 1) * step};
    for (std::size_t k = 0; k < 4; ++k)
      corners[k].z() = c.z() + (corners[k].head<2>() - c.head<2>()).norm() * std::tan(elevation[k]);
  }
  std::array<Eigen::Vector2d, 4> quad;
  for (std::size_t k = 0; k < 4; ++k) {
    const auto uv = camera.project(f.world_to_camera * corners[k]);
    if (!uv) return std::nullopt;
    quad[k] = *uv;
  }
  return quad;
}

void check_frame(const ViewFrame& f, std::size_t index, const PinholeCamerad& camera) {
  using std::isfinite;
  REORIENT_CHECK(isfinite(f.head_yaw) && isfinite(f.head_pitch), "calibrate_cylinder: frame ", index,
                 " has non-finite head readings (", f.head_yaw, ", ", f.head_pitch, ")");
  if (const auto defect = view_frame_defect(f, camera))
    throw InvalidArgument(detail::concat("calibrate_cylinder: frame ", index, ": ", *defect));
}

Frame prepare(const ViewFrame& f, const CameraMount<double>& mount) {
  const CameraExtrinsicsd e = head_extrinsics(mount, f.head_yaw, f.head_pitch);
  const Eigen::Isometry3d world_to_camera = e.world_to_camera(f.pose);
  return Frame{&f, ImageView(f.yuyv.data(), f.width, f.height, 2 * static_cast<std::ptrdiff_t>(f.width), PixelFormat::yuyv),
               e, world_to_camera, world_to_camera.inverse().translation(), 0};
}

/// Frames in an order that does not depend on the caller's: by pose, head readings, then image bytes.
/// Every sum below runs in this order, so the same frames in any order give the same fit bit for bit.
std::vector<const ViewFrame*> canonical_order(const std::vector<ViewFrame>& frames) {
  std::vector<const ViewFrame*> out;
  out.reserve(frames.size());
  for (const auto& f : frames) out.push_back(&f);
  const auto key = [](const ViewFrame* f) {
    return std::make_tuple(f->pose.x(), f->pose.y(), f->pose.heading(), f->head_yaw, f->head_pitch);
  };
  std::stable_sort(out.begin(), out.end(), [&](const ViewFrame* a, const ViewFrame* b) {
    if (key(a) != key(b)) return key(a) < key(b);
    return a->yuyv < b->yuyv;
  });
  return out;
}

/// Greedy places: a frame joins the first place whose first frame stood within `separation`. Returns the
/// number of places and sets each frame's.
int assign_places(std::vector<Frame>& frames, double separation) {
  std::vector<Eigen::Vector2d> places;
  for (auto& f : frames) {
    const Eigen::Vector2d p = f.source->pose.translation();
    int k = 0;
    while (k < static_cast<int>(places.size()) && (places[static_cast<std::size_t>(k)] - p).norm() >= separation) ++k;
    if (k == static_cast<int>(places.size())) places.push_back(p);
    f.place = k;
  }
  return static_cast<int>(places.size());
}

/// One view of one tile.
struct View {
  int frame{0};
  Histogram histogram;
};

/// The views of each tile cut between the elevations of `band` (tile_quad), each frame binned in its light
/// `lights[i]` when the histograms are normalised; a tile with fewer than min_samples pixels is not seen.
std::map<int, std::vector<View>> elevation_views(const std::vector<Frame>& frames, const Cylinderd& cylinder,
                                                 const PinholeCamerad& camera, const PerceptionParams<double>& perception,
                                                 const CylinderCalibrationParams::ElevationBand& band,
                                                 const std::vector<FrameLight<double>>& lights) {
  std::map<int, std::vector<View>> out;
  const auto& hp = perception.histogram;
  Histogram h;
  for (std::size_t i = 0; i < frames.size(); ++i)
    for (int tile = 0; tile < cylinder.tiles(); ++tile) {
      const auto quad = tile_quad(frames[i], cylinder, tile, camera, &band);
      if (!quad) continue;
      if (tile_histogram(frames[i].image, *quad, hp, h, hp.normalise ? &lights[i] : nullptr) < hp.min_samples) continue;
      out[tile].push_back(View{static_cast<int>(i), h});
    }
  return out;
}

/// The perceived views of each tile (perceive(), with every exclusion of §3.4.1/§3.4.3), in tile order.
std::map<int, std::vector<View>> perceived_views(const std::vector<Frame>& frames, const Cylinderd& cylinder,
                                                 const PinholeCamerad& camera, const PerceptionParams<double>& perception,
                                                 std::vector<FrameLight<double>>* lights = nullptr) {
  std::map<int, std::vector<View>> out;
  Perception<double> p;
  p.reserve(cylinder.tiles());
  if (lights) lights->assign(frames.size(), FrameLight<double>{});
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    perceive(f.image, cylinder, f.source->pose, f.extrinsics, camera, perception, p);
    for (const auto& [tile, h] : p.tiles) out[tile].push_back(View{static_cast<int>(i), h});
    if (lights) (*lights)[i] = p.light;
  }
  return out;
}

int places_of(const std::vector<View>& views, const std::vector<Frame>& frames) {
  std::vector<int> seen;
  for (const auto& v : views) seen.push_back(frames[static_cast<std::size_t>(v.frame)].place);
  std::sort(seen.begin(), seen.end());
  return static_cast<int>(std::unique(seen.begin(), seen.end()) - seen.begin());
}

/// Whether a tile's views constrain the cylinder: enough of them, from two places or more.
bool informative(const std::vector<View>& views, const std::vector<Frame>& frames, int min_views) {
  return static_cast<int>(views.size()) >= min_views && places_of(views, frames) >= 2;
}

Histogram mean_of(const std::vector<View>& views) {
  Histogram m = Histogram::Zero();
  for (const auto& v : views) m += v.histogram;
  return m / static_cast<double>(views.size());
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// The spread over the tiles seen in min_views views or more, of those in `only` when it is given.
TileSpread spread_of(const std::map<int, std::vector<View>>& views, int min_views,
                     const std::set<int>* only = nullptr) {
  TileSpread out;
  std::vector<double> spreads;
  for (const auto& [tile, seen] : views) {
    if (static_cast<int>(seen.size()) < min_views) continue;
    if (only && !only->count(tile)) continue;
    const Histogram m = mean_of(seen);
    double s = 0;
    for (const auto& v : seen) s += ssd_distance(v.histogram, m);
    spreads.push_back(s / static_cast<double>(seen.size()));
    out.views += static_cast<int>(seen.size());
  }
  out.tiles = static_cast<int>(spreads.size());
  if (spreads.empty()) return out;
  out.mean = std::accumulate(spreads.begin(), spreads.end(), 0.0) / static_cast<double>(spreads.size());
  out.median = median_of(spreads);
  return out;
}

/// The Cauchy loss ρ(s) = a² log(1 + s / a²) with a² = outlier_ssd — what Ceres' CauchyLoss(a) makes of
/// a residual block whose squared norm is the view's SSD. The coarse search ranks candidates by its mean
/// over a fixed set of views (grid_score), so the search and the refinement minimise the same thing.
double cauchy(double s, double a2) { return a2 * std::log1p(s / a2); }

using Views = std::map<int, std::vector<View>>;
using ViewSet = std::map<int, std::set<int>>;  // tile → the frames it is seen in

constexpr double kMissingSsd = 1.0;  // a lost view counts as a view this far from its mean (maximum: 2)

/// The number of tiles of `views` that constrain the cylinder.
int informative_tiles(const Views& views, const std::vector<Frame>& frames, int min_views) {
  int n = 0;
  for (const auto& [tile, seen] : views) n += informative(seen, frames, min_views) ? 1 : 0;
  return n;
}

/// The views of the informative tiles of `views`, added to `set`.
void add_informative(const Views& views, const std::vector<Frame>& frames, int min_views, ViewSet& set) {
  for (const auto& [tile, seen] : views)
    if (informative(seen, frames, min_views))
      for (const auto& v : seen) set[tile].insert(v.frame);
}

/// The coarse search's score of a cylinder whose perceived views are `views`: the mean robust SSD over
/// ONE set of views shared by every candidate (`shared`, the union of the candidates' informative
/// views), each view's SSD to its tile's mean, and kMissingSsd for a view the candidate does not see.
/// Scoring each candidate over its own informative tiles instead would reward a cylinder for seeing
/// little: a radius inside the field hides the walls from most places and leaves a few consistent tiles
/// (docs/calibration.md, "The cylinder").
double grid_score(const Views& views, const ViewSet& shared, const CylinderCalibrationParams& params) {
  double sum = 0;
  std::size_t count = 0;
  for (const auto& [tile, frames] : shared) {
    std::vector<View> seen;
    if (const auto found = views.find(tile); found != views.end())
      for (const View& v : found->second)
        if (frames.count(v.frame)) seen.push_back(v);
    if (!seen.empty()) {
      const Histogram m = mean_of(seen);
      for (const View& v : seen) sum += cauchy(ssd_distance(v.histogram, m), params.outlier_ssd);
    }
    sum += static_cast<double>(frames.size() - seen.size()) * cauchy(kMissingSsd, params.outlier_ssd);
    count += frames.size();
  }
  return count == 0 ? std::numeric_limits<double>::infinity() : sum / static_cast<double>(count);
}

/// The fitted values x = (r, z_min, band height, o_x, o_y) as the cylinder they describe. The band is
/// kept below band_ceiling by clipping its top, so the parameters stay simple bounds for Ceres.
CylinderParams<double> cylinder_of(const std::array<double, 5>& x, const CylinderParams<double>& base,
                                   const CylinderCalibrationParams& params) {
  CylinderParams<double> c = base;
  c.radius = x[0];
  c.z_min = x[1];
  c.z_max = std::min(params.band_ceiling, x[1] + x[2]);
  c.wall_offset = Eigen::Vector2d(x[3], x[4]);
  return c;
}

/// The residuals of the refinement for any x: for every (frame, tile) view chosen at the start, the
/// difference of its histogram to the tile's mean over the chosen views. The tile set is fixed so that
/// Ceres sees one problem throughout; a view is cut with its tile's quadrilateral as projected, clipped
/// to the image, whatever exclusion would now apply, so a view does not vanish at an exclusion threshold;
/// one that does not project at all or holds too few pixels becomes a constant residual of SSD
/// kMissingSsd (losing views never lowers the cost). Each frame's light (LightNormalisationParams) is the
/// one of the coarse search's best cylinder: it hardly depends on the cylinder and stays fixed.
///
/// Ceres evaluates every residual block at the same x before moving on, and each block's differences at
/// the same x ± steps; the last evaluations are therefore cached, and one x costs one pass over the images.
class SpreadEvaluator {
 public:
  struct Pair {
    int frame, tile;
  };

  SpreadEvaluator(const std::vector<Frame>& frames, std::vector<Pair> pairs, std::vector<FrameLight<double>> lights,
                  const CylinderParams<double>& base, const PinholeCamerad& camera,
                  const CylinderCalibrationParams& params)
      : frames_(frames), pairs_(std::move(pairs)), lights_(std::move(lights)), base_(base), camera_(camera),
        params_(params) {}

  std::size_t pairs() const { return pairs_.size(); }

  /// kColourBins residuals per pair, pair after pair.
  const std::vector<double>& residuals(const std::array<double, 5>& x) {
    for (const auto& [key, value] : cache_)
      if (key == x) return value;
    if (cache_.size() >= kCache) cache_.erase(cache_.begin());
    cache_.emplace_back(x, compute(x));
    return cache_.back().second;
  }

 private:
  static constexpr std::size_t kCache = 16;  // ≥ 1 + 2·5: a point and its central differences

  std::vector<double> compute(const std::array<double, 5>& x) const {
    const Cylinderd cylinder(cylinder_of(x, base_, params_));
    const auto& hp = params_.perception.histogram;
    std::vector<Histogram> h(pairs_.size());
    std::vector<char> ok(pairs_.size(), 0);
    std::map<int, std::pair<Histogram, int>> means;
    for (std::size_t i = 0; i < pairs_.size(); ++i) {
      const Frame& f = frames_[static_cast<std::size_t>(pairs_[i].frame)];
      const auto quad = tile_quad(f, cylinder, pairs_[i].tile, camera_,
                                  params_.elevation_band ? &*params_.elevation_band : nullptr);
      if (!quad) continue;
      const FrameLight<double>* light = hp.normalise ? &lights_[static_cast<std::size_t>(pairs_[i].frame)] : nullptr;
      if (tile_histogram(f.image, *quad, hp, h[i], light) < hp.min_samples) continue;
      ok[i] = 1;
      auto& m = means[pairs_[i].tile];
      if (m.second == 0) m.first.setZero();
      m.first += h[i];
      ++m.second;
    }
    std::vector<double> out(pairs_.size() * kColourBins, 0.0);
    for (std::size_t i = 0; i < pairs_.size(); ++i) {
      double* r = out.data() + i * kColourBins;
      if (!ok[i]) {
        r[0] = std::sqrt(kMissingSsd);
        continue;
      }
      const auto& m = means.at(pairs_[i].tile);
      const Histogram d = h[i] - m.first / static_cast<double>(m.second);
      for (int b = 0; b < kColourBins; ++b) r[b] = d[b];
    }
    return out;
  }

  const std::vector<Frame>& frames_;
  std::vector<Pair> pairs_;
  std::vector<FrameLight<double>> lights_;
  CylinderParams<double> base_;
  PinholeCamerad camera_;
  CylinderCalibrationParams params_;
  std::vector<std::pair<std::array<double, 5>, std::vector<double>>> cache_;
};

/// One view's residuals, with Jacobians by central differences of fixed, large steps.
///
/// Why not automatic differentiation or Ceres' numeric differences: a histogram counts whole pixels, so
/// the objective is a staircase at pixel scale — its exact derivative is zero almost everywhere and a small
/// difference step measures a single pixel changing bins. The steps (CylinderCalibrationParams: 0.25 m in
/// the radius and offset, 0.1 m in the band) move a tile's edges by several pixels at the distances a hall
/// is seen from, so each difference sees many pixels enter and leave the tile and measures the slope of
/// the spread itself; the coarse search before brackets the radius, since with steps that large the
/// refinement can only find the minimum near where it starts. Blocks Ceres holds constant get no Jacobian.
class ViewCost : public ceres::CostFunction {
 public:
  ViewCost(SpreadEvaluator& evaluator, std::size_t pair, std::array<double, 5> steps)
      : evaluator_(evaluator), pair_(pair), steps_(steps) {
    set_num_residuals(kColourBins);
    *mutable_parameter_block_sizes() = {1, 2, 2};
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const std::array<double, 5> x{parameters[0][0], parameters[1][0], parameters[1][1], parameters[2][0],
                                  parameters[2][1]};
    const double* r = evaluator_.residuals(x).data() + pair_ * kColourBins;
    std::copy(r, r + kColourBins, residuals);
    if (!jacobians) return true;
    static constexpr std::array<std::pair<int, int>, 5> kBlock{{{0, 0}, {1, 0}, {1, 1}, {2, 0}, {2, 1}}};
    static constexpr std::array<int, 3> kSize{1, 2, 2};
    for (std::size_t k = 0; k < 5; ++k) {
      const auto [block, column] = kBlock[k];
      double* j = jacobians[block];
      if (!j) continue;
      std::array<double, 5> hi = x, lo = x;
      hi[k] += steps_[k];
      lo[k] -= steps_[k];
      const double* rh = evaluator_.residuals(hi).data() + pair_ * kColourBins;
      const double* rl = evaluator_.residuals(lo).data() + pair_ * kColourBins;
      for (int b = 0; b < kColourBins; ++b)
        j[b * kSize[static_cast<std::size_t>(block)] + column] = (rh[b] - rl[b]) / (2 * steps_[k]);
    }
    return true;
  }

 private:
  SpreadEvaluator& evaluator_;
  std::size_t pair_;
  std::array<double, 5> steps_;
};

std::vector<Frame> prepared(const std::vector<ViewFrame>& frames, const PinholeCamerad& camera,
                            const CameraMount<double>& mount) {
  for (std::size_t i = 0; i < frames.size(); ++i) check_frame(frames[i], i, camera);
  std::vector<Frame> out;
  for (const ViewFrame* f : canonical_order(frames)) out.push_back(prepare(*f, mount));
  return out;
}

/// The views a cylinder is judged on: the feature's wall tiles (perceive(); their frames' lights into
/// *lights when given), or with params.elevation_band the band's tiles binned in `band_lights`, each
/// frame's light as the initial cylinder's perception found it (it hardly depends on the cylinder; then
/// *lights is `band_lights`).
Views judged(const std::vector<Frame>& frames, const std::vector<FrameLight<double>>& band_lights,
             const Cylinderd& cylinder, const PinholeCamerad& camera, const CylinderCalibrationParams& params,
             std::vector<FrameLight<double>>* lights) {
  if (!params.elevation_band) return perceived_views(frames, cylinder, camera, params.perception, lights);
  if (lights) *lights = band_lights;
  return elevation_views(frames, cylinder, camera, params.perception, *params.elevation_band, band_lights);
}

/// Which of the fitted values a refinement frees (the others are held where it starts).
struct Free {
  bool radius, band, offset;
};

/// What a refinement found: x = (r, z_min, band height, o_x, o_y), the standard deviations of the freed
/// values (nullopt when the covariance is rank deficient), Ceres' report and the tiles it used.
struct Refined {
  std::array<double, 5> x;
  std::optional<CylinderStd> std;
  std::string summary;
  int tiles{0};
};

/// The Ceres refinement of the values `free` frees, from `start`, on the informative tiles of `start` as
/// params judges them (judged()). Throws CalibrationError when too few tiles count or it does not converge.
Refined refine(const std::vector<Frame>& used, const std::vector<FrameLight<double>>& band_lights,
               const CylinderParams<double>& start, const CylinderParams<double>& initial, const PinholeCamerad& camera,
               const CylinderCalibrationParams& params, Free free) {
  Refined out;
  std::vector<FrameLight<double>> lights;
  const Views views = judged(used, band_lights, Cylinderd(start), camera, params, &lights);
  std::vector<SpreadEvaluator::Pair> pairs;
  for (const auto& [tile, seen] : views) {
    if (!informative(seen, used, params.min_views)) continue;
    ++out.tiles;
    for (const auto& v : seen) pairs.push_back({v.frame, tile});
  }
  if (out.tiles < params.min_tiles) {  // the search guarantees them on its own tiles, not on the wall's after the band's
    std::ostringstream m;
    m << "calibrate_cylinder: " << out.tiles << " tiles of the cylinder at r = " << start.radius << " m are seen in "
      << params.min_views << " or more views from two or more places; " << params.min_tiles << " needed";
    throw CalibrationError(m.str());
  }
  SpreadEvaluator evaluator(used, pairs, lights, initial, camera, params);

  // Clip the starting band into the bounds (an initial band outside them is a valid cylinder, not a
  // valid start).
  const double lo_h = params.min_band_height, hi_h = params.band_ceiling - params.band_floor;
  double radius[1] = {std::clamp(start.radius, params.radius_min, params.radius_max)};
  double band[2] = {std::clamp(start.z_min, params.band_floor, params.band_ceiling - lo_h),
                    std::clamp(start.z_max - start.z_min, lo_h, hi_h)};
  double offset[2] = {std::clamp(start.wall_offset.x(), -params.max_offset, params.max_offset),
                      std::clamp(start.wall_offset.y(), -params.max_offset, params.max_offset)};
  const std::array<double, 5> steps{params.radius_step, params.band_step, params.band_step, params.offset_step,
                                    params.offset_step};
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  const double a = std::sqrt(params.outlier_ssd);
  for (std::size_t i = 0; i < pairs.size(); ++i)
    problem.AddResidualBlock(new ViewCost(evaluator, i, steps), new ceres::CauchyLoss(a), radius, band, offset);
  problem.SetParameterLowerBound(radius, 0, params.radius_min);
  problem.SetParameterUpperBound(radius, 0, params.radius_max);
  problem.SetParameterLowerBound(band, 0, params.band_floor);
  problem.SetParameterUpperBound(band, 0, params.band_ceiling - lo_h);
  problem.SetParameterLowerBound(band, 1, lo_h);
  problem.SetParameterUpperBound(band, 1, hi_h);
  for (int k = 0; k < 2; ++k) {
    problem.SetParameterLowerBound(offset, k, -params.max_offset);
    problem.SetParameterUpperBound(offset, k, params.max_offset);
  }
  if (!free.radius) problem.SetParameterBlockConstant(radius);
  if (!free.band) problem.SetParameterBlockConstant(band);
  if (!free.offset) problem.SetParameterBlockConstant(offset);

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = params.max_iterations;
  options.num_threads = 1;
  // The objective is only smooth at the scale of the difference steps: ask for no more than that.
  options.function_tolerance = 1e-4;
  options.parameter_tolerance = 1e-3;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  out.summary = summary.BriefReport();
  if (summary.termination_type != ceres::CONVERGENCE || !summary.IsSolutionUsable())
    throw CalibrationError("calibrate_cylinder: the solve did not converge: " + summary.BriefReport());
  out.x = {radius[0], band[0], band[1], offset[0], offset[1]};

  // Standard deviations: ceres::Covariance gives (JᵀJ)⁻¹ of the robustified problem; the residuals are
  // histogram differences of no known noise, so it is scaled by their variance at the solution,
  // σ² = 2·cost / (residuals − fitted values), as for an unweighted least-squares fit.
  std::vector<const double*> blocks;
  if (free.radius) blocks.push_back(radius);
  if (free.band) blocks.push_back(band);
  if (free.offset) blocks.push_back(offset);
  const int fitted = (free.radius ? 1 : 0) + (free.band ? 2 : 0) + (free.offset ? 2 : 0);
  std::vector<std::pair<const double*, const double*>> wanted;
  for (const double* b : blocks) wanted.emplace_back(b, b);
  ceres::Covariance::Options co;
  ceres::Covariance covariance(co);
  const int dof = summary.num_residuals_reduced - fitted;
  if (dof > 0 && covariance.Compute(wanted, &problem)) {
    const double s2 = 2 * summary.final_cost / dof;
    CylinderStd& sd = out.std.emplace();
    if (free.radius) {
      double cr = 0;
      covariance.GetCovarianceBlock(radius, radius, &cr);
      sd.radius = std::sqrt(s2 * cr);
    }
    if (free.band) {
      double cb[4];
      covariance.GetCovarianceBlock(band, band, cb);
      sd.z_min = std::sqrt(s2 * cb[0]);
      sd.z_max = std::sqrt(s2 * std::max(0.0, cb[0] + cb[3] + 2 * cb[1]));  // z_max = z_min + height
    }
    if (free.offset) {
      double co2[4];
      covariance.GetCovarianceBlock(offset, offset, co2);
      sd.wall_offset = Eigen::Vector2d(std::sqrt(s2 * co2[0]), std::sqrt(s2 * co2[3]));
    }
  }
  return out;
}

}  // namespace

TileSpread tile_spread(const std::vector<ViewFrame>& frames, const PinholeCamerad& camera,
                       const CameraMount<double>& mount, const CylinderParams<double>& cylinder,
                       const PerceptionParams<double>& perception, int min_views) {
  REORIENT_CHECK(min_views >= 1, "tile_spread: min_views must be >= 1, got ", min_views);
  mount.validate();
  perception.validate();
  const std::vector<Frame> f = prepared(frames, camera, mount);
  return spread_of(perceived_views(f, Cylinderd(cylinder), camera, perception), min_views);
}

CylinderCalibration calibrate_cylinder(const std::vector<ViewFrame>& frames, const PinholeCamerad& camera,
                                       const CameraMount<double>& mount, const CylinderParams<double>& initial,
                                       const CylinderCalibrationParams& params) {
  params.validate();
  mount.validate();
  initial.validate();
  const Cylinderd initial_cylinder(initial);
  std::vector<Frame> all = prepared(frames, camera, mount);

  // Usable frames: those that show a tile of the initial cylinder.
  std::vector<FrameLight<double>> all_lights;
  const auto all_views = perceived_views(all, initial_cylinder, camera, params.perception, &all_lights);
  std::vector<char> shows(all.size(), 0);
  for (const auto& [tile, seen] : all_views)
    for (const auto& v : seen) shows[static_cast<std::size_t>(v.frame)] = 1;
  std::vector<Frame> used;
  std::vector<FrameLight<double>> used_lights;  // the elevation band's tiles are binned in these
  for (std::size_t i = 0; i < all.size(); ++i)
    if (shows[i]) {
      used.push_back(all[i]);
      used_lights.push_back(all_lights[i]);
    }
  const int n_used = static_cast<int>(used.size());
  if (n_used < params.min_frames) {
    std::ostringstream m;
    m << "calibrate_cylinder: " << n_used << " of " << frames.size()
      << " frames show a tile of the cylinder; " << params.min_frames << " needed";
    throw CalibrationError(m.str());
  }
  const int places = assign_places(used, params.place_separation);
  if (places < params.min_places) {
    std::ostringstream m;
    m << "calibrate_cylinder: the " << n_used << " usable frames were taken from " << places
      << " place(s) (frames within " << params.place_separation << " m count as one); " << params.min_places
      << " needed: from one place every radius cuts the same tiles, record while walking";
    throw CalibrationError(m.str());
  }
  CylinderCalibration out;
  out.frames_used = n_used;
  out.places = places;
  // The initial cylinder's views with the frames numbered as in `used` (no frame without a view was
  // dropped, so the order is kept).
  std::vector<int> index_in_used(all.size(), -1);
  for (std::size_t i = 0, k = 0; i < all.size(); ++i)
    if (shows[i]) index_in_used[i] = static_cast<int>(k++);
  Views views0 = all_views;
  for (auto& [tile, seen] : views0)
    for (View& v : seen) v.frame = index_in_used[static_cast<std::size_t>(v.frame)];
  const int informative0 = informative_tiles(views0, used, params.min_views);
  if (informative0 < params.min_tiles) {
    std::ostringstream m;
    m << "calibrate_cylinder: " << informative0 << " of the " << views0.size() << " tiles seen are seen in "
      << params.min_views << " or more views from two or more places; " << params.min_tiles << " needed";
    throw CalibrationError(m.str());
  }

  // Coarse search: the radius over its bracket (the initial cylinder among the candidates), then the
  // offset on a grid at that radius, each candidate scored over the same views (grid_score).
  std::vector<CylinderParams<double>> radii{initial};
  for (int k = 0; k < params.radius_steps; ++k) {
    CylinderParams<double> c = initial;
    c.radius = params.radius_min + (params.radius_max - params.radius_min) * k / (params.radius_steps - 1);
    if (c.wall_offset.norm() < c.radius) radii.push_back(c);
  }
  // The best candidate and its score (infinite when none shows min_tiles informative tiles).
  const auto judged_views = [&](const CylinderParams<double>& c) {
    return judged(used, used_lights, Cylinderd(c), camera, params, nullptr);
  };
  const auto search = [&](const std::vector<CylinderParams<double>>& candidates, const CylinderParams<double>& fallback) {
    std::vector<Views> views;
    ViewSet shared;
    for (const auto& c : candidates) {
      views.push_back(judged_views(c));
      add_informative(views.back(), used, params.min_views, shared);
    }
    std::pair<double, CylinderParams<double>> best{std::numeric_limits<double>::infinity(), fallback};
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (informative_tiles(views[k], used, params.min_views) < params.min_tiles) continue;
      const double s = grid_score(views[k], shared, params);
      if (s < best.first) best = {s, candidates[k]};
    }
    return best;
  };
  auto [best_score, best] = search(radii, initial);
  if (params.fit_offset && params.offset_steps > 0 && std::isfinite(best_score)) {
    std::vector<CylinderParams<double>> offsets;
    const int n = params.offset_steps;
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j) {
        CylinderParams<double> c = best;
        c.wall_offset = Eigen::Vector2d(i, j) * (params.max_offset / n);
        offsets.push_back(c);
      }
    std::tie(best_score, best) = search(offsets, best);
  }
  if (!std::isfinite(best_score)) {
    std::ostringstream m;
    m << "calibrate_cylinder: no cylinder in the search shows " << params.min_tiles
      << " tiles in enough views from two or more places";
    throw CalibrationError(m.str());
  }
  out.grid_radius = best.radius;

  // The refinement: on the elevation band the radius and offset, then (fit_band) the band on the wall
  // tiles with the two held; otherwise all of them on the wall tiles.
  const Refined first = refine(used, used_lights, best, initial, camera, params,
                               Free{true, params.fit_band && !params.elevation_band, params.fit_offset});
  out.summary = first.summary;
  out.tiles_used = first.tiles;
  std::array<double, 5> x = first.x;
  out.std = first.std;
  if (params.elevation_band && params.fit_band) {
    CylinderCalibrationParams wall = params;
    wall.elevation_band.reset();
    const Refined second = refine(used, used_lights, cylinder_of(first.x, initial, params), initial, camera, wall,
                                  Free{false, true, false});
    out.summary += "; the band: " + second.summary;
    x = second.x;
    if (out.std && second.std) {
      out.std->z_min = second.std->z_min;
      out.std->z_max = second.std->z_max;
    } else {
      out.std.reset();
    }
  }
  out.cylinder = cylinder_of(x, initial, params);
  if (params.elevation_band && !params.fit_band) {  // kept as given, not as clipped into the band's bounds
    out.cylinder.z_min = initial.z_min;
    out.cylinder.z_max = initial.z_max;
  }
  if (!out.std)
    out.std_note = "the covariance is rank deficient at the solution: the views do not determine every fitted value";

  // Before and after over every frame given, on the tiles both cylinders show in min_views views: a
  // mean over different tiles would compare different walls.
  const auto after_views = perceived_views(all, Cylinderd(out.cylinder), camera, params.perception);
  std::set<int> common;
  for (const auto& [tile, seen] : after_views) {
    const auto b = all_views.find(tile);
    if (static_cast<int>(seen.size()) >= params.min_views && b != all_views.end() &&
        static_cast<int>(b->second.size()) >= params.min_views)
      common.insert(tile);
  }
  out.before = spread_of(all_views, params.min_views, &common);
  out.after = spread_of(after_views, params.min_views, &common);
  return out;
}

}  // namespace reorient::calibration
