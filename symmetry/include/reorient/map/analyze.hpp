#pragma once
/// @file
/// analyze(): the symmetry group of a 2-D map — rotation order n, centre, mirror axes — within a
/// metric tolerance ε, refined by least squares.
///
/// The rotation centre is searched about several centre hypotheses (analysis/centre_candidates.hpp), so
/// that a repeated vertex, a doubled wall or a stray element that moves one of them does not hide the
/// symmetry. A candidate isometry g is a symmetry when the Hausdorff distance between g(M) and M, taken per label
/// (every element must land on geometry of its own label), is at most ε. The test is a maximum, never
/// an average: one door gap or one unique landmark must break a symmetry however large the rest of the
/// map is — unless AnalyzeParams::coverage asks for a partial symmetry, whose unmatched parts are then
/// reported. docs/map-analysis.md describes the algorithm, its guarantees and its complexity.

#include <cstddef>
#include <optional>
#include <vector>

#include "reorient/map/map.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace reorient {

struct AnalyzeParams {
  /// ε in metres; empty → default_tolerance(map).
  std::optional<double> tolerance;
  /// Largest rotation order searched. A map symmetric under a rotation finer than 2π/max_order (a disc,
  /// an annulus, a single point) is reported as continuous with order = max_order.
  int max_order{64};
  /// Sample spacing along segments as a fraction of ε; the residual is exact up to half a spacing.
  double sample_spacing_fraction{0.25};
  /// Upper bound on the number of samples (the spacing grows beyond it; the result reports the spacing).
  std::size_t max_samples{std::size_t(1) << 21};
  /// F ∈ (0, 1]: a group element holds when at least the fraction F of the map (by sampled length)
  /// lies within ε of its image — partial symmetry, e.g. a warehouse whose racks repeat except for one
  /// desk. 1: every part must match (the strict answer).
  double coverage{1};

  /// Throws InvalidArgument naming the first bad field.
  void validate() const;
};

/// A rotation order that was tried, passed the coarse test, and failed after refinement.
struct RejectedSymmetry {
  int order{0};
  double residual{0};
};

/// A region of the map that a group element does not reproduce within ε (the samples without a
/// counterpart, clustered on a grid of 5ε).
struct Mismatch {
  Eigen::Vector2d center{Eigen::Vector2d::Zero()};
  double extent_m{0};  ///< diagonal of the region's bounding box
  double fraction{0};  ///< of the map's samples
};

/// A group element that was tried and did not hold within ε: a rotation order above the one found (it
/// passed the coarse test about some centre hypothesis, then failed after refinement), or a mirror axis
/// the group's closure needed and the data did not support.
struct NearestMiss {
  enum class Kind { rotation, mirror };
  Kind kind{Kind::rotation};
  int order{0};      ///< rotation: the order rejected
  double angle{0};   ///< mirror: the axis direction, rad in [0, π)
  Eigen::Vector2d center{Eigen::Vector2d::Zero()};  ///< the refined centre (rotations) or the axis' point
  double residual{0};  ///< Hausdorff residual after refinement (metres)
  double coverage{0};  ///< fraction of the map within ε of its image (the rotation by 2π/order for rotations)
  std::vector<Mismatch> mismatches;  ///< the largest regions without a counterpart, largest first (≤ 5)
};

/// How one element of the group found matches the map: the rotation by 2πm/n, or a mirror axis.
struct ElementMatch {
  NearestMiss::Kind kind{NearestMiss::Kind::rotation};
  int m{0};          ///< rotation: the multiple of 2π/n
  double angle{0};   ///< mirror: the axis direction
  double coverage{1};  ///< fraction of the map within ε of its image (1 at coverage = 1)
  std::vector<Mismatch> mismatches;  ///< largest first (≤ 5); none at coverage = 1
};

struct MapSymmetry {
  /// C_n with its centre and the mirror axes found. For n = 1 the centre is the map's centroid, which
  /// every mirror axis passes through; it is not a rotation centre.
  SymmetryGroupd group;
  /// True when the map is symmetric under arbitrarily small rotations (within ε); order is then capped.
  bool continuous{false};
  /// For a continuous map: whether every line through the centre is also a mirror axis (a disc, not a
  /// spiral). Individual axes are not listed then.
  bool continuous_mirror{false};
  /// The tolerance used (metres).
  double tolerance{0};
  /// Largest Hausdorff residual over the reported symmetries after refinement (0 for the trivial group);
  /// with AnalyzeParams::coverage F < 1, the largest F-quantile of the samples' distances instead. A
  /// grid's is measured between its occupied cells (docs/map-formats.md).
  double residual{0};
  /// Effective sample spacing (metres); residuals are exact to within half of it.
  double sample_spacing{0};
  std::size_t elements{0};
  /// Per element of the group (rotations m = 1 … n−1, then the mirror axes): how it matches.
  std::vector<ElementMatch> element_matches;
  /// Grid maps with unknown cells: the largest fraction of the map that an element of the group sends
  /// farther than ε from any wall but onto (or beside) unknown cells, where it was neither confirmed
  /// nor refuted (0 without unknown cells).
  double unknown_fraction{0};
  /// The rejected rotation order above the one found that came closest (smallest residual), if any
  /// passed the coarse test: explains "why not more symmetric" on near-symmetric maps (a nearly square
  /// rectangle: C_2 found, order 4 missed).
  std::optional<RejectedSymmetry> nearest_miss;
  /// Every rejected rotation order above the one found (descending), then every mirror axis of D_n that
  /// did not hold (by angle) when the group has none: the group itself is always closed — no mirror
  /// axes or exactly n, spaced π/n through the centre.
  std::vector<NearestMiss> nearest_misses;
};

/// 0.5 % of the bounding-box diagonal, at least two raster cells for grid maps, at least 1 µm.
double default_tolerance(const Map& map);

/// Throws InvalidArgument for an empty map or bad parameters, InputError for a malformed map.
MapSymmetry analyze(const Map& map, const AnalyzeParams& params = {});

}  // namespace reorient
