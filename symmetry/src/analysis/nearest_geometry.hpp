#pragma once
// Exact nearest-geometry queries per label (one CGAL AABB tree over segments and points), and the
// Hausdorff-type residual of a candidate isometry built on them.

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
  /// With `unknown` (a grid's never-observed cells), a sample whose image lands on an unknown cell, or
  /// within `margin` metres of one, neither confirms nor refutes the isometry: the residuals skip it.
  /// `coverage` F ∈ (0, 1]: the residuals are the F-quantile of the samples' distances instead of their
  /// maximum (F = 1: the Hausdorff residual), so that a symmetry may leave a fraction 1 − F unmatched.
  explicit NearestGeometry(const LabelledGeometry& geometry, const UnknownCells* unknown = nullptr,
                           double margin = 0, double coverage = 1);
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

  /// Directed residual: the coverage-quantile (at coverage 1 the max) over samples s of dist(T(s),
  /// geometry of s's label), stopping once it is beyond `give_up` (the returned value is then a lower
  /// bound above `give_up`). Samples
  /// sent onto unknown cells are skipped; when more than half of them are, nothing confirms T and the
  /// residual is infinite.
  double directed_residual(const PlaneIsometry& t, double give_up) const;

  /// How T matches the map within `tolerance`, one pass over the samples in each direction.
  struct MatchReport {
    /// Of the samples not sent onto unknown cells, the fraction within `tolerance`; the smaller over T
    /// and T⁻¹.
    double coverage{1};
    /// The fraction of samples sent onto unknown cells, the larger over T and T⁻¹ (0 without any).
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
  bool on_unknown(const Eigen::Vector2d& q) const;

  const LabelledGeometry& geometry_;
  std::vector<std::unique_ptr<Index>> per_label_;
  std::optional<UnknownCells> unknown_;  ///< grown by the margin
  double coverage_{1};
};

}  // namespace reorient::analysis
