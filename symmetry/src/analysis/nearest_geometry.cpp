#include "analysis/nearest_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Simple_cartesian.h>
#include <opencv2/imgproc.hpp>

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
}  // namespace

struct NearestGeometry::Index {
  std::vector<Segment3> segments;  ///< the label's segments, then one tiny segment per point
  std::size_t segment_count{0};
  std::vector<Eigen::Vector2d> points;
  std::unique_ptr<Tree> tree;
};

NearestGeometry::NearestGeometry(const LabelledGeometry& geometry, const UnknownCells* unknown, double margin,
                                 double coverage)
    : geometry_(geometry), coverage_(coverage) {
  if (unknown) {
    unknown_ = *unknown;
    const int grow = static_cast<int>(std::ceil(std::max(0.0, margin) / unknown->resolution));
    if (grow > 0) {
      cv::Mat cells(unknown->height, unknown->width, CV_8UC1, unknown_->cells.data());
      const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * grow + 1, 2 * grow + 1));
      cv::Mat grown;
      cv::dilate(cells, grown, kernel);
      unknown_->cells.assign(grown.datastart, grown.dataend);
    }
  }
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
    index->tree->accelerate_distance_queries();
    per_label_.push_back(std::move(index));
  }
}

NearestGeometry::~NearestGeometry() = default;

NearestGeometry::Match NearestGeometry::closest_match(int label, const Eigen::Vector2d& q) const {
  const Index& index = *per_label_[static_cast<std::size_t>(label)];
  const auto [c, primitive] = index.tree->closest_point_and_primitive(Point3(q.x(), q.y(), 0));
  const std::size_t id = static_cast<std::size_t>(primitive - index.segments.cbegin());
  if (id >= index.segment_count) return {index.points[id - index.segment_count], Eigen::Matrix2d::Identity()};
  Match best{Eigen::Vector2d(c.x(), c.y()), Eigen::Matrix2d::Identity()};
  const Segment3& s = *primitive;
  const Eigen::Vector2d a(s.source().x(), s.source().y()), d = Eigen::Vector2d(s.target().x(), s.target().y()) - a;
  const double t = (best.point - a).dot(d) / d.squaredNorm();
  // Away from the segment's ends the match only fixes the normal direction (point-to-line ICP, which
  // converges in a few rounds where point-to-point creeps along the wall).
  if (t > 1e-6 && t < 1 - 1e-6) {
    const Eigen::Vector2d n = Eigen::Vector2d(-d.y(), d.x()).normalized();
    best.projection = n * n.transpose();
  }
  return best;
}

bool NearestGeometry::on_unknown(const Eigen::Vector2d& q) const { return unknown_ && unknown_->unknown_at(q); }

/// The F-quantile of the distances (F = 1: their maximum): the smallest of the k = ⌊(1 − F)·N⌋ + 1
/// largest, kept in a min-heap; once the heap is full and its least is beyond give_up, so is the quantile.
double NearestGeometry::directed_residual(const PlaneIsometry& t, double give_up) const {
  const std::size_t n = geometry_.samples.size();
  const auto k = static_cast<std::size_t>(std::floor((1 - coverage_) * static_cast<double>(n))) + 1;
  std::priority_queue<double, std::vector<double>, std::greater<double>> largest;
  std::size_t skipped = 0;
  for (const Sample& s : geometry_.samples) {
    const Eigen::Vector2d q = t(s.p);
    if (on_unknown(q)) {
      ++skipped;
      continue;
    }
    const double d = (closest(s.label, q) - q).norm();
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

NearestGeometry::MatchReport NearestGeometry::match_report(const PlaneIsometry& t, double tolerance) const {
  MatchReport out;
  const double n = static_cast<double>(std::max<std::size_t>(geometry_.samples.size(), 1));
  for (const PlaneIsometry& u : {t, t.inverse()}) {
    std::size_t seen = 0, matched = 0;
    for (const Sample& s : geometry_.samples) {
      const Eigen::Vector2d q = u(s.p);
      if (on_unknown(q)) continue;
      ++seen;
      if ((closest(s.label, q) - q).norm() <= tolerance) ++matched;
      else out.unmatched.push_back(s.p);
    }
    if (seen > 0) out.coverage = std::min(out.coverage, static_cast<double>(matched) / static_cast<double>(seen));
    out.unknown_share = std::max(out.unknown_share, static_cast<double>(geometry_.samples.size() - seen) / n);
  }
  return out;
}

double NearestGeometry::residual(const PlaneIsometry& t, double give_up) const {
  const double forward = directed_residual(t, give_up);
  if (forward > give_up) return forward;
  return std::max(forward, directed_residual(t.inverse(), give_up));
}

}  // namespace reorient::analysis
