#pragma once
/// @file
/// TwinLikelihood: evidence that knows what it has not seen — an addition to the thesis' view
/// confidences (§3.6.1), a component of RoomAwareness (RoomAwarenessParams::components; absent = the
/// thesis, which has no such evidence).
///
/// The view confidences say which twin's expected view point the view filter's belief is nearest to.
/// They cannot say "none of them": a view of a wall never trained, an occluded view or a view under
/// changed light still leaves the particles somewhere, most often where the estimate put them, and the
/// estimate is confirmed. This component asks instead, per twin m, whether the perceived patch is
/// explained by what the model learnt where twin m expects it *better than by a background hypothesis*
/// ("the view is of some other part of this hall, or of something not in the model at all").
/// docs/room-awareness.md ("Evidence that knows what it has not seen") derives it; per frame:
///
///  * tile noise: a perceived histogram h of model tile t is the tile's mean μ_t plus isotropic
///    Student-t noise (ν = `dof`) of per-bin variance v_t = mean_b σ²_t,b + s², σ²_t,b the learnt
///    variance (eq. 3.16–3.17), s = `noise`; with weight ε = `outlier` it is anything at all (a broad
///    t about the flat histogram, σ = `outlier_sigma`): ℓ(h | t) = log[(1 − ε) t(h; μ_t, v_t) + ε b(h)].
///    Only tiles seen at least `min_count` times predict; an untrained tile predicts ℓ_∅(h) below;
///  * a tile of anywhere: ℓ_∅(h) = log[(1 − ε) mean over the trained tiles j of t(h; μ_j, v_j) + ε b(h)];
///  * the patch at column shift c (the perceived tiles are labelled by the estimate's projection, so
///    shift 0 is the estimate's own view and shift m·C/n twin m's): L(c) = Σ_k ℓ(h_k | tile(row_k, col_k + c));
///  * twin m: the camera looks within ±`window_columns` of its expected shift (pose error, parallax):
///        H_m = log mean_{|c − mC/n| ≤ w} e^{L(c)};
///  * background: the view is anywhere on the wall, or its tiles are unrelated to the hall's layout:
///        H_∅ = log[(1 − η) mean_c e^{L(c)} + η e^{Σ_k ℓ_∅(h_k)}],  η = `novelty`;
///  * Λ_m = max(−B, H_m − H_∅), B = log(C / (2w + 1)) − log(1 − η) the most H_m − H_∅ can be, so a
///    frame counts at most B either way; positive only when the patch fits twin m's expected view
///    better than the wall at large and better than a random arrangement of its tiles; a positive Λ_m
///    is scaled by the fraction of the perceived tiles whose twin-m tile is trained, so that support
///    comes only from trained tiles that match (the wall fitting badly elsewhere is no support).
///    Ā_m is their leaky sum over about `average_cycles` frames (Ā ← (1 − 1/W) Ā + Λ), bounded at
///    ±2·confirm so that a few frames of contrary evidence undo any verdict.
///
/// State and evidence (verdict()):
///  * confirmed(m): Ā_m ≥ `confirm` and Ā_m − Ā_m' ≥ `confirm` for every other twin m';
///  * ambiguous: some twin reaches `confirm` but another is within `confirm` of it (the hall looks
///    alike from these twins where the camera looks): contrast() = Ā_(1) − Ā_(2);
///  * unknown: no twin reaches `confirm`. The evidence is then unavailable: never support for the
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
  Scalar noise{0.1};
  Scalar dof{4};     ///< ν > 0 of the Student-t tile noise (heavy tails: a partly seen tile, a shadow)
  int min_count{5};  ///< sightings before a model tile predicts, ≥ 1
  /// — [0, 1): weight ε of "anything at all" in a tile's likelihood (occluders, glare).
  Scalar outlier{0.05};
  Scalar outlier_sigma{0.3};  ///< histogram fraction per bin, > 0: σ of that broad part
  /// columns, ≥ 0: w, how far from its expected view a twin's camera may look — the estimate's view
  /// error and the parallax of real walls off the virtual cylinder (3 columns of 26: ±42°).
  int window_columns{3};
  /// — (0, 1): η, weight of "the tiles are unrelated to the hall's layout" in the background.
  Scalar novelty{0.5};
  Scalar confirm{8};         ///< nats, > 0: Ā a twin needs, and its lead over every other twin
  Scalar temperature{4};     ///< nats, > 0: T of c_m
  int average_cycles{30};    ///< frames, ≥ 1: W of Ā's leaky sum
  std::optional<TwinLikelihoodGateParams<Scalar>> gate;
  std::optional<TwinLikelihoodPauseParams<Scalar>> pause_training;

  void validate() const {
    using std::isfinite;
    const auto positive = [](const char* name, Scalar v) {
      REORIENT_CHECK(isfinite(v) && v > Scalar(0), "TwinLikelihoodParams: ", name, " must be finite and > 0, got ", v);
    };
    positive("noise", noise);
    positive("dof", dof);
    positive("outlier_sigma", outlier_sigma);
    positive("confirm", confirm);
    positive("temperature", temperature);
    REORIENT_CHECK(min_count >= 1, "TwinLikelihoodParams: min_count must be >= 1, got ", min_count);
    REORIENT_CHECK(isfinite(outlier) && outlier >= Scalar(0) && outlier < Scalar(1),
                   "TwinLikelihoodParams: outlier must be in [0, 1), got ", outlier);
    REORIENT_CHECK(window_columns >= 0 && window_columns <= 1000,
                   "TwinLikelihoodParams: window_columns must be in [0, 1000], got ", window_columns);
    REORIENT_CHECK(isfinite(novelty) && novelty > Scalar(0) && novelty < Scalar(1),
                   "TwinLikelihoodParams: novelty must be in (0, 1), got ", novelty);
    REORIENT_CHECK(average_cycles >= 1 && average_cycles <= 100000,
                   "TwinLikelihoodParams: average_cycles must be in [1, 100000], got ", average_cycles);
    if (gate) gate->validate();
    if (pause_training) pause_training->validate();
  }
  bool operator==(const TwinLikelihoodParams& o) const {
    return noise == o.noise && dof == o.dof && min_count == o.min_count && outlier == o.outlier &&
           outlier_sigma == o.outlier_sigma && window_columns == o.window_columns && novelty == o.novelty &&
           confirm == o.confirm && temperature == o.temperature && average_cycles == o.average_cycles &&
           gate == o.gate && pause_training == o.pause_training;
  }
};

/// One frame of the twin likelihood: Λ_m for m = 0 … n−1 (file comment) and, in `informative[m]`, the
/// number of perceived tiles whose twin-m tile is trained; the rest is scratch, kept so that a reused
/// instance does not allocate once it has grown to the frame's size.
template <class Scalar>
struct TwinLikelihoodFrame {
  std::vector<Scalar> ratios;
  std::vector<int> informative;

  std::vector<int> trained_tiles;      ///< the tiles seen at least min_count times
  std::vector<char> trained;           ///< per tile: one of them
  std::vector<Scalar> tile_log;        ///< perceived × tiles: log t(h_k; μ_t, v_t), −∞ for untrained t
  std::vector<Scalar> broad, anywhere;  ///< per perceived tile: log b(h_k), ℓ_∅(h_k)
  std::vector<Scalar> shift;           ///< per column shift c: L(c)
};

/// Λ_m of one frame into `out` (0 for every m when no tile is trained or nothing is perceived). Free so
/// that tests and tools can score a frame alone. Throws InvalidArgument when the cylinder's columns are
/// not a multiple of n. `window_columns` is clamped so that the twins' windows do not overlap.
template <class Scalar>
void twin_log_likelihood_ratios(const Cylinder<Scalar>& cylinder, const BackgroundModel<Scalar>& model,
                                const PerceivedTiles<Scalar>& perceived, int n, const TwinLikelihoodParams<Scalar>& p,
                                TwinLikelihoodFrame<Scalar>& out);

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
    twin_log_likelihood_ratios(cylinder, model, perceived, order_, params_, frame_);
    const Scalar keep = Scalar(1) - Scalar(1) / Scalar(params_.average_cycles);
    // Bounded at ±2 confirm: however long a verdict held, a few frames of contrary evidence undo it
    // (a kidnapped robot's old confirmation must not outlive the kidnapping by the controller's streak).
    const Scalar bound = Scalar(2) * params_.confirm;
    for (std::size_t m = 0; m < mean_.size(); ++m)
      mean_[m] = std::clamp(keep * mean_[m] + frame_.ratios[m], -bound, bound);
    judge();
  }

  bool evidence_open() const override { return !params_.gate || verdict_ == TwinVerdict::confirmed; }
  const SymmetryEvidence<Scalar>* own_evidence() const override { return &evidence_; }

  bool refuses(const BackgroundModel<Scalar>&, int, const ColourHistogram<Scalar>&, PoseTrust) const override {
    return contradicted();
  }

  void reset() override {
    std::fill(mean_.begin(), mean_.end(), Scalar(0));
    judge();
  }

  void relabel(int k) override {
    reindex_to_twin(mean_, k);
    judge();
  }

  TwinVerdict verdict() const { return verdict_; }
  /// The confirmed twin (verdict confirmed), else the most likely one.
  int best() const { return best_; }
  /// Ā_(1) − Ā_(2), nats (+∞ for n = 1).
  Scalar contrast() const { return contrast_; }
  /// Ā_m, nats.
  const std::vector<Scalar>& log_ratios() const { return mean_; }
  /// Λ_m of the last frame and the informative tile counts.
  const std::vector<Scalar>& frame_log_ratios() const { return frame_.ratios; }
  const std::vector<int>& informative() const { return frame_.informative; }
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
  std::vector<Scalar> mean_;
  TwinLikelihoodFrame<Scalar> frame_;
  TwinVerdict verdict_{TwinVerdict::unknown};
  int best_{0};
  Scalar contrast_{0};
  SymmetryEvidence<Scalar> evidence_;
};

template <class Scalar>
void twin_log_likelihood_ratios(const Cylinder<Scalar>& cylinder, const BackgroundModel<Scalar>& model,
                                const PerceivedTiles<Scalar>& perceived, int n, const TwinLikelihoodParams<Scalar>& p,
                                TwinLikelihoodFrame<Scalar>& out) {
  using std::exp;
  using std::log;
  using std::log1p;
  REORIENT_CHECK(n >= 1, "twin_log_likelihood_ratios: order n must be >= 1, got ", n);
  check_model(cylinder, model);
  const int C = cylinder.columns();
  REORIENT_CHECK(C % n == 0, "twin_log_likelihood_ratios: ", C, " columns cannot follow a ", n, "-fold rotation");
  out.ratios.assign(static_cast<std::size_t>(n), Scalar(0));
  out.informative.assign(static_cast<std::size_t>(n), 0);
  const std::size_t T = static_cast<std::size_t>(model.tiles()), P = perceived.size();
  out.trained.assign(T, 0);
  out.trained_tiles.clear();
  for (int t = 0; t < model.tiles(); ++t)
    if (model.count(t) >= p.min_count) {
      out.trained[static_cast<std::size_t>(t)] = 1;
      out.trained_tiles.push_back(t);
    }
  if (out.trained_tiles.empty() || P == 0) return;

  const Scalar K = Scalar(kColourBins), nu = p.dof, s2 = p.noise * p.noise, eps = p.outlier;
  const Scalar vb = p.outlier_sigma * p.outlier_sigma;
  // Isotropic Student-t, log t_ν(h; μ, v) up to the constant every term shares.
  const auto log_t = [&](Scalar d2, Scalar v) {
    return Scalar(-0.5) * K * log(v) - Scalar(0.5) * (nu + K) * log1p(d2 / (nu * v));
  };
  // log(a e^x + b e^y) for a, b ≥ 0, stable.
  const auto log_mix = [](Scalar a, Scalar x, Scalar b, Scalar y) {
    if (b <= Scalar(0)) return log(a) + x;
    const Scalar top = std::max(x, y);
    return top + log(a * exp(x - top) + b * exp(y - top));
  };

  // Per perceived tile k: log t(h_k; tile) for every trained tile, log b(h_k), ℓ_∅(h_k).
  out.tile_log.assign(P * T, -std::numeric_limits<Scalar>::infinity());
  out.broad.resize(P);
  out.anywhere.resize(P);
  Scalar novel(0);
  for (std::size_t k = 0; k < P; ++k) {
    const auto& h = perceived[k].second;
    Scalar* row = &out.tile_log[k * T];
    Scalar top = -std::numeric_limits<Scalar>::infinity();
    for (const int t : out.trained_tiles) {
      row[t] = log_t((h - model.mean(t)).squaredNorm(), model.variance(t).sum() / K + s2);
      top = std::max(top, row[t]);
    }
    Scalar sum(0);
    for (const int t : out.trained_tiles) sum += exp(row[t] - top);
    out.broad[k] = log_t((h - ColourHistogram<Scalar>::Constant(Scalar(1) / K)).squaredNorm(), vb);
    out.anywhere[k] = log_mix((Scalar(1) - eps) / Scalar(out.trained_tiles.size()), top + log(sum), eps, out.broad[k]);
    novel += out.anywhere[k];
  }
  // L(c) for every column shift c.
  out.shift.assign(static_cast<std::size_t>(C), Scalar(0));
  for (int c = 0; c < C; ++c) {
    Scalar sum(0);
    for (std::size_t k = 0; k < P; ++k) {
      const int id = perceived[k].first;
      const std::size_t t = static_cast<std::size_t>(cylinder.tile(cylinder.row_of(id), cylinder.column_of(id) + c));
      sum += out.trained[t] ? log_mix(Scalar(1) - eps, out.tile_log[k * T + t], eps, out.broad[k]) : out.anywhere[k];
    }
    out.shift[static_cast<std::size_t>(c)] = sum;
  }
  // log mean exp of L over `count` shifts from `first`.
  const auto log_mean_exp = [&](int first, int count) {
    Scalar top = -std::numeric_limits<Scalar>::infinity();
    for (int i = 0; i < count; ++i)
      top = std::max(top, out.shift[static_cast<std::size_t>(cylinder.wrap_column(first + i))]);
    Scalar sum(0);
    for (int i = 0; i < count; ++i) sum += exp(out.shift[static_cast<std::size_t>(cylinder.wrap_column(first + i))] - top);
    return top + log(sum / Scalar(count));
  };
  const Scalar background = log_mix(Scalar(1) - p.novelty, log_mean_exp(0, C), p.novelty, novel);
  // The twins' windows never overlap: w is clamped to (C/n − 1)/2.
  const int w = std::min(p.window_columns, (C / n - 1) / 2);
  // Λ ≤ log(C / (2w + 1)) − log(1 − η); bounded below by the same amount, so that a stretch of
  // contradicting frames weighs no more than a stretch of confirming ones.
  const Scalar bound = log(Scalar(C) / Scalar(2 * w + 1)) - log(Scalar(1) - p.novelty);
  for (int m = 0; m < n; ++m) {
    int& trained_here = out.informative[static_cast<std::size_t>(m)];
    for (const auto& tile_and_histogram : perceived)
      trained_here += out.trained[static_cast<std::size_t>(cylinder.rotate_tile(tile_and_histogram.first, m, n))];
    Scalar ratio = std::max(-bound, log_mean_exp(m * (C / n) - w, 2 * w + 1) - background);
    // Support must come from trained tiles that match: a twin whose expected tiles are untrained gains
    // nothing from the background fitting the view badly elsewhere.
    if (ratio > Scalar(0)) ratio *= Scalar(trained_here) / Scalar(P);
    out.ratios[static_cast<std::size_t>(m)] = ratio;
  }
}

}  // namespace reorient
