#include "analysis/labelled_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace reorient::analysis {

namespace {

void add_ring(std::vector<Segment>& out, const Ring& ring) {
  for (std::size_t i = 0; i < ring.size(); ++i) out.push_back({ring[i], ring[(i + 1) % ring.size()]});
}

/// The element's edges of non-zero length; an element without any (every vertex at one place) is the
/// point it collapsed to.
void add_edges(LabelGeometry& g, const std::vector<Segment>& edges) {
  const std::size_t before = g.segments.size();
  for (const Segment& s : edges)
    if ((s.b - s.a).norm() > 0) g.segments.push_back(s);
  if (g.segments.size() == before && !edges.empty()) g.points.push_back(edges.front().a);
}

/// Twice the signed area of a ring and the area-weighted sum of its triangles' centroids (× 6 A).
std::pair<double, Eigen::Vector2d> ring_moments(const Ring& ring) {
  double a2 = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Eigen::Vector2d& p = ring[i];
    const Eigen::Vector2d& q = ring[(i + 1) % ring.size()];
    const double cross = p.x() * q.y() - q.x() * p.y();
    a2 += cross;
    c += cross * (p + q);
  }
  return {a2, c};
}

/// Samples along every segment at spacing ≤ `step`, endpoints included, and every point.
void contour_samples(LabelledGeometry& out, double step) {
  const auto pieces_of = [&](const Segment& s) { return std::max(1, static_cast<int>(std::ceil((s.b - s.a).norm() / step))); };
  std::size_t count = 0;
  for (const LabelGeometry& g : out.labels) {
    for (const Segment& s : g.segments) count += static_cast<std::size_t>(pieces_of(s)) + 1;
    count += g.points.size();
  }
  out.samples.reserve(count);
  for (int li = 0; li < static_cast<int>(out.labels.size()); ++li) {
    const LabelGeometry& g = out.labels[static_cast<std::size_t>(li)];
    for (const Segment& s : g.segments) {
      const int pieces = pieces_of(s);
      for (int k = 0; k <= pieces; ++k) out.samples.push_back({s.a + (s.b - s.a) * (double(k) / pieces), li});
    }
    for (const Eigen::Vector2d& p : g.points) out.samples.push_back({p, li});
  }
}

/// A grid's samples are the centres of its occupied cells on the border of the occupied set (a cell with
/// a 4-neighbour that is not occupied): the data themselves, where the traced contours cut corners
/// between cell centres.
void grid_samples(LabelledGeometry& out, const GridCells& occupied) {
  const cv::Mat cells(occupied.height, occupied.width, CV_8UC1, const_cast<unsigned char*>(occupied.cells.data()));
  const cv::Mat set = cells != 0;
  cv::Mat inner;
  cv::erode(set, inner, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)), cv::Point(-1, -1), 1,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  std::vector<cv::Point> border;
  cv::findNonZero(set & ~inner, border);
  out.samples.reserve(border.size());
  for (const cv::Point& cell : border) out.samples.push_back({occupied.centre(cell.x, cell.y), 0});
  out.sample_spacing = occupied.resolution;
}

/// Position along a Z-order curve over the samples' bounding box, 2¹⁶ cells a side.
class SpatialKey {
 public:
  explicit SpatialKey(const LabelledGeometry& g) {
    lo_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo_;
    for (const Sample& s : g.samples) {
      lo_ = lo_.cwiseMin(s.p);
      hi = hi.cwiseMax(s.p);
    }
    scale_ = 65535.0 / std::max((hi - lo_).maxCoeff(), 1e-300);
  }
  std::uint64_t operator()(const Eigen::Vector2d& p) const {
    const auto cell = [&](double v, double lo) {
      return static_cast<std::uint32_t>(std::clamp((v - lo) * scale_, 0.0, 65535.0));
    };
    return spread(cell(p.x(), lo_.x())) | (spread(cell(p.y(), lo_.y())) << 1);
  }

 private:
  static std::uint64_t spread(std::uint64_t v) {
    v = (v | (v << 16)) & 0x0000FFFF0000FFFFULL;
    v = (v | (v << 8)) & 0x00FF00FF00FF00FFULL;
    v = (v | (v << 4)) & 0x0F0F0F0F0F0F0F0FULL;
    v = (v | (v << 2)) & 0x3333333333333333ULL;
    return (v | (v << 1)) & 0x5555555555555555ULL;
  }
  Eigen::Vector2d lo_;
  double scale_{1};
};

/// A uniformly random draw of kShuffledPrefix items moved to the front (partial Fisher–Yates).
template <class T>
void shuffled_prefix(std::vector<T>& items, std::mt19937& rng) {
  const std::size_t n = items.size();
  for (std::size_t i = 0; i < std::min(n, kShuffledPrefix); ++i)
    std::swap(items[i], items[i + static_cast<std::size_t>(rng() % (n - i))]);
}

/// Everything after the shuffled prefix in spatial order (stable: the same order on every run).
template <class T, class Key>
void spatial_tail(std::vector<T>& items, Key key) {
  if (items.size() <= kShuffledPrefix) return;
  std::vector<std::pair<std::uint64_t, T>> keyed;
  keyed.reserve(items.size() - kShuffledPrefix);
  for (std::size_t i = kShuffledPrefix; i < items.size(); ++i) keyed.emplace_back(key(items[i]), items[i]);
  std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < keyed.size(); ++i) items[kShuffledPrefix + i] = keyed[i].second;
}

}  // namespace

CentroidMoment centroid_moment(const LabelGeometry& g) {
  CentroidMoment m;
  for (const Segment& s : g.segments) {
    const double l = (s.b - s.a).norm();
    m.sum += l * 0.5 * (s.a + s.b);
    m.length += l;
  }
  for (const Eigen::Vector2d& p : g.points) m.sum += p;
  m.points = g.points.size();
  return m;
}

LabelledGeometry make_labelled_geometry(const Map& map, double spacing, std::size_t max_samples) {
  LabelledGeometry out;
  out.element_count = map.size();
  std::map<std::string, int> index;
  auto label_of = [&](const std::string& name) -> LabelGeometry& {
    auto [it, inserted] = index.emplace(name, static_cast<int>(out.labels.size()));
    if (inserted) out.labels.push_back(LabelGeometry{name, {}, {}});
    return out.labels[static_cast<std::size_t>(it->second)];
  };

  double area = 0;
  Eigen::Vector2d area_moment = Eigen::Vector2d::Zero();
  std::vector<Segment> edges;
  for (const MapElement& e : map.elements) {
    LabelGeometry& g = label_of(e.label);
    edges.clear();
    switch (e.kind) {
      case MapElement::Kind::Point:
        g.points.push_back(e.vertices.front());
        break;
      case MapElement::Kind::Polyline:
        for (std::size_t i = 0; i + 1 < e.vertices.size(); ++i) edges.push_back({e.vertices[i], e.vertices[i + 1]});
        add_edges(g, edges);
        break;
      case MapElement::Kind::Polygon: {
        add_ring(edges, e.polygon.outer);
        for (const Ring& h : e.polygon.holes) add_ring(edges, h);
        add_edges(g, edges);
        // The outer ring's area less the holes', whichever way each ring runs.
        const auto [a2, m] = ring_moments(e.polygon.outer);
        const double sign = a2 < 0 ? -1.0 : 1.0;
        double element_a2 = sign * a2;
        Eigen::Vector2d element_m = sign * m;
        for (const Ring& h : e.polygon.holes) {
          const auto [ha2, hm] = ring_moments(h);
          const double hs = ha2 < 0 ? -1.0 : 1.0;
          element_a2 -= hs * ha2;
          element_m -= hs * hm;
        }
        area += element_a2;
        area_moment += element_m;
        break;
      }
    }
  }
  // Σ 6A·c over twice the areas: the centroid is moment / (3 · 2A).
  if (area > 0) out.area_centroid = area_moment / (3 * area);

  CentroidMoment all;
  for (const LabelGeometry& g : out.labels) {
    const CentroidMoment m = centroid_moment(g);
    all.sum += m.sum;
    all.length += m.length;
    all.points += m.points;
  }
  out.centroid = all.sum / all.weight();

  const double length = all.length;
  const std::size_t point_count = all.points;
  double step = spacing;
  const double budget = static_cast<double>(max_samples > point_count ? max_samples - point_count : 1);
  if (length / step > budget) step = length / budget;
  out.sample_spacing = step;

  const bool grid = map.occupied && out.labels.size() == 1;
  if (grid) grid_samples(out, *map.occupied);
  else contour_samples(out, step);
  for (int li = 0; li < static_cast<int>(out.labels.size()); ++li) {
    const LabelGeometry& g = out.labels[static_cast<std::size_t>(li)];
    for (const Segment& s : g.segments)
      out.radius = std::max({out.radius, (s.a - out.centroid).norm(), (s.b - out.centroid).norm()});
    for (const Eigen::Vector2d& p : g.points) out.radius = std::max(out.radius, (p - out.centroid).norm());
    for (std::size_t i = 0; i < g.segments.size() + g.points.size(); ++i) out.primitives.push_back({li, static_cast<int>(i)});
  }
  std::mt19937 rng(12345);
  const bool thinned = grid && out.samples.size() > max_samples;
  if (thinned) {
    // A contour's spacing grew to fit the budget; a grid's cells are thinned to a shuffled subset, which
    // keeps them spread over the whole map.
    std::shuffle(out.samples.begin(), out.samples.end(), rng);
    out.sample_spacing *= std::sqrt(static_cast<double>(out.samples.size()) / static_cast<double>(max_samples));
    out.samples.resize(max_samples);
  } else {
    // Samples come along the drawing or in the grid's raster order, both spatial already: a random
    // prefix drawn to the front leaves the rest as it is.
    shuffled_prefix(out.samples, rng);
  }
  const SpatialKey key(out);
  if (thinned) spatial_tail(out.samples, [&](const Sample& s) { return key(s.p); });
  std::shuffle(out.primitives.begin(), out.primitives.end(), rng);
  spatial_tail(out.primitives, [&](const Primitive& p) {
    const LabelGeometry& g = out.labels[static_cast<std::size_t>(p.label)];
    const auto i = static_cast<std::size_t>(p.index);
    return key(i < g.segments.size() ? g.segments[i].a : g.points[i - g.segments.size()]);
  });
  return out;
}

}  // namespace reorient::analysis
