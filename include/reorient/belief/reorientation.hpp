#pragma once
/// @file
/// The reorientation commands of a belief in an n-fold symmetric map: flip to the m-th twin, purge
/// the other twins, reset orientation (thesis §3.3, Fig. 3.5–3.6, generalised from n = 2 to any n).
///
/// A belief is any random-access container of hypotheses with ParticleTraits (particles, or Gaussian
/// hypotheses of a multi-hypothesis Kalman locator). Which hypotheses belong to which twin of the current
/// estimate P̂ is decided by split_by_twin: hypothesis h belongs to twin m when g_m·P̂ is the
/// orbit element nearest to h under the PoseMetric d² = |Δxy|² + λ²·angle_diff(Δθ)². This one rule covers
/// the thesis' two cases: far from the centre twins differ in position (the line L_d of Fig. 3.6a is
/// where two orbit elements are equally near), near the centre they share a position and the heading
/// term separates them (Fig. 3.6c).
///
/// Laws (property-tested in tests/belief/reorientation_test.cpp), for a fixed split:
///  - flip(a) ∘ flip(b) = flip(a + b mod n);  flip(m) ∘ flip(n − m) = id (up to rounding);
///  - a flip moves every selected hypothesis by the same g_m: relative poses inside the cluster are kept,
///    hypotheses outside it are untouched, weights are untouched;
///  - split_by_twin(g_k·B, P̂) = split_by_twin(B, P̂) + k (mod n), and moving the estimate
///    along, split_by_twin(g_k·B, g_k·P̂) = split_by_twin(B, P̂) (equivariance);
///  - purge is idempotent and leaves normalised weights.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

#include "reorient/belief/particle_traits.hpp"
#include "reorient/error.hpp"
#include "reorient/geometry/pose_metric.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace reorient {

namespace detail {

template <class Traits, class P, class S, class = void>
struct has_twin_hook : std::false_type {};
template <class Traits, class P, class S>
struct has_twin_hook<Traits, P, S,
                   std::void_t<decltype(Traits::apply_twin(std::declval<P&>(), std::declval<const SymmetryGroup<S>&>(), 0))>>
    : std::true_type {};

/// Applies g_m to one hypothesis: its own apply_twin() if its traits have one (a covariance to turn), else its pose.
template <class P, class S>
void apply_twin(P& p, const SymmetryGroup<S>& g, int m) {
  using Traits = ParticleTraits<P>;
  if constexpr (has_twin_hook<Traits, P, S>::value) Traits::apply_twin(p, g, m);
  else Traits::set_pose(p, g.apply(m, Traits::pose(p)));
}

template <class Belief>
void check_weights(const Belief& belief, const char* where) {
  using Traits = traits_of<Belief>;
  std::size_t i = 0;
  for (const auto& p : belief) {
    using std::isfinite;
    const auto w = Traits::weight(p);
    REORIENT_CHECK(isfinite(w) && w >= 0, where, ": weight of hypothesis ", i, " must be finite and >= 0, got ", w);
    ++i;
  }
}

}  // namespace detail

/// Scales the weights to sum to 1. Throws InvalidArgument on an empty belief, a negative or non-finite
/// weight (naming its index), or an all-zero total.
template <class Belief>
void normalize_weights(Belief& belief) {
  using Traits = traits_of<Belief>;
  using S = scalar_of<Belief>;
  REORIENT_CHECK(std::begin(belief) != std::end(belief), "normalize_weights: the belief is empty");
  detail::check_weights(belief, "normalize_weights");
  S total(0);
  for (const auto& p : belief) total += Traits::weight(p);
  REORIENT_CHECK(total > S(0), "normalize_weights: all weights are zero");
  for (auto& p : belief) Traits::set_weight(p, Traits::weight(p) / total);
}

/// For every hypothesis, the m whose twin g_m·estimate is nearest to it (see the file comment).
template <class Belief, class S>
std::vector<int> split_by_twin(const Belief& belief, const SymmetryGroup<S>& g, const Pose2<S>& estimate,
                                     const PoseMetric<S>& metric = {}) {
  using Traits = traits_of<Belief>;
  static_assert(std::is_same<S, scalar_of<Belief>>::value, "split_by_twin: group and belief scalar differ");
  std::vector<int> split;
  split.reserve(static_cast<std::size_t>(std::distance(std::begin(belief), std::end(belief))));
  for (const auto& p : belief) split.push_back(g.closest_element(estimate, Traits::pose(p), metric));
  return split;
}

/// Total weight on each twin m = 0 … n−1 of a split: how much of the belief sits on each twin.
template <class Belief>
std::vector<scalar_of<Belief>> twin_weights(const Belief& belief, const std::vector<int>& split, int n) {
  using Traits = traits_of<Belief>;
  REORIENT_CHECK(n >= 1, "twin_weights: n must be >= 1, got ", n);
  std::vector<scalar_of<Belief>> w(static_cast<std::size_t>(n), scalar_of<Belief>(0));
  std::size_t i = 0;
  for (const auto& p : belief) {
    REORIENT_CHECK(i < split.size() && split[i] >= 0 && split[i] < n, "twin_weights: split entry ", i,
                   " missing or outside [0, ", n, ")");
    w[static_cast<std::size_t>(split[i])] += Traits::weight(p);
    ++i;
  }
  return w;
}

/// Moves every hypothesis of twin cluster `cluster` (per `split`) by g_m; all others stay as they are.
template <class Belief, class S>
void flip(Belief& belief, const SymmetryGroup<S>& g, int m, const std::vector<int>& split, int cluster = 0) {
  const auto size = static_cast<std::size_t>(std::distance(std::begin(belief), std::end(belief)));
  REORIENT_CHECK(split.size() == size, "flip: split has ", split.size(), " entries for ", size, " hypotheses");
  std::size_t i = 0;
  for (auto& p : belief) {
    if (split[i] == g.index(cluster)) detail::apply_twin(p, g, m);
    ++i;
  }
}

/// flip(m) of the current estimate's cluster (thesis §3.3 "flip pose": the robot believes it is really at
/// its m-th twin). Returns the estimate moved along, g_m·estimate.
template <class Belief, class S>
Pose2<S> flip(Belief& belief, const SymmetryGroup<S>& g, int m, const Pose2<S>& estimate,
              const PoseMetric<S>& metric = {}) {
  flip(belief, g, m, split_by_twin(belief, g, estimate, metric), 0);
  return g.apply(m, estimate);
}

/// Erases every hypothesis outside cluster `keep` of `split` and renormalises (thesis §3.3 "purge
/// reflection"). The container must support erase (std::vector, std::deque, ...).
///
/// Nothing is ever purged to emptiness: if cluster `keep` holds no hypothesis the call throws
/// InvalidArgument and leaves the belief unchanged. If the kept hypotheses all have zero weight (all the
/// mass was on the purged twins) they get equal weights — the defined recovery, never a division by zero.
template <class Belief>
void purge(Belief& belief, const std::vector<int>& split, int keep = 0) {
  using Traits = traits_of<Belief>;
  using S = scalar_of<Belief>;
  const auto size = static_cast<std::size_t>(std::distance(std::begin(belief), std::end(belief)));
  REORIENT_CHECK(size > 0, "purge: the belief is empty");
  REORIENT_CHECK(split.size() == size, "purge: split has ", split.size(), " entries for ", size, " hypotheses");
  detail::check_weights(belief, "purge");
  const auto kept = static_cast<std::size_t>(std::count(split.begin(), split.end(), keep));
  REORIENT_CHECK(kept > 0, "purge: twin cluster ", keep, " is empty; purging would remove every hypothesis");
  // Stable compaction by index (remove_if does not promise the order of predicate calls).
  auto out = std::begin(belief);
  std::size_t i = 0;
  for (auto it = std::begin(belief); it != std::end(belief); ++it, ++i)
    if (split[i] == keep) {
      if (out != it) *out = std::move(*it);
      ++out;
    }
  belief.erase(out, std::end(belief));
  S total(0);
  for (const auto& p : belief) total += Traits::weight(p);
  for (auto& p : belief) Traits::set_weight(p, total > S(0) ? Traits::weight(p) / total : S(1) / S(kept));
}

/// Keeps only the twin cluster `keep` (default: the estimate's own) of the current estimate.
template <class Belief, class S>
void purge(Belief& belief, const SymmetryGroup<S>& g, const Pose2<S>& estimate, const PoseMetric<S>& metric = {},
           int keep = 0) {
  purge(belief, split_by_twin(belief, g, estimate, metric), g.index(keep));
}

/// Keeps every hypothesis' position and draws its heading uniformly from [−π, π) (thesis §3.3 "reset
/// orientation", e.g. after a fall: the robot knows roughly where it lies, not which way it faces).
/// Weights are kept. Deterministic for a given generator state.
template <class Belief, class Rng>
void reset_orientation(Belief& belief, Rng& rng) {
  using Traits = traits_of<Belief>;
  using S = scalar_of<Belief>;
  std::uniform_real_distribution<S> heading(-pi_v<S>, pi_v<S>);
  for (auto& p : belief) {
    const Pose2<S> old = Traits::pose(p);
    Traits::set_pose(p, Pose2<S>(old.translation(), heading(rng)));
  }
}

}  // namespace reorient
