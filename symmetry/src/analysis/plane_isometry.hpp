#pragma once
// An isometry of the plane x ↦ A x + b (rotation or reflection), the candidate symmetries of a map.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace reorient::analysis {

struct PlaneIsometry {
  Eigen::Matrix2d linear{Eigen::Matrix2d::Identity()};
  Eigen::Vector2d offset{Eigen::Vector2d::Zero()};

  Eigen::Vector2d operator()(const Eigen::Vector2d& p) const { return linear * p + offset; }

  PlaneIsometry inverse() const {
    const Eigen::Matrix2d inv = linear.transpose();
    return {inv, -(inv * offset)};
  }

  /// Its own inverse (a reflection or a half turn): then T⁻¹ need not be checked apart from T.
  bool involution() const { return (linear * linear - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff() < 1e-12; }

  /// Rotation by `angle` about `center`.
  static PlaneIsometry rotation(const Eigen::Vector2d& center, double angle) {
    const Eigen::Matrix2d r = Eigen::Rotation2Dd(angle).toRotationMatrix();
    return {r, center - r * center};
  }

  /// Reflection across the line through `point` with direction `angle`.
  static PlaneIsometry reflection(const Eigen::Vector2d& point, double angle) {
    Eigen::Matrix2d s;
    s << std::cos(2 * angle), std::sin(2 * angle), std::sin(2 * angle), -std::cos(2 * angle);
    return {s, point - s * point};
  }
};

}  // namespace reorient::analysis
