#pragma once
/// @file
/// How far a percept's ground point moves when the robot is tilted from where its kinematics put it.
///
/// A vision module reports a ground point where its camera model projects the pixel's ray onto the
/// floor. Each frame the real robot is tilted from that model by a small rotation δ = (δ_roll, δ_pitch)
/// about its x and y axes through the ground point below it — the walking torso's sway that the joint
/// angles do not show — and every percept of the frame moves with it. For a camera at height h above the
/// robot's origin and a ground point p = (x, y), the point seen through the tilted robot lies, to first
/// order, at p + J δ with
///
///     J = [  x y / h     −x² / h  ]
///         [  y² / h      −x y / h ]      (columns: roll, pitch),
///
/// so a point straight ahead at range d moves along its ray by d²/h · δ_pitch: errors grow with the
/// square of the range, not linearly. With independent zero-mean tilts of σ_roll and σ_pitch the point's
/// covariance is Σ = J diag(σ_roll², σ_pitch²) Jᵀ. B-Human's self-locator models its measurements the
/// same way, from the torso's rotation deviation (docs/localization.md, "Camera deviation").

#include <cmath>

#include <Eigen/Core>

#include "reorient/error.hpp"

namespace reorient {

/// The camera's tilt per frame that the percepts do not know of.
template <class Scalar>
struct CameraDeviationParams {
  static constexpr int kMaxPitchNodes = 41;

  /// rad, > 0: σ of the tilt about the robot's y axis (forward/back) and x axis (sideways). The defaults
  /// are B-Human's walking robotRotationDeviation {x = 0.02, y = 0.06} rad (selfLocator.cfg).
  Scalar pitch_sigma{Scalar(0.06)};
  Scalar roll_sigma{Scalar(0.02)};
  /// m, > 0: the camera's height above the ground (a NAO's upper camera, about 0.5 m).
  Scalar camera_height{Scalar(0.5)};
  /// Odd, 1 … 41. Every percept of a frame shares the frame's tilt, so the tilt is not noise per percept:
  /// with 3 or more the pitch is integrated out of the frame's likelihood over this many nodes in ±3σ
  /// (pitch_quadrature) — the frame weighed as seen through a camera pitched by each node, the results
  /// summed with the nodes' weights — and only the roll's covariance is added per percept; with 1 both
  /// are added per percept (one evaluation per particle instead of `pitch_nodes`).
  int pitch_nodes{13};

  /// Throws InvalidArgument naming the first parameter out of its domain.
  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(pitch_sigma) && pitch_sigma > Scalar(0) && pitch_sigma < Scalar(0.5),
                   "CameraDeviationParams: pitch_sigma must be in (0, 0.5) rad, got ", pitch_sigma);
    REORIENT_CHECK(isfinite(roll_sigma) && roll_sigma > Scalar(0) && roll_sigma < Scalar(0.5),
                   "CameraDeviationParams: roll_sigma must be in (0, 0.5) rad, got ", roll_sigma);
    REORIENT_CHECK(isfinite(camera_height) && camera_height > Scalar(0.05) && camera_height < Scalar(5),
                   "CameraDeviationParams: camera_height must be in (0.05, 5) m, got ", camera_height);
    REORIENT_CHECK(pitch_nodes >= 1 && pitch_nodes <= kMaxPitchNodes && pitch_nodes % 2 == 1,
                   "CameraDeviationParams: pitch_nodes must be odd and in [1, ", kMaxPitchNodes, "], got ", pitch_nodes);
  }
};

/// Σ of the ground point `p` (robot frame, m) under independent tilts of σ `roll_sigma` and `pitch_sigma`
/// (rad) of a camera `h` m above the ground (file comment), m².
template <class Scalar>
Eigen::Matrix<Scalar, 2, 2> camera_deviation_covariance(const Eigen::Matrix<Scalar, 2, 1>& p, Scalar roll_sigma,
                                                        Scalar pitch_sigma, Scalar h) {
  const Scalar x = p.x(), y = p.y();
  Eigen::Matrix<Scalar, 2, 2> j;
  j << x * y / h, -x * x / h, y * y / h, -x * y / h;
  const Eigen::Matrix<Scalar, 2, 1> s(roll_sigma * roll_sigma, pitch_sigma * pitch_sigma);
  return j * s.asDiagonal() * j.transpose();
}

/// Where the ground point `p` (robot frame) is reported when the robot, its camera `h` m above the
/// origin, is turned by `delta` (rad) about the y axis through the ground point below it: the camera and
/// the ray it casts to p turn together, and the turned ray meets the ground there. A ray turned above the
/// horizon meets it nowhere; the point is then put `far` m out along its bearing, where nothing on a
/// field explains it. Turning by −delta undoes a turn by delta.
template <class Scalar>
Eigen::Matrix<Scalar, 2, 1> pitched_ground_point(const Eigen::Matrix<Scalar, 2, 1>& p, Scalar delta, Scalar h,
                                                 Scalar far = Scalar(100)) {
  using std::cos;
  using std::sin;
  const Scalar c = cos(delta), s = sin(delta);
  // R_y(−delta) applied to the camera centre (0, 0, h) and to the ray (x, y, −h): x and z.
  const Scalar cx = -h * s, cz = h * c;
  const Scalar rx = p.x() * c + h * s, rz = p.x() * s - h * c;
  const Scalar range = p.norm();
  if (!(rz < Scalar(-1e-6) * (range + h))) {
    if (!(range > Scalar(0))) return Eigen::Matrix<Scalar, 2, 1>(far, Scalar(0));
    return p * (far / range);
  }
  const Scalar t = cz / -rz;
  return Eigen::Matrix<Scalar, 2, 1>(cx + t * rx, t * p.y());
}

/// The nodes x_k (in σ) and weights w_k, Σ w_k = 1, of the integral of f against N(0, 1) over `n` (odd)
/// evenly spaced nodes in ±3σ, each weighted by the normal density there: f(x) = f(0) for n = 1. Even
/// spacing, not Gauss–Hermite: a frame's likelihood as a function of the camera's pitch is a peak a few
/// hundredths of a radian wide (far points move by metres per tenth of a radian), and only nodes closer
/// than its width find it, wherever it lies.
template <class Scalar>
void pitch_quadrature(int n, Scalar* nodes, Scalar* weights) {
  using std::exp;
  REORIENT_CHECK(n >= 1 && n % 2 == 1, "pitch_quadrature: n must be odd and >= 1, got ", n);
  if (n == 1) {
    nodes[0] = Scalar(0), weights[0] = Scalar(1);
    return;
  }
  Scalar sum = 0;
  for (int k = 0; k < n; ++k) {
    nodes[k] = Scalar(-3) + Scalar(6) * Scalar(k) / Scalar(n - 1);
    weights[k] = exp(Scalar(-0.5) * nodes[k] * nodes[k]);
    sum += weights[k];
  }
  for (int k = 0; k < n; ++k) weights[k] /= sum;
}

}  // namespace reorient
