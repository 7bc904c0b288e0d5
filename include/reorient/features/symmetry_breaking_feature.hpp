#pragma once
/// @file
/// The symmetry-breaking feature interface: SymmetryEvidence (what a feature says about the twins of a
/// pose estimate), the named requirements SymmetryBreakingFeature (a C++17 detection trait, not a base
/// class) and combine(), which fuses the evidence of several features.
///
/// A map-based localizer knows the pose only up to its orbit {g_m·P̂} (docs/formal-model.md). A
/// symmetry-breaking feature looks at something the map does not contain (the room around the field,
/// teammates' ball, the half a penalised robot re-enters on) and says, for each m, how strongly the robot
/// is really at the twin g_m·P̂. Requirements (docs/room-awareness.md, "Features and the
/// SymmetryBreakingFeature requirements"): for a type F and `const F f`,
///
///   F::Scalar                                  float or double
///   f.evidence(group, estimate)                group: const SymmetryGroup<F::Scalar>&,
///                                              estimate: const Pose2<F::Scalar>&;
///                                              returns something convertible to SymmetryEvidence<F::Scalar>
///                                              (a value or a const reference) with n = group.order()
///                                              confidences; must not throw for a valid estimate
///
/// How a feature receives its per-frame input (histograms, ball estimates, a penalty signal) is its own
/// business: the interface is only the question the behaviour asks.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "reorient/error.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace reorient {

/// Per-twin evidence of one feature, or of several combined.
template <class Scalar>
struct SymmetryEvidence {
  /// c_m ∈ [0, 1] for m = 0 … n−1: how strongly the robot is at g_m·P̂ (m = 0: the estimate itself).
  /// A feature's own values need not sum to 1 (room awareness leaves out weight that agrees with no
  /// twin); combine() returns normalised values.
  std::vector<Scalar> confidence;
  /// Whether the feature has evidence now; when false, confidence is meaningless (neutral by convention).
  bool available{false};
  /// Label of the landmark region in view (e.g. "goal A"), empty when none is identified.
  std::string landmark;

  SymmetryEvidence() = default;
  /// Unavailable, with the neutral confidences 1/n.
  explicit SymmetryEvidence(int order) { set_neutral(order); }

  int order() const { return static_cast<int>(confidence.size()); }

  /// The m with the largest confidence (ties: the smallest m); 0 for an empty evidence.
  int most_confident() const {
    int best = 0;
    for (int m = 1; m < order(); ++m)
      if (confidence[static_cast<std::size_t>(m)] > confidence[static_cast<std::size_t>(best)]) best = m;
    return best;
  }

  /// Unavailable and neutral (1/n each), no landmark; reuses the storage.
  void set_neutral(int order) {
    REORIENT_CHECK(order >= 1, "SymmetryEvidence: order n must be >= 1, got ", order);
    confidence.assign(static_cast<std::size_t>(order), Scalar(1) / Scalar(order));
    available = false;
    landmark.clear();
  }

  /// Throws InvalidArgument unless there is at least one confidence and each is finite and in [0, 1].
  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(!confidence.empty(), "SymmetryEvidence: no confidences (order 0)");
    for (std::size_t m = 0; m < confidence.size(); ++m)
      REORIENT_CHECK(isfinite(confidence[m]) && confidence[m] >= Scalar(0) && confidence[m] <= Scalar(1),
                     "SymmetryEvidence: confidence[", m, "] must be in [0, 1], got ", confidence[m]);
  }
};

/// Values kept per twin of an estimate (confidences, distances, log-ratios), re-indexed in place for an
/// estimate that moved to its own k-th twin: the new estimate's twin m is the old one's twin m + k, so
/// new[m] = old[(m + k) mod n] — a left rotation by k.
template <class T>
void reindex_to_twin(std::vector<T>& per_twin, int k) {
  const int n = static_cast<int>(per_twin.size());
  if (n == 0) return;
  std::rotate(per_twin.begin(), per_twin.begin() + ((k % n) + n) % n, per_twin.end());
}

/// Detection of the SymmetryBreakingFeature requirements (file comment).
template <class F, class = void>
struct is_symmetry_breaking_feature : std::false_type {};

template <class F>
struct is_symmetry_breaking_feature<
    F, std::void_t<typename F::Scalar,
                   decltype(std::declval<const F&>().evidence(std::declval<const SymmetryGroup<typename F::Scalar>&>(),
                                                              std::declval<const Pose2<typename F::Scalar>&>()))>>
    : std::is_convertible<decltype(std::declval<const F&>().evidence(
                              std::declval<const SymmetryGroup<typename F::Scalar>&>(),
                              std::declval<const Pose2<typename F::Scalar>&>())),
                          SymmetryEvidence<typename F::Scalar>> {};

template <class F>
inline constexpr bool is_symmetry_breaking_feature_v = is_symmetry_breaking_feature<F>::value;

/// Asks a feature for its evidence, with a readable error when F does not meet the requirements.
template <class F>
SymmetryEvidence<typename F::Scalar> query_evidence(const F& feature, const SymmetryGroup<typename F::Scalar>& group,
                                                    const Pose2<typename F::Scalar>& estimate) {
  static_assert(is_symmetry_breaking_feature_v<F>,
                "F must meet the SymmetryBreakingFeature requirements: F::Scalar and "
                "f.evidence(const SymmetryGroup<Scalar>&, const Pose2<Scalar>&) -> SymmetryEvidence<Scalar>");
  return feature.evidence(group, estimate);
}

template <class Scalar>
struct CombineParams {
  /// Added to every confidence before multiplying, so that one feature's 0 is strong evidence rather
  /// than a veto no other feature can overturn. In (0, 1].
  Scalar floor{0.01};

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(floor) && floor > Scalar(0) && floor <= Scalar(1),
                   "CombineParams: floor must be in (0, 1], got ", floor);
  }
};

/// The share of a feature's mass that lies on no twin, spread evenly: max(0, 1 − Σ_m c_m) / n. Mass a
/// feature assigns to no twin (weight between the twins' windows, a history just reset) reads as "don't
/// know": otherwise normalising would turn a faint first hint into certainty and undo the hysteresis of
/// resetting the confidences after a command (thesis Fig. 3.23). combine() and ConfidenceCalibration
/// read evidence this way.
template <class Confidences>
auto unassigned_share(const Confidences& c) {
  using Scalar = std::decay_t<decltype(c[0])>;
  Scalar sum(0);
  for (const Scalar v : c) sum += v;
  return std::max(Scalar(0), Scalar(1) - sum) / Scalar(static_cast<double>(c.size()));
}

namespace detail {

template <class Scalar>
SymmetryEvidence<Scalar> combine_pointers(const SymmetryEvidence<Scalar>* const* items, std::size_t count,
                                          const CombineParams<Scalar>& params) {
  using std::exp;
  using std::log;
  params.validate();
  REORIENT_CHECK(count > 0, "combine: no evidence given");
  const int n = items[0]->order();
  for (std::size_t k = 0; k < count; ++k) {
    items[k]->validate();
    REORIENT_CHECK(items[k]->order() == n, "combine: evidence ", k, " has ", items[k]->order(),
                   " confidences, evidence 0 has ", n);
  }
  SymmetryEvidence<Scalar> out(n);
  std::vector<Scalar>& log_c = out.confidence;
  std::fill(log_c.begin(), log_c.end(), Scalar(0));
  bool any = false;
  for (std::size_t k = 0; k < count; ++k) {
    const SymmetryEvidence<Scalar>& e = *items[k];
    if (!e.available) continue;
    any = true;
    const Scalar unassigned = unassigned_share(e.confidence);
    for (int m = 0; m < n; ++m)
      log_c[static_cast<std::size_t>(m)] +=
          log(e.confidence[static_cast<std::size_t>(m)] + unassigned + params.floor);
    if (out.landmark.empty()) out.landmark = e.landmark;
  }
  if (!any) {
    out.set_neutral(n);
    return out;
  }
  const Scalar top = *std::max_element(log_c.begin(), log_c.end());
  Scalar total(0);
  for (auto& v : log_c) total += (v = exp(v - top));
  for (auto& v : log_c) v /= total;
  out.available = true;
  return out;
}

}  // namespace detail

/// Fuses the evidence of several features: the normalised product
///
///     C_m = Π_k (c_k,m + u_k + floor) / Σ_m' Π_k (c_k,m' + u_k + floor)     over the available evidence k,
///
/// where u_k = max(0, 1 − Σ_m c_k,m)/n spreads what feature k assigns to no twin evenly (a just-reset view
/// confidence of (0.1, 0) reads as (0.55, 0.45), a mild hint, not as certainty).
/// i.e. each feature is read as an independent likelihood over the n twins. A neutral feature (equal
/// c_m) cancels in the normalisation and changes nothing; agreeing features sharpen the result; an
/// unavailable one is skipped. The landmark is the first available non-empty one. With no available
/// evidence the result is unavailable and neutral (1/n). Throws InvalidArgument for an empty list or
/// evidence of different orders.
template <class Scalar>
SymmetryEvidence<Scalar> combine(const std::vector<SymmetryEvidence<Scalar>>& evidence,
                                 const CombineParams<Scalar>& params = {}) {
  std::vector<const SymmetryEvidence<Scalar>*> items;
  items.reserve(evidence.size());
  for (const auto& e : evidence) items.push_back(&e);
  return detail::combine_pointers(items.data(), items.size(), params);
}

/// combine() of evidence passed as arguments, e.g. combine(room.evidence(g, p), ball.evidence(g, p)).
template <class Scalar, class... Rest>
SymmetryEvidence<Scalar> combine(const SymmetryEvidence<Scalar>& first, const Rest&... rest) {
  static_assert((std::is_same<Rest, SymmetryEvidence<Scalar>>::value && ...),
                "combine: every argument must be a SymmetryEvidence of the same Scalar");
  const SymmetryEvidence<Scalar>* items[] = {&first, &rest...};
  return detail::combine_pointers(items, sizeof...(Rest) + 1, CombineParams<Scalar>{});
}

}  // namespace reorient
