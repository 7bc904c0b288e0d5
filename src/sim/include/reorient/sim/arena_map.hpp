#pragma once
/// @file
/// The arena a labelled map describes, as the renderer's ArenaGeometry.
///
/// Kept out of reorient::sim on purpose: the renderer works on plain geometry and links only the core
/// and the vision wing, while reading a map needs the map wing (CGAL, Ceres, yaml-cpp). This file is
/// the one place where the two meet, in its own library reorient::sim_map that depends on both, so
/// that the arrow points down from the experiment to the simulator and to the map wing, and neither of
/// those depends on the other.

#include <string>

#include "reorient/map/map.hpp"
#include "reorient/sim/renderer.hpp"

namespace reorient::sim {

struct ArenaMapOptions {
  /// The polygon whose largest hole is the floor and whose outer ring bounds the walls.
  std::string wall_label{"wall"};
  /// Polygons (or points) of this label become pillars at their centroids; a polygon's radius is the
  /// mean distance of its vertices from the centroid, a point's pillar_radius.
  std::string pillar_label{"pillar"};
  double pillar_radius{0.25};  ///< m, for point pillars
  double pillar_height{1.0};   ///< m
  double wall_height{0.4};     ///< m
};

/// ArenaGeometry of `map`: floor = the wall polygon's largest hole (the same ring landmark_map() uses
/// for the floor), outer = the wall polygon's outer ring, pillars from pillar_label, default colours.
/// Throws InputError naming the map when there is no wall polygon or more than one, InvalidArgument for
/// a bad option.
ArenaGeometry arena_geometry(const Map& map, const ArenaMapOptions& options = {});

}  // namespace reorient::sim
