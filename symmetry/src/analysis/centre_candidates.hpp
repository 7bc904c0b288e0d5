#pragma once
// Where the rotation centre of a map may be: points that every label-preserving isometry of the map
// fixes, each from a source that a different kind of defect disturbs (docs/map-analysis.md, "Centre
// hypotheses").

#include <vector>

#include <Eigen/Core>

#include "analysis/labelled_geometry.hpp"

namespace reorient::analysis {

/// Candidates in a fixed order (a map gives the same list however its elements, vertices and labels are
/// ordered or named): the length-weighted centroid first, then the centre of the minimum enclosing
/// circle of all vertices, the area centroid of the polygons, each label's own centroid, the centre of the
/// bounding box, and the centres implied by pairs of rare features — the points of a label with few of
/// them (a goal, a door, a landmark), the open ends of a label's lines (door gaps), a label's corners
/// of one angle when there are few: the midpoint of a pair for a half turn, the two apexes for a
/// 1/3 … 1/8 turn. A candidate within `merge_distance` of an earlier one is dropped.
/// `features` are the map's rare_features().
std::vector<Eigen::Vector2d> centre_candidates(const LabelledGeometry& g,
                                               const std::vector<std::vector<Eigen::Vector2d>>& features,
                                               double merge_distance);

/// The rare features of a map, kind by kind (a label's points, its line ends, its corners of one 15°
/// bin of angle; kinds of at most six): every isometry of the map permutes each kind, so its members
/// and their midpoints lie on the mirror axes in twos or alone.
std::vector<std::vector<Eigen::Vector2d>> rare_features(const LabelledGeometry& g);

}  // namespace reorient::analysis
