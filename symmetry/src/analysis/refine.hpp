#pragma once
// Least-squares refinement of a symmetry's centre and mirror-axis directions (Ceres), by a few rounds
// of closest-point matching between the transformed samples and the map.

#include <vector>

#include <Eigen/Core>

#include "analysis/nearest_geometry.hpp"

namespace reorient::analysis {

struct SymmetryEstimate {
  Eigen::Vector2d center;
  int order{1};                      ///< rotations by 2πm/n, m = 1 … n−1, share the centre
  std::vector<double> mirror_angles; ///< axes through the centre
};

/// Refines centre and axis angles; rotation angles stay exactly 2πm/n, as in any finite rotation group.
/// Correspondences farther than `match_radius` are ignored; a Huber loss of scale `tolerance` keeps a few
/// wrong matches from pulling the estimate.
///
/// LeastSquares matches an unbiased subset of samples (robust, fast). NearMinimax matches the worst samples
/// of every isometry under a high-power loss, approximating the minimisation of the largest residual —
/// which is what "symmetric within ε" asks for; used when least squares leaves a candidate just above ε.
enum class Objective { LeastSquares, NearMinimax };
/// What a moved sample is matched with: the nearest point of the map's segments and points, or — for a
/// grid measured by its cells (NearestGeometry::measures_cells) — the nearest occupied cell centre,
/// which only converges from within half a cell of the answer.
enum class Matches { Geometry, OccupiedCells };
SymmetryEstimate refine(const NearestGeometry& nearest, SymmetryEstimate estimate, double tolerance,
                        double match_radius, Objective objective = Objective::LeastSquares,
                        Matches matches = Matches::Geometry);

/// The isometries of an estimate: the rotations m = 1 … n−1, then the reflections.
std::vector<PlaneIsometry> isometries(const SymmetryEstimate& estimate);

}  // namespace reorient::analysis
