#pragma once
// Generated maps for the analysis tests: regular polygons, replicated random wedges, rigid motions.

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "reorient/geometry/angle.hpp"
#include "reorient/map/map.hpp"

namespace reorient::testing {

inline std::vector<Eigen::Vector2d> regular_polygon(int n, double r, double phase = 0,
                                                    const Eigen::Vector2d& c = Eigen::Vector2d::Zero()) {
  std::vector<Eigen::Vector2d> v;
  for (int k = 0; k < n; ++k) {
    const double a = phase + 2 * pi_v<double> * k / n;
    v.push_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return v;
}

/// One random fundamental wedge of points and segments, replicated n times about the origin (and mirrored
/// across the x axis first when `dihedral`). Every element of the wedge has one of `labels` labels.
struct WedgeSpec {
  int n{2};
  bool dihedral{false};
  unsigned seed{1};
  int points{4};
  int segments{3};
  int labels{2};
  double radius{5};
  /// Length of each generated segment; 0 → random lengths up to a quarter of the radius.
  double segment_length{0};
};

inline Map replicated_wedge(const WedgeSpec& spec) {
  std::mt19937 rng(spec.seed);
  const double wedge = 2 * pi_v<double> / spec.n;
  // Keep generated features away from the wedge's borders and the centre so that no two copies merge.
  std::uniform_real_distribution<double> ang(0.15 * wedge, (spec.dihedral ? 0.45 : 0.85) * wedge);
  std::uniform_real_distribution<double> rad(0.3 * spec.radius, spec.radius);
  std::uniform_int_distribution<int> lab(0, spec.labels - 1);
  auto polar = [](double r, double a) { return Eigen::Vector2d(r * std::cos(a), r * std::sin(a)); };
  struct Item {
    std::vector<Eigen::Vector2d> v;
    std::string label;
  };
  std::vector<Item> wedge_items;
  for (int i = 0; i < spec.points; ++i) wedge_items.push_back({{polar(rad(rng), ang(rng))}, "L" + std::to_string(lab(rng))});
  for (int i = 0; i < spec.segments; ++i) {
    const double r = rad(rng), a = ang(rng);
    if (spec.segment_length > 0) {
      const double dir = 2 * pi_v<double> * std::generate_canonical<double, 32>(rng);
      const Eigen::Vector2d p = polar(r, a);
      wedge_items.push_back({{p, p + spec.segment_length * Eigen::Vector2d(std::cos(dir), std::sin(dir))},
                             "L" + std::to_string(lab(rng))});
      continue;
    }
    const double r2 = std::max(0.3 * spec.radius, r - 0.25 * spec.radius * std::generate_canonical<double, 32>(rng));
    wedge_items.push_back({{polar(r, a), polar(r2, a + 0.1 * wedge)}, "L" + std::to_string(lab(rng))});
  }
  if (spec.dihedral) {
    const std::size_t count = wedge_items.size();
    for (std::size_t i = 0; i < count; ++i) {
      Item m = wedge_items[i];
      for (auto& p : m.v) p.y() = -p.y();
      wedge_items.push_back(m);
    }
  }
  Map map;
  map.source = "replicated wedge";
  for (int k = 0; k < spec.n; ++k) {
    const Eigen::Rotation2Dd r(wedge * k);
    for (const Item& it : wedge_items) {
      std::vector<Eigen::Vector2d> v;
      for (const auto& p : it.v) v.push_back(r * p);
      if (v.size() == 1) map.add_point(v.front(), it.label);
      else map.add_polyline(v, it.label);
    }
  }
  return map;
}

/// Applies `f` to every vertex of the map: points, polylines, outer rings and holes.
template <class F>
Map with_every_vertex(Map map, F&& f) {
  for (MapElement& e : map.elements) {
    for (auto& p : e.vertices) f(p);
    for (auto& p : e.polygon.outer) f(p);
    for (auto& h : e.polygon.holes)
      for (auto& p : h) f(p);
  }
  return map;
}

/// Adds independent uniform noise of at most `amplitude` metres (per coordinate / sqrt 2) to every vertex.
inline Map jittered(Map map, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude / std::sqrt(2.0), amplitude / std::sqrt(2.0));
  return with_every_vertex(std::move(map), [&](Eigen::Vector2d& p) { p += Eigen::Vector2d(u(rng), u(rng)); });
}

/// Applies `f` to every vertex sequence of the map: polylines, outer rings and holes.
template <class F>
Map with_vertex_lists(Map map, F&& f) {
  for (MapElement& e : map.elements) {
    if (e.kind == MapElement::Kind::Polyline) f(e.vertices, false);
    if (e.kind == MapElement::Kind::Polygon) {
      f(e.polygon.outer, true);
      for (auto& h : e.polygon.holes) f(h, true);
    }
  }
  return map;
}

/// Every polyline and ring run the other way.
inline Map reversed(Map map) {
  return with_vertex_lists(std::move(map), [](std::vector<Eigen::Vector2d>& v, bool) { std::reverse(v.begin(), v.end()); });
}

/// Every ring starting `k` vertices later.
inline Map ring_starts_moved(Map map, int k) {
  return with_vertex_lists(std::move(map), [k](std::vector<Eigen::Vector2d>& v, bool ring) {
    if (ring && !v.empty()) std::rotate(v.begin(), v.begin() + (k % static_cast<int>(v.size())), v.end());
  });
}

/// Every edge split in two at its midpoint.
inline Map subdivided(Map map) {
  return with_vertex_lists(std::move(map), [](std::vector<Eigen::Vector2d>& v, bool ring) {
    std::vector<Eigen::Vector2d> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      out.push_back(v[i]);
      if (i + 1 < v.size()) out.push_back(0.5 * (v[i] + v[i + 1]));
      else if (ring) out.push_back(0.5 * (v[i] + v.front()));
    }
    v = std::move(out);
  });
}

/// One vertex of every polyline and ring repeated `times` times in place (a hand-drawn map's stutter).
inline Map stuttered(Map map, int times, unsigned seed) {
  std::mt19937 rng(seed);
  return with_vertex_lists(std::move(map), [&](std::vector<Eigen::Vector2d>& v, bool) {
    if (v.empty()) return;
    const auto at = std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng);
    v.insert(v.begin() + static_cast<std::ptrdiff_t>(at), static_cast<std::size_t>(times), v[at]);
  });
}

/// Labels renamed one to one, and the elements in another order.
inline Map renamed_and_shuffled(Map map, unsigned seed) {
  for (MapElement& e : map.elements) e.label = "renamed/" + e.label + "/" + std::to_string(e.label.size());
  std::mt19937 rng(seed);
  std::shuffle(map.elements.begin(), map.elements.end(), rng);
  return map;
}

/// The map seen in a mirror: y → −y (an improper rigid motion).
inline Map mirrored(Map map) {
  return with_every_vertex(std::move(map), [](Eigen::Vector2d& p) { p.y() = -p.y(); });
}

}  // namespace reorient::testing
