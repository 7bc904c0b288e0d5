#pragma once
// The analysis' view of a Map: per label, the segments and isolated points, plus a sampling of all
// geometry that bounds the Hausdorff residual (see docs/map-analysis.md).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "reorient/map/map.hpp"

namespace reorient::analysis {

struct Segment {
  Eigen::Vector2d a, b;
};

struct LabelGeometry {
  std::string label;
  std::vector<Segment> segments;
  std::vector<Eigen::Vector2d> points;
};

struct Sample {
  Eigen::Vector2d p;
  int label;  ///< index into LabelledGeometry::labels
};

/// One segment or isolated point of a label: `index` counts the label's segments, then its points.
struct Primitive {
  int label;
  int index;
};

/// How many samples (and primitives) come first in random order: enough for an early-exit check to
/// reject a wrong candidate; the rest follow in spatial order (the primitives sorted along a Z-curve),
/// so that consecutive nearest-geometry queries touch nearby parts of the search tree.
constexpr std::size_t kShuffledPrefix = 4096;

struct LabelledGeometry {
  std::vector<LabelGeometry> labels;
  /// Every segment and point, ordered like the samples.
  std::vector<Primitive> primitives;
  /// Samples along every segment at spacing ≤ `sample_spacing`, endpoints included, and every point —
  /// or, for a grid (Map::occupied, one label), the centres of the occupied cells on the border of the
  /// occupied set. The first kShuffledPrefix are a random draw (fixed seed) so that early-exit
  /// verification rejects a wrong candidate after a few; the rest follow the drawing or the grid's rows,
  /// so that any subset taken at a stride is spread over the map.
  std::vector<Sample> samples;
  double sample_spacing{0};
  /// Length-weighted centroid of segments and unit-weighted centroid of points: invariant under every
  /// label-preserving isometry of the map, so the rotation centre and every mirror axis pass through it.
  /// A repeated vertex adds nothing (a zero-length edge is dropped; only an element that collapses to
  /// one place becomes a point).
  Eigen::Vector2d centroid{Eigen::Vector2d::Zero()};
  /// Area-weighted centroid of the polygons' areas (holes cut out); empty without polygons of area.
  /// Unmoved by repeated vertices, split edges or a ring's start and direction.
  std::optional<Eigen::Vector2d> area_centroid;
  /// Largest distance of any vertex from the centroid.
  double radius{0};
  std::size_t element_count{0};
};

/// What LabelledGeometry::centroid is made of, for one label: the length-weighted sum of its segments'
/// midpoints plus the sum of its points, its drawn length and its point count.
struct CentroidMoment {
  Eigen::Vector2d sum{Eigen::Vector2d::Zero()};
  double length{0};
  std::size_t points{0};
  double weight() const { return length + static_cast<double>(points); }
};
CentroidMoment centroid_moment(const LabelGeometry& g);

/// Builds the per-label geometry. `spacing` is the requested sample spacing; it grows if the map would
/// need more than `max_samples` samples (the effective value is stored in the result; a grid's is its
/// cell size, grown likewise when its border cells are thinned to `max_samples`).
LabelledGeometry make_labelled_geometry(const Map& map, double spacing, std::size_t max_samples);

}  // namespace reorient::analysis
