#pragma once
// Exact nearest-geometry queries per label (one CGAL AABB tree over segments and points), distances to a
// grid's occupied cells (a distance transform), and the Hausdorff-type residual of a candidate isometry
// built on them.

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "analysis/labelled_geometry.hpp"
#include "analysis/plane_isometry.hpp"
#include "reorient/map/map.hpp"

namespace reorient::analysis {

class NearestGeometry {
 public:
  /// What the residuals measure beyond the geometry itself.
  struct Options {
    /// A grid's never-observed cells: a sample whose image misses the map by more than `tolerance` and
    /// lands on an unknown cell, or within one cell of one, neither confirms nor refutes the isometry —
    /// the residuals skip it. Unknown excuses a miss; a sample that matches counts wherever it lands.
    const GridCells* unknown{nullptr};
    double tolerance{0};
    /// F ∈ (0, 1]: the residuals are the F-quantile of the samples' distances instead of their maximum
    /// (F = 1: the Hausdorff residual), so that a symmetry may leave a fraction 1 − F unmatched.
    double coverage{1};
    /// A grid's occupied cells (geometry of one label): distances are measured to the nearest occupied
    /// cell centre rather than to the traced contours, so that a moved wall that lands inside a wall a
    /// few cells thick is matched, as a person reading the grid would say.
    const GridCells* occupied{nullptr};
  };
  NearestGeometry(const LabelledGeometry& geometry, const Options& options);
  ~NearestGeometry();
  NearestGeometry(const NearestGeometry&) = delete;
  NearestGeometry& operator=(const NearestGeometry&) = delete;

  /// The point of label `label`'s geometry nearest to `q`.
  Eigen::Vector2d closest(int label, const Eigen::Vector2d& q) const { return closest_match(label, q).point; }

  struct Match {
    Eigen::Vector2d point;
    /// Projection onto the directions in which the match constrains q: n nᵀ for the inside of a segment
    /// (the point may slide along it), the identity at a vertex or an isolated point.
    Eigen::Matrix2d projection;
  };
  Match closest_match(int label, const Eigen::Vector2d& q) const;
  /// For a grid measured by its occupied cells: the centre of (about) the nearest occupied cell, matched
  /// point to point — the correspondences the grid's residuals agree with. Quantised to cells, they only
  /// converge from within half a cell, so they finish what contour matches begin. Only when
  /// measures_cells() (InvalidArgument otherwise).
  Match closest_cell_match(const Eigen::Vector2d& q) const;
  bool measures_cells() const { return field_ != nullptr; }

  /// How far `q` is from label `label`'s geometry: from the occupied cells for a grid, else from the
  /// nearest segment or point.
  double distance(int label, const Eigen::Vector2d& q) const;

  /// Directed residual: the coverage-quantile (at coverage 1 the max) over samples s of dist(T(s),
  /// geometry of s's label), stopping once it is beyond `give_up` (the returned value is then a lower
  /// bound above `give_up`, the same on every run). Samples excused by unknown cells are skipped; when
  /// more than half of them are, nothing confirms T and the residual is infinite. At coverage 1 on a
  /// vector map the maximum runs over whole segments instead of samples (see max_over_primitives).
  double directed_residual(const PlaneIsometry& t, double give_up) const;

  /// How T matches the map within `tolerance`, one pass over the samples in each direction.
  struct MatchReport {
    /// Of the samples not excused by unknown cells, the fraction within `tolerance`; the smaller over T
    /// and T⁻¹.
    double coverage{1};
    /// The fraction of samples excused by unknown cells (missing by more than `tolerance` where the map
    /// is unknown), the larger over T and T⁻¹ (0 without any).
    double unknown_share{0};
    /// The samples of the map that T or T⁻¹ sends farther (the parts without a counterpart).
    std::vector<Eigen::Vector2d> unmatched;
  };
  MatchReport match_report(const PlaneIsometry& t, double tolerance) const;

  /// Symmetric residual: the larger of the directed residuals of T and T⁻¹ — for an isometry this is the
  /// Hausdorff distance between T(M) and M with labels respected, up to half the sample spacing.
  double residual(const PlaneIsometry& t, double give_up) const;

  const LabelledGeometry& geometry() const { return geometry_; }

 private:
  struct Index;
  struct DistanceField;
  struct Nearest {
    Eigen::Vector2d point;
    std::size_t primitive;  ///< index into the label's Index::segments
  };
  /// With a `hint` (a nearby query's answer) the search starts from it instead of the k-d tree's guess.
  Nearest nearest(int label, const Eigen::Vector2d& q, const Nearest* hint = nullptr) const;
  /// A moved sample `q` at distance `d` from the map that misses by more than `tolerance` where the map
  /// is unknown.
  bool excused(const Eigen::Vector2d& q, double d, double tolerance) const;
  /// What one stretch of the work found: the largest distance (stopping beyond give_up) and the weight
  /// skipped on unknown cells.
  struct Partial {
    double worst{0};
    std::size_t skipped{0};
  };
  Partial max_over_samples(const PlaneIsometry& t, std::size_t begin, std::size_t end, double give_up) const;
  Partial max_over_primitives(const PlaneIsometry& t, std::size_t begin, std::size_t end, double give_up) const;
  double max_residual(const PlaneIsometry& t, double give_up) const;
  double quantile_residual(const PlaneIsometry& t, double give_up) const;

  const LabelledGeometry& geometry_;
  std::vector<std::unique_ptr<Index>> per_label_;
  std::optional<GridCells> unknown_;  ///< grown by one cell
  double tolerance_{0};
  std::unique_ptr<DistanceField> field_;
  double coverage_{1};
};

}  // namespace reorient::analysis
