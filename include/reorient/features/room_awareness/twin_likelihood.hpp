#pragma once
/// @file
/// TwinLikelihood: evidence that knows what it has not seen — an addition to the thesis' view
/// confidences (§3.6.1), a component of RoomAwareness (RoomAwarenessParams::components; absent = the
/// thesis, which has no such evidence).
///
/// The view confidences say which twin's expected view point the view filter's belief is nearest to.
/// They cannot say "none of them": a view of a wall never trained, an occluded view or a view under
/// changed light still leaves the particles somewhere, most often where the estimate put them, and the
/// estimate is confirmed. This component asks instead, per twin m, whether the perception is explained
/// by what the model learnt at the tiles twin m expects, *better than by a background hypothesis*
/// ("some other part of this hall, or something not in the model at all"). docs/room-awareness.md
/// ("Evidence that knows what it has not seen") derives it; in short, per frame:
///
///  * noise model: a perceived histogram h of model tile t is μ_t + ε, ε ~ N(0, diag(σ²_t + s²)), with μ_t,
///    σ²_t the tile's learnt mean and per-bin variance (eq. 3.16–3.17) and s = `noise` the floor a tile
///    seen a few times under steady light needs; only tiles seen at least `min_count` times predict;
///  * background: p_∅(h) = (1 − ε) · mean over the trained tiles j of N(h; μ_j, σ²_j + s²)
///                          + ε · N(h; 1/14, `outlier_sigma`²), ε = `outlier`;
///  * per perceived tile k at estimate tile t_k and twin m, with t_m = rotate_tile(t_k, m):
///        λ_m,k = max(−clip, log N(h_k; μ_{t_m}, σ²_{t_m} + s²) − log p_∅(h_k))   if t_m is trained,
///        λ_m,k = 0 (no information: an untrained tile is as likely to show h as any tile)    otherwise;
///    λ ≤ log(trained tiles / (1 − ε)), positive only where h matches t_m better than the hall at large;
///  * per frame Λ_m = Σ_k λ_m,k, and Ā_m its exponential average over `average_cycles` frames.
///
/// State and evidence (state()):
///  * confirmed(m): Ā_m ≥ `confirm` and Ā_m − Ā_m' ≥ `confirm` for every other twin m';
///  * ambiguous: some twin reaches `confirm` but another is within `confirm` of it (the hall looks
///    alike from these twins where the camera looks): contrast() = Ā_(1) − Ā_(2);
///  * unknown: no twin reaches `confirm` — nothing the camera sees is explained by a trained tile under
///    any twin better than by the background. The evidence is then unavailable: never support for the
///    estimate, never for a twin.
/// Available (confirmed or ambiguous), c_m = exp((Ā_m − max Ā) / T) / Σ, T = `temperature`.
///
/// Two optional parts make commands need positive confirmation:
///  * `gate`: the view confidences' evidence is available only while a twin is confirmed;
///  * `pause_training`: training is refused while the estimate is contradicted, Ā_0 ≤ −`below` — its
///    trained expectations explain the view worse than the background (kidnapped, changed light), so
///    the wrong background is never learnt. Fresh tiles under a silent estimate still train.
///
/// Indexing follows the estimate: relabel(k) re-indexes Ā; reset() (after a command) zeroes it.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "reorient/enum_names.hpp"
#include "reorient/error.hpp"
#include "reorient/features/room_awareness/background_model.hpp"
#include "reorient/features/room_awareness/colour_histogram.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/distances.hpp"
#include "reorient/features/room_awareness/room_awareness_component.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"
#include "reorient/geometry/angle.hpp"

namespace reorient {

/// What the perception says about the twins (file comment).
enum class TwinVerdict { unknown, ambiguous, confirmed };
template <>
struct EnumNames<TwinVerdict> {
  static constexpr std::array<std::pair<const char*, TwinVerdict>, 3> values{{
      {"unknown", TwinVerdict::unknown},
      {"ambiguous", TwinVerdict::ambiguous},
      {"confirmed", TwinVerdict::confirmed},
  }};
};

/// The gate has no parameters: present, the view confidences need a confirmed twin.
template <class Scalar>
struct TwinLikelihoodGateParams {
  void validate() const {}
  bool operator==(const TwinLikelihoodGateParams&) const { return true; }
};

template <class Scalar>
struct TwinLikelihoodPauseParams {
  /// nats, ≥ 0: training is refused while Ā_0 ≤ −below.
  Scalar below{1};
  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(below) && below >= Scalar(0),
                   "TwinLikelihoodParams: pause_training.below must be finite and >= 0 nats, got ", below);
  }
  bool operator==(const TwinLikelihoodPauseParams& o) const { return below == o.below; }
};

template <class Scalar>
class TwinLikelihood;

template <class Scalar>
struct TwinLikelihoodParams {
  using Component = TwinLikelihood<Scalar>;
  /// histogram fraction per bin, > 0: s, the noise floor added to a tile's learnt standard deviation.
  Scalar noise{0.05};
  int min_count{5};  ///< sightings before a model tile predicts, in [1, model_window]
  /// — [0, 1): weight ε of the broad component of the background (content not in the model).
  Scalar outlier{0.05};
  Scalar outlier_sigma{0.3};  ///< histogram fraction per bin, > 0: σ of the broad component
  Scalar clip{5};             ///< nats, > 0: the most one tile can count against a twin
  Scalar confirm{8};          ///< nats, > 0: Ā a twin needs, and its lead over every other twin
  Scalar temperature{4};      ///< nats, > 0: T of c_m
  int average_cycles{10};     ///< frames, ≥ 1: the window of Ā's exponential average
  std::optional<TwinLikelihoodGateParams<Scalar>> gate;
  std::optional<TwinLikelihoodPauseParams<Scalar>> pause_training;

  void validate() const {
    using std::isfinite;
    const auto positive = [](const char* name, Scalar v) {
      REORIENT_CHECK(isfinite(v) && v > Scalar(0), "TwinLikelihoodParams: ", name, " must be finite and > 0, got ", v);
    };
    positive("noise", noise);
    positive("outlier_sigma", outlier_sigma);
    positive("clip", clip);
    positive("confirm", confirm);
    positive("temperature", temperature);
    REORIENT_CHECK(min_count >= 1, "TwinLikelihoodParams: min_count must be >= 1, got ", min_count);
    REORIENT_CHECK(isfinite(outlier) && outlier >= Scalar(0) && outlier < Scalar(1),
                   "TwinLikelihoodParams: outlier must be in [0, 1), got ", outlier);
    REORIENT_CHECK(average_cycles >= 1 && average_cycles <= 100000,
                   "TwinLikelihoodParams: average_cycles must be in [1, 100000], got ", average_cycles);
    if (gate) gate->validate();
    if (pause_training) pause_training->validate();
  }
  bool operator==(const TwinLikelihoodParams& o) const {
    return noise == o.noise && min_count == o.min_count && outlier == o.outlier && outlier_sigma == o.outlier_sigma &&
           clip == o.clip && confirm == o.confirm && temperature == o.temperature &&
           average_cycles == o.average_cycles && gate == o.gate && pause_training == o.pause_training;
  }
};

/// Λ_m of one frame for m = 0 … n−1 into `out` (file comment), and in `informative[m]` the number of
/// perceived tiles whose twin-m tile is trained. Free so that tests and tools can score a frame alone.
template <class Scalar>
void twin_log_likelihood_ratios(const Cylinder<Scalar>& cylinder, const BackgroundModel<Scalar>& model,
                                const PerceivedTiles<Scalar>& perceived, int n, const TwinLikelihoodParams<Scalar>& p,
                                std::vector<Scalar>& out, std::vector<int>& informative);

template <class Scalar>
class TwinLikelihood : public ComponentBase<TwinLikelihood<Scalar>, Scalar> {
 public:
  TwinLikelihood(const TwinLikelihoodParams<Scalar>& params, int order) : params_(params), order_(order), evidence_(order) {
    params_.validate();
    REORIENT_CHECK(order >= 1, "TwinLikelihood: order n must be >= 1, got ", order);
    mean_.assign(static_cast<std::size_t>(order), Scalar(0));
  }
  TwinLikelihood(const TwinLikelihoodParams<Scalar>& params, const RoomAwarenessContext<Scalar>& c)
      : TwinLikelihood(params, c.group.order()) {}

  void observe(const Cylinder<Scalar>& cylinder, const BackgroundModel<Scalar>& model,
               const PerceivedTiles<Scalar>& perceived) override {
    twin_log_likelihood_ratios(cylinder, model, perceived, order_, params_, frame_, informative_);
    const Scalar a = Scalar(1) / Scalar(params_.average_cycles);
    for (std::size_t m = 0; m < mean_.size(); ++m) mean_[m] += a * (frame_[m] - mean_[m]);
    judge();
  }

  bool evidence_open() const override { return !params_.gate || verdict_ == TwinVerdict::confirmed; }
  const SymmetryEvidence<Scalar>* own_evidence() const override { return &evidence_; }

  bool refuses(const BackgroundModel<Scalar>&, int, const ColourHistogram<Scalar>&) const override {
    return params_.pause_training && contradicted();
  }

  void reset() override {
    std::fill(mean_.begin(), mean_.end(), Scalar(0));
    judge();
  }

  void relabel(int k) override {
    // new[m] = old[(m + k) mod n]
    std::rotate(mean_.begin(), mean_.begin() + ((k % order_) + order_) % order_, mean_.end());
    judge();
  }

  TwinVerdict verdict() const { return verdict_; }
  /// The confirmed twin (verdict confirmed), else the most likely one.
  int best() const { return best_; }
  /// Ā_(1) − Ā_(2), nats (+∞ for n = 1).
  Scalar contrast() const { return contrast_; }
  /// Ā_m, nats.
  const std::vector<Scalar>& mean_log_ratios() const { return mean_; }
  /// Λ_m of the last frame and the informative tile counts.
  const std::vector<Scalar>& frame_log_ratios() const { return frame_; }
  const std::vector<int>& informative() const { return informative_; }
  /// Whether the estimate is contradicted (Ā_0 ≤ −pause_training.below; false without that part).
  bool contradicted() const { return params_.pause_training && mean_[0] <= -params_.pause_training->below; }
  const SymmetryEvidence<Scalar>& evidence() const { return evidence_; }
  const TwinLikelihoodParams<Scalar>& params() const { return params_; }

 private:
  void judge() {
    using std::exp;
    best_ = 0;
    for (int m = 1; m < order_; ++m)
      if (mean_[static_cast<std::size_t>(m)] > mean_[static_cast<std::size_t>(best_)]) best_ = m;
    const Scalar top = mean_[static_cast<std::size_t>(best_)];
    Scalar second = -std::numeric_limits<Scalar>::infinity();
    for (int m = 0; m < order_; ++m)
      if (m != best_) second = std::max(second, mean_[static_cast<std::size_t>(m)]);
    contrast_ = top - second;
    if (top < params_.confirm) verdict_ = TwinVerdict::unknown;
    else if (contrast_ < params_.confirm) verdict_ = TwinVerdict::ambiguous;
    else verdict_ = TwinVerdict::confirmed;
    if (verdict_ == TwinVerdict::unknown) {
      evidence_.set_neutral(order_);
      return;
    }
    Scalar sum(0);
    for (int m = 0; m < order_; ++m)
      sum += evidence_.confidence[static_cast<std::size_t>(m)] =
          exp((mean_[static_cast<std::size_t>(m)] - top) / params_.temperature);
    for (auto& c : evidence_.confidence) c /= sum;
    evidence_.available = true;
  }

  TwinLikelihoodParams<Scalar> params_;
  int order_;
  std::vector<Scalar> mean_, frame_;
  std::vector<int> informative_;
  TwinVerdict verdict_{TwinVerdict::unknown};
  int best_{0};
  Scalar contrast_{0};
  SymmetryEvidence<Scalar> evidence_;
};

template <class Scalar>
void twin_log_likelihood_ratios(const Cylinder<Scalar>& cylinder, const BackgroundModel<Scalar>& model,
                                const PerceivedTiles<Scalar>& perceived, int n, const TwinLikelihoodParams<Scalar>& p,
                                std::vector<Scalar>& out, std::vector<int>& informative) {
  using std::exp;
  using std::log;
  REORIENT_CHECK(n >= 1, "twin_log_likelihood_ratios: order n must be >= 1, got ", n);
  check_model(cylinder, model);
  out.assign(static_cast<std::size_t>(n), Scalar(0));
  informative.assign(static_cast<std::size_t>(n), 0);
  const Scalar s2 = p.noise * p.noise;
  const Scalar log2pi = log(Scalar(2) * pi_v<Scalar>);
  // log N(h; μ_t, σ²_t + s²), diagonal.
  const auto log_density = [&](int t, const ColourHistogram<Scalar>& h) {
    Scalar q(0), logdet(0);
    const auto& mu = model.mean(t);
    const auto& var = model.variance(t);
    for (int b = 0; b < kColourBins; ++b) {
      const Scalar v = var[b] + s2;
      const Scalar d = h[b] - mu[b];
      q += d * d / v;
      logdet += log(v);
    }
    return Scalar(-0.5) * (q + logdet + Scalar(kColourBins) * log2pi);
  };
  std::vector<int> trained;
  for (int t = 0; t < model.tiles(); ++t)
    if (model.count(t) >= p.min_count) trained.push_back(t);
  if (trained.empty()) return;
  const Scalar vb = p.outlier_sigma * p.outlier_sigma;
  const Scalar broad_norm = Scalar(-0.5) * Scalar(kColourBins) * (log(vb) + log2pi);
  const Scalar log_mix = log(Scalar(1) - p.outlier) - log(Scalar(trained.size()));
  std::vector<Scalar> logs(trained.size());
  for (const auto& [tile, h] : perceived) {
    // log p_∅(h) by log-sum-exp over the trained tiles and the broad component.
    Scalar top = -std::numeric_limits<Scalar>::infinity();
    for (std::size_t j = 0; j < trained.size(); ++j) top = std::max(top, logs[j] = log_density(trained[j], h) + log_mix);
    Scalar broad = -std::numeric_limits<Scalar>::infinity();
    if (p.outlier > Scalar(0)) {
      Scalar q(0);
      for (int b = 0; b < kColourBins; ++b) {
        const Scalar d = h[b] - Scalar(1) / Scalar(kColourBins);
        q += d * d / vb;
      }
      broad = log(p.outlier) + broad_norm - Scalar(0.5) * q;
      top = std::max(top, broad);
    }
    Scalar sum(0);
    for (const Scalar l : logs) sum += exp(l - top);
    if (p.outlier > Scalar(0)) sum += exp(broad - top);
    const Scalar log_background = top + log(sum);
    for (int m = 0; m < n; ++m) {
      const int t = cylinder.rotate_tile(tile, m, n);
      if (model.count(t) < p.min_count) continue;
      out[static_cast<std::size_t>(m)] += std::max(-p.clip, log_density(t, h) - log_background);
      ++informative[static_cast<std::size_t>(m)];
    }
  }
}

}  // namespace reorient
