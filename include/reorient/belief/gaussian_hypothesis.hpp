#pragma once
/// @file
/// GaussianHypothesis: one mode of a multi-hypothesis Kalman belief (mean pose, 3×3 covariance over
/// (x, y, θ), weight), usable with every reorientation command.
///
/// A twin rotation g_m maps (x, y, θ) ↦ (R(α_m)(p − c) + c, θ + α_m); its Jacobian is J = diag(R(α_m), 1),
/// so the covariance becomes J Σ Jᵀ: the uncertainty ellipse turns with the mean, and its size and the
/// position–heading correlations are kept.

#include <Eigen/Core>

#include "reorient/belief/particle_traits.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace reorient {

template <class ScalarT>
struct GaussianHypothesis {
  Pose2<ScalarT> mean;
  Eigen::Matrix<ScalarT, 3, 3> covariance{Eigen::Matrix<ScalarT, 3, 3>::Identity()};
  ScalarT weight{1};
};

using GaussianHypothesisd = GaussianHypothesis<double>;
using GaussianHypothesisf = GaussianHypothesis<float>;

template <class ScalarT>
struct ParticleTraits<GaussianHypothesis<ScalarT>> {
  using Scalar = ScalarT;
  using H = GaussianHypothesis<Scalar>;
  static const Pose2<Scalar>& pose(const H& h) { return h.mean; }
  static void set_pose(H& h, const Pose2<Scalar>& p) { h.mean = p; }
  static Scalar weight(const H& h) { return h.weight; }
  static void set_weight(H& h, Scalar w) { h.weight = w; }
  static void apply_twin(H& h, const SymmetryGroup<Scalar>& g, int m) {
    Eigen::Matrix<Scalar, 3, 3> j = Eigen::Matrix<Scalar, 3, 3>::Identity();
    j.template block<2, 2>(0, 0) = g.rotation(m);
    h.mean = g.apply(m, h.mean);
    h.covariance = j * h.covariance * j.transpose();
  }
};

}  // namespace reorient
