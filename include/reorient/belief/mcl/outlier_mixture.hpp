#pragma once
/// @file
/// OutlierMixture: the robust factor of one percept in a sensor model, the log of a mixture of an
/// unnormalised Gaussian in the percept's residual with a uniform outlier floor ε.
///
/// Without the floor one false positive can drive every particle's weight to zero; with it a percept that
/// no landmark explains costs a bounded factor ε. The Gaussian part is left unnormalised (peak 1) so that
/// ε is dimensionless and the same for every kind of percept. For the squared normalised residual m² ≥ 0
/// (∞ when the map has nothing that could explain the percept):
///
///     f(m²) = ε + (1 − ε) · exp(−½ m²),   log f = log ε + log1p((1/ε − 1) · exp(−½ m²))
///
/// the second form staying accurate when the Gaussian part is negligible. Laws: log ε ≤ log f(m²) ≤ 0,
/// log f(0) = 0, log f(∞) = log ε, and log f is non-increasing in m². SplSensorModel and
/// LandmarkSensorModel sum it over a frame's percepts.

#include <cmath>
#include <cstddef>
#include <vector>

#include "reorient/error.hpp"

namespace reorient {

/// log(ε + (1 − ε) exp(−½ m²)) for a fixed outlier probability ε ∈ (0, 1]; a value type.
template <class Scalar>
class OutlierMixture {
 public:
  /// Throws InvalidArgument unless 0 < outlier_probability ≤ 1.
  explicit OutlierMixture(Scalar outlier_probability) : eps_(outlier_probability) {
    REORIENT_CHECK(outlier_probability > Scalar(0) && outlier_probability <= Scalar(1),
                   "OutlierMixture: outlier_probability must be in (0, 1], got ", outlier_probability);
    using std::log;
    log_eps_ = log(eps_);
  }

  /// ε, the weight of the uniform floor.
  Scalar outlier_probability() const { return eps_; }

  /// log ε, the factor of a percept nothing explains and the lower bound of every factor.
  Scalar log_floor() const { return log_eps_; }

  /// log f(m²) for a squared normalised residual m² ≥ 0; log ε for a non-finite m².
  Scalar operator()(Scalar m2) const {
    using std::exp;
    using std::isfinite;
    using std::log1p;
    if (!isfinite(m2)) return log_eps_;
    return log_eps_ + log1p((Scalar(1) / eps_ - Scalar(1)) * exp(Scalar(-0.5) * m2));
  }

 private:
  Scalar eps_;
  Scalar log_eps_{0};
};

/// OutlierMixture tabulated on m² ∈ [0, m²_max] and interpolated linearly, for sensor models that evaluate
/// it for every particle and percept: m²_max is where the Gaussian part has fallen below 10⁻⁹ of the
/// floor's complement, log f(m²) = log ε beyond it. The interpolation error is below 10⁻⁵ for 4096
/// entries (log f has a second derivative in m² of at most 1/4).
template <class Scalar>
class OutlierMixtureTable {
 public:
  explicit OutlierMixtureTable(Scalar outlier_probability, std::size_t entries = 4096)
      : exact_(outlier_probability) {
    using std::log;
    REORIENT_CHECK(entries >= 2 && entries <= (std::size_t(1) << 20),
                   "OutlierMixtureTable: entries must be in [2, 2^20], got ", entries);
    const Scalar eps = outlier_probability;
    max_m2_ = eps < Scalar(1) ? Scalar(2) * log((Scalar(1) / eps - Scalar(1)) * Scalar(1e9)) : Scalar(1);
    if (max_m2_ < Scalar(1)) max_m2_ = Scalar(1);
    scale_ = Scalar(entries - 1) / max_m2_;
    values_.resize(entries);
    for (std::size_t k = 0; k < entries; ++k) values_[k] = exact_(Scalar(k) / scale_);
  }

  Scalar log_floor() const { return exact_.log_floor(); }
  Scalar max_m2() const { return max_m2_; }

  /// log f(m²) ± 10⁻⁵ for m² ≥ 0; log ε beyond m²_max and for a non-finite m².
  Scalar operator()(Scalar m2) const {
    const Scalar u = m2 * scale_;
    if (!(u < Scalar(values_.size() - 1))) return exact_.log_floor();
    if (!(u > Scalar(0))) return values_[0];
    const auto k = static_cast<std::size_t>(u);
    const Scalar t = u - Scalar(k);
    return values_[k] + t * (values_[k + 1] - values_[k]);
  }

 private:
  OutlierMixture<Scalar> exact_;
  Scalar max_m2_{1};
  Scalar scale_{1};
  std::vector<Scalar> values_;
};

using OutlierMixtured = OutlierMixture<double>;
using OutlierMixturef = OutlierMixture<float>;

}  // namespace reorient
