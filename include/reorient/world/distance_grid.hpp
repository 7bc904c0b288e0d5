#pragma once
/// @file
/// DistanceGrid: a map's distance function sampled once on a regular grid, so that a sensor model asks
/// for the distance from a point to the nearest map feature with one memory read instead of a scan over
/// every feature (the likelihood field of Thrun, Burgard & Fox, Probabilistic Robotics §6.4).
///
/// The grid stores the squared distance at each cell's centre and answers a query with the value of the
/// cell that contains the point (nearest-sample lookup): for a 1-Lipschitz distance d the answer's
/// distance is within resolution/√2 of d. Points outside the grid take the value of the nearest border
/// cell, which is at least `margin` from every feature when the grid was built with the features inside
/// its inner box, so a sensor model whose factor has saturated at that distance sees no difference.
/// The grid is centred on the origin: the cell of −p is the mirror of the cell of p (off cell borders),
/// so a distance function symmetric under the half turn stays symmetric.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "reorient/error.hpp"

namespace reorient {

/// Parameters of a DistanceGrid built around a map.
template <class Scalar>
struct DistanceGridParams {
  /// Cell size [m].
  Scalar resolution{Scalar(0.02)};
  /// Extension of the grid beyond the map's box on every side [m].
  Scalar margin{Scalar(2)};

  /// Throws InvalidArgument naming the first parameter out of its domain.
  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(resolution) && resolution >= Scalar(0.001) && resolution <= Scalar(1),
                   "DistanceGridParams: resolution must be in [0.001, 1] m, got ", resolution);
    REORIENT_CHECK(isfinite(margin) && margin >= Scalar(0) && margin <= Scalar(100),
                   "DistanceGridParams: margin must be in [0, 100] m, got ", margin);
  }
};

/// Squared distances on a regular grid; a value type.
template <class Scalar>
class DistanceGrid {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;

  /// Samples `distance(p)` (a callable Vector2 → Scalar) on the box of half extents `half_extent` around
  /// the origin grown by params.margin. Throws InvalidArgument for bad parameters, a box that is not
  /// finite and positive, more than 2^26 cells, or a distance that is negative or not finite.
  template <class Distance>
  DistanceGrid(const Vector2& half_extent, const DistanceGridParams<Scalar>& params, Distance&& distance)
      : resolution_(params.resolution) {
    using std::isfinite;
    params.validate();
    REORIENT_CHECK(isfinite(half_extent.x()) && isfinite(half_extent.y()) && half_extent.x() > Scalar(0) &&
                       half_extent.y() > Scalar(0),
                   "DistanceGrid: the box's half extents must be finite and > 0, got (", half_extent.x(), ", ",
                   half_extent.y(), ")");
    const Vector2 h = half_extent + Vector2::Constant(params.margin);
    const double cols = std::ceil(double(2 * h.x() / resolution_)), rows = std::ceil(double(2 * h.y() / resolution_));
    REORIENT_CHECK(cols * rows <= double(1 << 26), "DistanceGrid: ", cols, " x ", rows,
                   " cells exceed 2^26; choose a coarser resolution or a smaller margin");
    cols_ = static_cast<std::size_t>(cols);
    rows_ = static_cast<std::size_t>(rows);
    // Centred on the origin, so that a cell's mirror image through the origin is a cell: a map symmetric
    // under the half turn (the SPL field) keeps a pose and its twin exactly equally likely.
    origin_ = Scalar(-0.5) * resolution_ * Vector2(Scalar(cols_), Scalar(rows_));
    inverse_resolution_ = Scalar(1) / resolution_;
    cells_.resize(cols_ * rows_);
    for (std::size_t r = 0; r < rows_; ++r) {
      for (std::size_t c = 0; c < cols_; ++c) {
        const Scalar d = distance(cell_centre(c, r));
        REORIENT_CHECK(isfinite(d) && d >= Scalar(0), "DistanceGrid: the distance at (", cell_centre(c, r).x(), ", ",
                       cell_centre(c, r).y(), ") is ", d, ", must be finite and >= 0");
        cells_[r * cols_ + c] = static_cast<float>(d * d);
      }
    }
  }

  Scalar resolution() const { return resolution_; }
  std::size_t cols() const { return cols_; }
  std::size_t rows() const { return rows_; }
  /// Lower-left corner of the grid.
  const Vector2& origin() const { return origin_; }

  Vector2 cell_centre(std::size_t c, std::size_t r) const {
    return origin_ + resolution_ * Vector2(Scalar(c) + Scalar(0.5), Scalar(r) + Scalar(0.5));
  }

  /// The squared distance of the cell containing p (of the nearest border cell outside the grid); p must
  /// be finite.
  Scalar squared_distance(Scalar x, Scalar y) const {
    return Scalar(cells_[index(x - origin_.x(), cols_) + cols_ * index(y - origin_.y(), rows_)]);
  }
  Scalar squared_distance(const Vector2& p) const { return squared_distance(p.x(), p.y()); }

 private:
  std::size_t index(Scalar offset, std::size_t count) const {
    const Scalar u = offset * inverse_resolution_;
    if (!(u > Scalar(0))) return 0;
    const Scalar last = Scalar(count - 1);
    return u < last ? static_cast<std::size_t>(u) : count - 1;
  }

  Scalar resolution_;
  Scalar inverse_resolution_{0};
  std::size_t cols_{0};
  std::size_t rows_{0};
  Vector2 origin_{Vector2::Zero()};
  std::vector<float> cells_;
};

}  // namespace reorient
