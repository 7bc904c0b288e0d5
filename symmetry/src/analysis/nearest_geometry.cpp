#include "analysis/nearest_geometry.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Simple_cartesian.h>
#include <opencv2/imgproc.hpp>

#include "reorient/error.hpp"

namespace reorient::analysis {

namespace {
// CGAL 5.5's AABB tree is three-dimensional; the plane is embedded as z = 0. Isolated points go into the
// same tree as segments of 1 nm (the tree has no point primitive; a per-query k-d tree search allocates and
// was the bottleneck), and their matches are snapped back to the exact point.
using Kernel = CGAL::Simple_cartesian<double>;
using Segment3 = Kernel::Segment_3;
using Point3 = Kernel::Point_3;
using SegmentIterator = std::vector<Segment3>::const_iterator;
using Primitive = CGAL::AABB_segment_primitive<Kernel, SegmentIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
constexpr double kPointLength = 1e-9;
/// Work items (samples or primitives) evaluated in order by one thread; the first stretch, the shuffled
/// prefix, runs alone because most wrong candidates are rejected within it.
constexpr std::size_t kStretch = kShuffledPrefix;
}  // namespace

struct NearestGeometry::Index {
  std::vector<Segment3> segments;  ///< the label's segments, then one tiny segment per point
  std::size_t segment_count{0};
  std::vector<Eigen::Vector2d> points;
  std::unique_ptr<Tree> tree;
};

/// Distance of every cell centre to the nearest occupied cell centre (OpenCV's exact Euclidean
/// transform), read between centres by bilinear interpolation — off by a small fraction of a cell near
/// the ridges between walls, exact at the centres.
struct NearestGeometry::DistanceField {
  GridPlacement grid;
  cv::Mat metres;  // CV_32F, row 0 at the top as in the image
  cv::Mat nearest_label;  // CV_32S: per cell, the label of (about) the nearest occupied cell
  std::vector<cv::Point> occupied_cell;  // by label

  explicit DistanceField(const GridCells& occupied) : grid(occupied) {
    const cv::Mat cells(grid.height, grid.width, CV_8UC1, const_cast<unsigned char*>(occupied.cells.data()));
    const cv::Mat elsewhere = cells == 0;
    cv::distanceTransform(elsewhere, metres, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    metres *= grid.resolution;
    // Which occupied cell is nearest, for the refinement's correspondences (OpenCV labels them only on
    // its approximate 5 × 5 transform: a neighbour of the nearest at worst).
    cv::Mat approximate;
    cv::distanceTransform(elsewhere, approximate, nearest_label, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
    for (int r = 0; r < grid.height; ++r) {
      const unsigned char* row = cells.ptr<unsigned char>(r);
      const int* label = nearest_label.ptr<int>(r);
      for (int col = 0; col < grid.width; ++col) {
        if (!row[col]) continue;
        const auto l = static_cast<std::size_t>(label[col]);
        if (l >= occupied_cell.size()) occupied_cell.resize(l + 1);
        occupied_cell[l] = cv::Point(col, r);
      }
    }
  }

  /// The centre of (about) the nearest occupied cell to `p`.
  Eigen::Vector2d nearest_cell(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d g = grid.to_grid(p);
    const int col = std::clamp(static_cast<int>(std::floor(g.x())), 0, grid.width - 1);
    const int row = grid.height - 1 - std::clamp(static_cast<int>(std::floor(g.y())), 0, grid.height - 1);
    const cv::Point cell = occupied_cell[static_cast<std::size_t>(nearest_label.at<int>(row, col))];
    return grid.centre(cell.x, cell.y);
  }

  double at(const Eigen::Vector2d& p) const {
    // Cell-centre coordinates, y up: centre (i, j) at grid point (i + ½, j + ½).
    const Eigen::Vector2d g = grid.to_grid(p) - Eigen::Vector2d::Constant(0.5);
    const double cx = std::clamp(g.x(), 0.0, grid.width - 1.0), cy = std::clamp(g.y(), 0.0, grid.height - 1.0);
    const double outside = std::hypot(g.x() - cx, g.y() - cy) * grid.resolution;
    const int x0 = std::min(static_cast<int>(cx), grid.width - 1), y0 = std::min(static_cast<int>(cy), grid.height - 1);
    const int x1 = std::min(x0 + 1, grid.width - 1), y1 = std::min(y0 + 1, grid.height - 1);
    const double fx = cx - x0, fy = cy - y0;
    const float* lower = metres.ptr<float>(grid.height - 1 - y0);
    const float* upper = metres.ptr<float>(grid.height - 1 - y1);
    return outside + (1 - fy) * ((1 - fx) * lower[x0] + fx * lower[x1]) + fy * ((1 - fx) * upper[x0] + fx * upper[x1]);
  }
};

NearestGeometry::NearestGeometry(const LabelledGeometry& geometry, const Options& options)
    : geometry_(geometry), tolerance_(std::max(0.0, options.tolerance)), coverage_(options.coverage) {
  if (options.unknown) {
    // Grown by a cell: a moved sample that lands beside an unknown cell may have its counterpart on it.
    unknown_ = *options.unknown;
    cv::Mat cells(unknown_->height, unknown_->width, CV_8UC1, unknown_->cells.data());
    cv::Mat grown;
    cv::dilate(cells, grown, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
    unknown_->cells.assign(grown.datastart, grown.dataend);
  }
  if (options.occupied && geometry.labels.size() == 1) field_ = std::make_unique<DistanceField>(*options.occupied);
  for (const LabelGeometry& g : geometry.labels) {
    auto index = std::make_unique<Index>();
    index->segments.reserve(g.segments.size() + g.points.size());
    for (const Segment& s : g.segments)
      index->segments.emplace_back(Point3(s.a.x(), s.a.y(), 0), Point3(s.b.x(), s.b.y(), 0));
    index->segment_count = index->segments.size();
    index->points = g.points;
    for (const Eigen::Vector2d& p : g.points)
      index->segments.emplace_back(Point3(p.x(), p.y(), 0), Point3(p.x() + kPointLength, p.y(), 0));
    index->tree = std::make_unique<Tree>(index->segments.cbegin(), index->segments.cend());
    // Built here, so that the queries of several threads only read the tree.
    index->tree->accelerate_distance_queries();
    per_label_.push_back(std::move(index));
  }
}

NearestGeometry::~NearestGeometry() = default;

NearestGeometry::Nearest NearestGeometry::nearest(int label, const Eigen::Vector2d& q, const Nearest* hint) const {
  const Index& index = *per_label_[static_cast<std::size_t>(label)];
  const Point3 query(q.x(), q.y(), 0);
  const auto [c, primitive] =
      hint ? index.tree->closest_point_and_primitive(
                 query, {Point3(hint->point.x(), hint->point.y(), 0),
                         index.segments.cbegin() + static_cast<std::ptrdiff_t>(hint->primitive)})
           : index.tree->closest_point_and_primitive(query);
  const auto id = static_cast<std::size_t>(primitive - index.segments.cbegin());
  if (id >= index.segment_count) return {index.points[id - index.segment_count], id};
  return {Eigen::Vector2d(c.x(), c.y()), id};
}

NearestGeometry::Match NearestGeometry::closest_cell_match(const Eigen::Vector2d& q) const {
  REORIENT_CHECK(field_, "NearestGeometry::closest_cell_match: the geometry is not measured by grid cells");
  return {field_->nearest_cell(q), Eigen::Matrix2d::Identity()};
}

NearestGeometry::Match NearestGeometry::closest_match(int label, const Eigen::Vector2d& q) const {
  const Index& index = *per_label_[static_cast<std::size_t>(label)];
  const Nearest n = nearest(label, q);
  Match best{n.point, Eigen::Matrix2d::Identity()};
  if (n.primitive >= index.segment_count) return best;
  const Segment3& s = index.segments[n.primitive];
  const Eigen::Vector2d a(s.source().x(), s.source().y()), d = Eigen::Vector2d(s.target().x(), s.target().y()) - a;
  const double t = (best.point - a).dot(d) / d.squaredNorm();
  // Away from the segment's ends the match only fixes the normal direction (point-to-line ICP, which
  // converges in a few rounds where point-to-point creeps along the wall).
  if (t > 1e-6 && t < 1 - 1e-6) {
    const Eigen::Vector2d normal = Eigen::Vector2d(-d.y(), d.x()).normalized();
    best.projection = normal * normal.transpose();
  }
  return best;
}

double NearestGeometry::distance(int label, const Eigen::Vector2d& q) const {
  if (field_) return field_->at(q);
  return (nearest(label, q).point - q).norm();
}

bool NearestGeometry::excused(const Eigen::Vector2d& q, double d, double tolerance) const {
  return unknown_ && d > tolerance && unknown_->contains(q);
}

NearestGeometry::Partial NearestGeometry::max_over_samples(const PlaneIsometry& t, std::size_t begin,
                                                           std::size_t end, double give_up) const {
  Partial out;
  for (std::size_t i = begin; i < end && out.worst <= give_up; ++i) {
    const Sample& s = geometry_.samples[i];
    const Eigen::Vector2d q = t(s.p);
    const double d = distance(s.label, q);
    if (excused(q, d, tolerance_)) ++out.skipped;
    else out.worst = std::max(out.worst, d);
  }
  return out;
}

/// The largest distance along each moved segment, exactly where it can be had cheaply: the distance to
/// one convex primitive (segment or point) is convex along a segment, so when both ends of T(s) are
/// nearest to the same primitive S, no point of T(s) is farther from the map than max(d(a), d(b)) — and
/// the ends reach it. Otherwise the segment is halved, down to the sample spacing, where the ends stand
/// for it as samples do (the Hausdorff bound of docs/map-analysis.md). A map mapped onto itself costs two
/// queries per segment instead of one per sample.
NearestGeometry::Partial NearestGeometry::max_over_primitives(const PlaneIsometry& t, std::size_t begin,
                                                              std::size_t end, double give_up) const {
  struct End {
    Eigen::Vector2d p;  // in the map, before T
    double d;
    std::size_t primitive;
  };
  Partial out;
  std::vector<std::pair<End, End>> pending;
  const double spacing = geometry_.sample_spacing;
  for (std::size_t i = begin; i < end && out.worst <= give_up; ++i) {
    const analysis::Primitive& prim = geometry_.primitives[i];
    const LabelGeometry& g = geometry_.labels[static_cast<std::size_t>(prim.label)];
    // Each query after the first starts from the previous answer, a few centimetres away.
    std::optional<Nearest> last;
    const auto query = [&](const Eigen::Vector2d& p) {
      const Eigen::Vector2d q = t(p);
      last = nearest(prim.label, q, last ? &*last : nullptr);
      return End{p, (last->point - q).norm(), last->primitive};
    };
    const auto index = static_cast<std::size_t>(prim.index);
    if (index >= g.segments.size()) {
      out.worst = std::max(out.worst, query(g.points[index - g.segments.size()]).d);
      continue;
    }
    pending.clear();
    pending.emplace_back(query(g.segments[index].a), query(g.segments[index].b));
    while (!pending.empty() && out.worst <= give_up) {
      const auto [a, b] = pending.back();
      pending.pop_back();
      out.worst = std::max({out.worst, a.d, b.d});
      if (a.primitive == b.primitive || (b.p - a.p).norm() <= spacing) continue;
      const End m = query(0.5 * (a.p + b.p));
      pending.push_back({a, m});
      pending.push_back({m, b});
    }
  }
  return out;
}

/// The maximum over all work in stretches of kStretch items: the first alone, the rest shared among
/// threads. The result is the running maximum up to the first stretch that passes give_up, whichever
/// thread finishes first — so every run returns the same value.
double NearestGeometry::max_residual(const PlaneIsometry& t, double give_up) const {
  const bool by_primitive = !field_ && !unknown_;
  const std::size_t items = by_primitive ? geometry_.primitives.size() : geometry_.samples.size();
  const auto stretch = [&](std::size_t k) {
    const std::size_t begin = k * kStretch, end = std::min(items, begin + kStretch);
    return by_primitive ? max_over_primitives(t, begin, end, give_up) : max_over_samples(t, begin, end, give_up);
  };
  const std::size_t stretches = (items + kStretch - 1) / kStretch;
  if (stretches == 0) return 0;
  std::vector<Partial> parts(stretches);
  parts[0] = stretch(0);
  if (parts[0].worst > give_up) return parts[0].worst;
  std::atomic<std::size_t> first_beyond{stretches};
  const auto count = static_cast<long long>(stretches);
#pragma omp parallel for schedule(dynamic, 1) if (stretches > 2)
  for (long long k = 1; k < count; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    if (ks > first_beyond.load(std::memory_order_relaxed)) continue;
    parts[ks] = stretch(ks);
    if (parts[ks].worst <= give_up) continue;
    std::size_t seen = first_beyond.load();
    while (ks < seen && !first_beyond.compare_exchange_weak(seen, ks)) {
    }
  }
  double worst = 0;
  std::size_t skipped = 0;
  for (const Partial& p : parts) {
    worst = std::max(worst, p.worst);
    if (worst > give_up) return worst;
    skipped += p.skipped;
  }
  if (2 * skipped > items) return std::numeric_limits<double>::infinity();
  return worst;
}

/// The F-quantile of the samples' distances: the smallest of the k = ⌊(1 − F)·N⌋ + 1 largest, kept in a
/// min-heap; once the heap is full and its least is beyond give_up, so is the quantile.
double NearestGeometry::quantile_residual(const PlaneIsometry& t, double give_up) const {
  const std::size_t n = geometry_.samples.size();
  const auto k = static_cast<std::size_t>(std::floor((1 - coverage_) * static_cast<double>(n))) + 1;
  std::priority_queue<double, std::vector<double>, std::greater<double>> largest;
  std::size_t skipped = 0;
  for (const Sample& s : geometry_.samples) {
    const Eigen::Vector2d q = t(s.p);
    const double d = distance(s.label, q);
    if (excused(q, d, tolerance_)) {
      ++skipped;
      continue;
    }
    if (largest.size() < k) largest.push(d);
    else if (d > largest.top()) {
      largest.pop();
      largest.push(d);
    }
    if (largest.size() == k && largest.top() > give_up) return largest.top();
  }
  if (2 * skipped > n) return std::numeric_limits<double>::infinity();
  return largest.size() < k ? 0.0 : largest.top();
}

double NearestGeometry::directed_residual(const PlaneIsometry& t, double give_up) const {
  return coverage_ < 1 ? quantile_residual(t, give_up) : max_residual(t, give_up);
}

NearestGeometry::MatchReport NearestGeometry::match_report(const PlaneIsometry& t, double tolerance) const {
  MatchReport out;
  const double n = static_cast<double>(std::max<std::size_t>(geometry_.samples.size(), 1));
  for (const PlaneIsometry& u : {t, t.inverse()}) {
    std::size_t seen = 0, matched = 0;
    for (const Sample& s : geometry_.samples) {
      const Eigen::Vector2d q = u(s.p);
      const double d = distance(s.label, q);
      if (excused(q, d, tolerance)) continue;
      ++seen;
      if (d <= tolerance) ++matched;
      else out.unmatched.push_back(s.p);
    }
    if (seen > 0) out.coverage = std::min(out.coverage, static_cast<double>(matched) / static_cast<double>(seen));
    out.unknown_share = std::max(out.unknown_share, static_cast<double>(geometry_.samples.size() - seen) / n);
  }
  return out;
}

double NearestGeometry::residual(const PlaneIsometry& t, double give_up) const {
  const double forward = directed_residual(t, give_up);
  if (forward > give_up || t.involution()) return forward;
  return std::max(forward, directed_residual(t.inverse(), give_up));
}

}  // namespace reorient::analysis
