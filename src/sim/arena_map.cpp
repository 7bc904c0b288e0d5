#include "reorient/sim/arena_map.hpp"

#include <algorithm>
#include <cmath>

#include "reorient/error.hpp"
#include "reorient/map/landmarks.hpp"

namespace reorient::sim {

ArenaGeometry arena_geometry(const Map& map, const ArenaMapOptions& options) {
  using std::isfinite;
  REORIENT_CHECK(!options.pillar_label.empty(), "arena_geometry: pillar_label must not be empty");
  REORIENT_CHECK(isfinite(options.pillar_radius) && options.pillar_radius > 0,
                 "arena_geometry: pillar_radius must be > 0 m, got ", options.pillar_radius);
  REORIENT_CHECK(isfinite(options.pillar_height) && options.pillar_height > 0,
                 "arena_geometry: pillar_height must be > 0 m, got ", options.pillar_height);
  REORIENT_CHECK(isfinite(options.wall_height) && options.wall_height > 0,
                 "arena_geometry: wall_height must be > 0 m, got ", options.wall_height);
  ArenaGeometry a;
  a.floor = floor_ring(map, options.wall_label);
  a.wall_height = options.wall_height;
  for (const auto& e : map.elements) {
    if (e.label == options.wall_label && e.kind == MapElement::Kind::Polygon && !e.polygon.holes.empty())
      a.outer = e.polygon.outer;
  }
  // Pillar centres: landmark_map()'s centroids, in element order.
  LandmarkMapOptions lo;
  lo.centroid_labels = {options.pillar_label};
  lo.floor_label = options.wall_label;
  lo.floor_corners = false;
  bool any = false;
  for (const auto& e : map.elements) any = any || e.label == options.pillar_label;
  if (!any) return a;
  const LandmarkMap<double> lm = landmark_map(map, lo);
  std::size_t k = 0;
  for (const auto& e : map.elements) {
    if (e.label != options.pillar_label) continue;
    ArenaPillar p;
    p.center = lm.landmarks()[k++].position;
    p.height = options.pillar_height;
    p.radius = options.pillar_radius;
    if (e.kind == MapElement::Kind::Polygon && !e.polygon.outer.empty()) {
      double r = 0;
      for (const auto& v : e.polygon.outer) r += (v - p.center).norm();
      p.radius = r / double(e.polygon.outer.size());
    }
    a.pillars.push_back(p);
  }
  return a;
}

}  // namespace reorient::sim
