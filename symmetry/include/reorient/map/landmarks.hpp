#pragma once
/// @file
/// From a labelled map to the point-landmark map of LandmarkSensorModel.
///
/// A map describes objects as polygons ("pillar" 16-gons, a "wall" polygon with a hole); a landmark
/// sensor sees points. landmark_map() chooses the points generically by label: every element of a
/// centroid label becomes one landmark at its centroid (area centroid of a polygon's outer ring, the
/// vertex of a point, the vertex mean of a polyline), and the floor polygon's vertices (the wall's inner
/// corners) become landmarks of one more class. The floor is the hole of the floor label's polygon.

#include <string>
#include <vector>

#include "reorient/map/map.hpp"
#include "reorient/world/landmark_map.hpp"

namespace reorient {

struct LandmarkMapOptions {
  /// Labels whose elements become landmarks at their centroids; label k becomes class k.
  std::vector<std::string> centroid_labels{"pillar"};
  /// Label of the polygon that bounds the floor. Its largest hole (by area) is the floor; a polygon
  /// without holes is itself the floor. Exactly one element of this label must be a polygon.
  std::string floor_label{"wall"};
  /// Whether the floor polygon's vertices become landmarks, of class centroid_labels.size().
  bool floor_corners{true};
  /// Name of that class in LandmarkMap::class_names().
  std::string corner_class_name{"corner"};
};

/// Builds the landmark map; class_names() are centroid_labels followed by corner_class_name (when
/// floor_corners). Throws InputError naming the map's source when the floor label has no polygon or
/// more than one, or when no landmark results; InvalidArgument for an empty option label.
LandmarkMap<double> landmark_map(const Map& map, const LandmarkMapOptions& options = {});

/// The floor ring that landmark_map() uses (counter-clockwise), for other consumers of the same map
/// (the simulator's arena). Same errors as landmark_map().
Ring floor_ring(const Map& map, const std::string& floor_label = "wall");

}  // namespace reorient
