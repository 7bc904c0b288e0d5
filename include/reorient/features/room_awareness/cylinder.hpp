#pragma once
/// @file
/// Cylinder: the virtual wall around the room on which the background is learned (thesis §3.4.1,
/// Fig. 3.7): `rows` × `columns` tiles on a cylinder of radius r about the map's rotation centre,
/// covering heights [z_min, z_max].
///
/// Tile t = row · columns + column; row 0 is the lowest. Column c spans polar angles
/// [θ₀ + c·w, θ₀ + (c+1)·w) about the centre, w = 2π/columns, θ₀ = `first_column_angle`. The rotation
/// g_m of an n-fold map (α_m = 2πm/n) maps column c onto column c + m·columns/n when n divides
/// `columns` — which is why the column count should be a multiple of the map's order (26 for the SPL
/// field, n = 2, as in the thesis; 24 or 30 for a hexagonal arena).
///
/// Wall offset: a real hall is seldom centred on the field. `wall_offset` = o moves the wall, not the
/// cylinder: the wall is the cylinder of radius r about c + o (c the symmetry centre), and the point of
/// the wall at polar angle θ and height z is where the ray from c with heading θ meets it,
///
///     c + s(θ)·u(θ),  u = (cos θ, sin θ),  s = u·o + √((u·o)² + r² − |o|²)   (|o| < r, so s > 0),
///
/// so tiles keep being addressed by polar angle about c and the rotation g_m still maps column c onto
/// column c + m·columns/n. This generalises the tile geometry of §3.4.1 (Fig. 3.7), which has o = 0; with
/// o = 0 every formula below is the thesis' one, bit for bit. The offset is what the cylinder calibration
/// estimates for an off-centre hall (docs/calibration.md, "The cylinder").

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Core>

#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"

namespace reorient {

template <class Scalar>
struct CylinderParams {
  Scalar radius{4};            ///< m (thesis §3.4.1: 4 m)
  int rows{2};                 ///< thesis: 2
  int columns{26};             ///< thesis: 26
  Scalar z_min{0.4};           ///< m, lower edge of row 0 (our choice: above the field, below most ceilings)
  Scalar z_max{1.6};           ///< m, upper edge of the top row
  Scalar first_column_angle{0};  ///< rad, polar angle of column 0's left edge
  Eigen::Matrix<Scalar, 2, 1> center{Eigen::Matrix<Scalar, 2, 1>::Zero()};  ///< the map's rotation centre
  /// m, the wall's centre relative to `center` (see the file comment); zero: the thesis' cylinder
  Eigen::Matrix<Scalar, 2, 1> wall_offset{Eigen::Matrix<Scalar, 2, 1>::Zero()};

  /// Throws InvalidArgument naming the first bad field.
  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(radius) && radius > 0, "CylinderParams: radius must be > 0 m, got ", radius);
    REORIENT_CHECK(rows >= 1 && rows <= 64, "CylinderParams: rows must be in [1, 64], got ", rows);
    REORIENT_CHECK(columns >= 3 && columns <= 1024, "CylinderParams: columns must be in [3, 1024], got ", columns);
    REORIENT_CHECK(isfinite(z_min) && isfinite(z_max) && z_max > z_min,
                   "CylinderParams: need z_min < z_max, got [", z_min, ", ", z_max, "]");
    REORIENT_CHECK(isfinite(first_column_angle), "CylinderParams: first_column_angle must be finite");
    REORIENT_CHECK(center.allFinite(), "CylinderParams: center must be finite");
    REORIENT_CHECK(wall_offset.allFinite() && wall_offset.norm() < radius,
                   "CylinderParams: wall_offset must be finite and shorter than the radius (", radius,
                   " m) so that the symmetry centre stays inside the wall, got (", wall_offset.x(), ", ",
                   wall_offset.y(), ")");
  }
};

template <class Scalar>
class Cylinder {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

  explicit Cylinder(const CylinderParams<Scalar>& params = {}) : p_(params) { p_.validate(); }

  const CylinderParams<Scalar>& params() const { return p_; }
  int rows() const { return p_.rows; }
  int columns() const { return p_.columns; }
  int tiles() const { return p_.rows * p_.columns; }
  Scalar radius() const { return p_.radius; }
  const Vector2& center() const { return p_.center; }
  /// Whether the wall is offset from the symmetry centre (CylinderParams::wall_offset non-zero).
  bool has_wall_offset() const { return !(p_.wall_offset.array() == Scalar(0)).all(); }
  /// The centre of the wall: center() + wall_offset, exactly center() without an offset.
  Vector2 wall_center() const { return has_wall_offset() ? Vector2(p_.center + p_.wall_offset) : p_.center; }
  Scalar column_width() const { return Scalar(2) * pi_v<Scalar> / Scalar(p_.columns); }
  Scalar row_height() const { return (p_.z_max - p_.z_min) / Scalar(p_.rows); }

  int tile(int row, int column) const { return row * p_.columns + wrap_column(column); }
  int row_of(int tile) const { return tile / p_.columns; }
  int column_of(int tile) const { return tile % p_.columns; }
  /// Columns wrap around the cylinder (thesis §3.5.2 notes that eq. 3.23 must take them modulo).
  int wrap_column(int column) const { return ((column % p_.columns) + p_.columns) % p_.columns; }

  /// Polar angle (about the centre) of a column's middle.
  Scalar column_angle(int column) const {
    return wrap_angle(p_.first_column_angle + (Scalar(wrap_column(column)) + Scalar(0.5)) * column_width());
  }
  /// The column containing polar angle θ.
  int column_at(Scalar theta) const {
    using std::floor;
    const Scalar u = wrap_angle_positive(theta - p_.first_column_angle) / column_width();
    return wrap_column(static_cast<int>(floor(u)));
  }
  /// The row containing height z, or −1 outside [z_min, z_max).
  int row_at(Scalar z) const {
    using std::floor;
    if (!(z >= p_.z_min && z < p_.z_max)) return -1;
    return std::min(p_.rows - 1, static_cast<int>(floor((z - p_.z_min) / row_height())));
  }
  /// The tile containing a point on the wall given by polar angle and height, or −1 off the band.
  int tile_at(Scalar theta, Scalar z) const {
    const int r = row_at(z);
    return r < 0 ? -1 : tile(r, column_at(theta));
  }

  /// World point on the wall at polar angle θ (about the centre) and height z: thesis eq. 3.7 without a
  /// wall offset, the ray from the centre to the offset wall with one (file comment).
  Vector3 point(Scalar theta, Scalar z) const {
    using std::cos;
    using std::sin;
    using std::sqrt;
    if (!has_wall_offset())
      return Vector3(p_.center.x() + p_.radius * cos(theta), p_.center.y() + p_.radius * sin(theta), z);
    const Scalar c = cos(theta), s = sin(theta);
    const Scalar b = c * p_.wall_offset.x() + s * p_.wall_offset.y();
    const Scalar d = b + sqrt(b * b + p_.radius * p_.radius - p_.wall_offset.squaredNorm());
    return Vector3(p_.center.x() + d * c, p_.center.y() + d * s, z);
  }
  /// m, horizontal distance from the centre to the wall at polar angle θ (the radius without an offset).
  Scalar distance_to_wall(Scalar theta) const {
    const Vector3 q = point(theta, Scalar(0));
    return has_wall_offset() ? (q.template head<2>() - p_.center).norm() : p_.radius;
  }
  /// Centre of a tile on the wall.
  Vector3 tile_center(int tile) const {
    return point(column_angle(column_of(tile)), p_.z_min + (Scalar(row_of(tile)) + Scalar(0.5)) * row_height());
  }
  /// The four corners of a tile in order of increasing polar angle, then height: (a0, z0), (a1, z0), (a1, z1),
  /// (a0, z1) — counter-clockwise seen from outside the cylinder (from inside, the angle grows to the left).
  std::array<Vector3, 4> tile_corners(int tile) const {
    const Scalar a0 = p_.first_column_angle + Scalar(column_of(tile)) * column_width(), a1 = a0 + column_width();
    const Scalar z0 = p_.z_min + Scalar(row_of(tile)) * row_height(), z1 = z0 + row_height();
    return {point(a0, z0), point(a1, z0), point(a1, z1), point(a0, z1)};
  }

  /// The column that column c becomes under the rotation by 2πm/n; requires n | columns.
  int rotate_column(int column, int m, int n) const {
    REORIENT_CHECK(n >= 1 && p_.columns % n == 0, "Cylinder: ", p_.columns,
                   " columns cannot follow a ", n, "-fold rotation; choose a multiple of ", n);
    return wrap_column(column + m * (p_.columns / n));
  }
  int rotate_tile(int tile, int m, int n) const { return this->tile(row_of(tile), rotate_column(column_of(tile), m, n)); }

 private:
  CylinderParams<Scalar> p_;
};

using Cylinderd = Cylinder<double>;
using Cylinderf = Cylinder<float>;

}  // namespace reorient
