#pragma once
/// @file
/// ConfidenceCalibration: maps per-twin confidences c_m to probabilities p_m that the robot is really at
/// the twin g_m·P̂, so that a threshold on p_m means what it says ("flip at 0.9" flips when the twin is
/// right nine times in ten). The mapping is fitted offline on recorded streams whose ground truth says
/// which twin was right (reorient::calibration::fit_confidence_calibration, docs/calibration.md,
/// "Confidences that are probabilities"); on the robot it is applied to the fused evidence before the
/// controller (ReorientationControllerParams::confidence_calibration).
///
/// The mapping is temperature scaling over the twins' log-scores with a floor,
///
///     s_m = log(c_m + u + floor),   u = max(0, 1 − Σ_m' c_m') / n,
///     p_m = exp(s_m / T) / Σ_m' exp(s_m' / T)            i.e.  p_m ∝ (c_m + u + floor)^(1/T),
///
/// where u spreads the mass the evidence assigns to no twin evenly, as combine() reads it. T > 1 softens
/// over-confident evidence, T < 1 sharpens timid evidence; the floor caps how certain any reading can
/// become, so that a confidence of 0 for the true twin (a feature that was confidently wrong) costs a
/// bounded amount. The mapping has the same two parameters for every twin: the twin index m is only the
/// position of g_m relative to the current estimate, so a per-twin bias would learn the prior of the
/// recording scenario (e.g. wrong-side starts) instead of the reliability of the evidence.
///
/// Laws (tests/calibration/confidence_calibration_test.cpp): Σ_m p_m = 1; p_m ∈ (0, 1); the order of the
/// c_m is kept (c_a < c_b ⇒ p_a < p_b, monotone in each c_m); relabelling the twins relabels the p_m in
/// the same way; T = 1 with floor → 0 is the identity on normalised evidence. Unavailable evidence
/// passes unchanged (neutral). Header-only, std only, allocation-free once the output has held n values.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "reorient/error.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"

namespace reorient {

/// Parameters of ConfidenceCalibration; the field names are the YAML keys
/// (`controller.confidence_calibration.*`).
template <class Scalar>
struct ConfidenceCalibrationParams {
  /// —, > 0: T of p_m ∝ (c_m + u + floor)^(1/T). 1 keeps the evidence's sharpness.
  Scalar temperature{Scalar(1)};
  /// —, (0, 1000]: added to every confidence before the logarithm (see the file comment). With T = 1 it
  /// mixes the evidence with the uniform one at weight n·floor / (1 + n·floor): a feature that is broken
  /// (confidently wrong) in a share ε of the frames wants that weight near ε, so the floor must be free
  /// to exceed 1.
  Scalar floor{Scalar(0.01)};

  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(temperature) && temperature > Scalar(0),
                   "ConfidenceCalibrationParams: temperature must be finite and > 0, got ", temperature);
    REORIENT_CHECK(isfinite(floor) && floor > Scalar(0) && floor <= Scalar(1000),
                   "ConfidenceCalibrationParams: floor must be in (0, 1000], got ", floor);
  }
};

/// p_m of the file comment for raw confidences `c` (size n ≥ 1, each finite and ≥ 0), written into `p`
/// (resized to n). T is Scalar or an automatic-differentiation type (the fit differentiates through
/// this with Ceres' Jet); `temperature` and `floor` are taken as given (validated by the callers).
template <class T, class In, class Out>
void calibrated_probabilities(const In& c, const T& temperature, const T& floor, Out& p) {
  using std::exp;
  using std::log;
  using std::max;
  const std::size_t n = c.size();
  p.resize(n);
  if (n == 0) return;
  const T unassigned(unassigned_share(c));
  T top(-std::numeric_limits<double>::infinity());
  for (std::size_t m = 0; m < n; ++m) {
    p[m] = log(T(c[m]) + unassigned + floor) / temperature;
    if (top < p[m]) top = p[m];
  }
  T total(0);
  for (std::size_t m = 0; m < n; ++m) total += (p[m] = exp(p[m] - top));
  for (std::size_t m = 0; m < n; ++m) p[m] /= total;
}

/// The calibration as a value: calling it on evidence gives the calibrated evidence (file comment).
template <class Scalar>
class ConfidenceCalibration {
 public:
  using Params = ConfidenceCalibrationParams<Scalar>;

  /// Throws InvalidArgument for bad params.
  explicit ConfidenceCalibration(const Params& params = {}) : params_(params) { params_.validate(); }

  const Params& params() const { return params_; }

  /// `in` calibrated into `out` (which may not alias `in`); unavailable evidence is copied unchanged.
  /// Throws InvalidArgument for available evidence that SymmetryEvidence::validate() rejects.
  void apply(const SymmetryEvidence<Scalar>& in, SymmetryEvidence<Scalar>& out) const {
    out.available = in.available;
    out.landmark = in.landmark;
    if (!in.available) {
      out.confidence.assign(in.confidence.begin(), in.confidence.end());
      return;
    }
    in.validate();
    calibrated_probabilities(in.confidence, params_.temperature, params_.floor, out.confidence);
  }

  SymmetryEvidence<Scalar> operator()(const SymmetryEvidence<Scalar>& in) const {
    SymmetryEvidence<Scalar> out;
    apply(in, out);
    return out;
  }

 private:
  Params params_;
};

using ConfidenceCalibrationd = ConfidenceCalibration<double>;
using ConfidenceCalibrationf = ConfidenceCalibration<float>;

}  // namespace reorient
