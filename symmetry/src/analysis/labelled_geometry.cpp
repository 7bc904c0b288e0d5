#include "analysis/labelled_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <utility>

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

  for (int li = 0; li < static_cast<int>(out.labels.size()); ++li) {
    const LabelGeometry& g = out.labels[static_cast<std::size_t>(li)];
    for (const Segment& s : g.segments) {
      const double l = (s.b - s.a).norm();
      const int pieces = std::max(1, static_cast<int>(std::ceil(l / step)));
      for (int k = 0; k <= pieces; ++k) out.samples.push_back({s.a + (s.b - s.a) * (double(k) / pieces), li});
      out.radius = std::max({out.radius, (s.a - out.centroid).norm(), (s.b - out.centroid).norm()});
    }
    for (const Eigen::Vector2d& p : g.points) {
      out.samples.push_back({p, li});
      out.radius = std::max(out.radius, (p - out.centroid).norm());
    }
  }
  std::mt19937 rng(12345);
  std::shuffle(out.samples.begin(), out.samples.end(), rng);
  return out;
}

}  // namespace reorient::analysis
