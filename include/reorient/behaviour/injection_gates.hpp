#pragma once
/// @file
/// The injection gates of thesis §3.6.2: a landmark sighting proposes a hypothesis H, but every twin
/// g_m·H explains the sighting equally well; a gate says which twin to inject (m) or vetoes it (nullopt).
///
/// Three gates: EvidenceInjectionGate from the fused evidence (SymmetryEvidence, thresholds from
/// ReorientationControllerParams), RegionInjectionGate from the room-awareness' goal confidences
/// (twin_by_regions on cylinder view regions), and EstimateInjectionGate, which keeps every hypothesis on
/// the estimate's twin (for a robot without the goal's identity). All are small value types convertible to
/// MonteCarloLocalization::InjectionHook, std::function<std::optional<int>(const Pose2<S>&)>; they capture
/// this cycle's evidence, so build a new one per cycle (injection_gate()) and pass it to
/// set_injection_hook before the filter's update. Header-only, Eigen and std only.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "reorient/behaviour/reorientation_controller.hpp"
#include "reorient/error.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/view_confidence.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"
#include "reorient/geometry/camera_mount.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/geometry/pose_metric.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace reorient {

/// The twin k of the estimate that fused `evidence` clearly names (c_k ≥ params.injection_min_confidence
/// and c_k − c_second > params.margin), nullopt when the evidence is unavailable or ambiguous.
template <class Scalar>
std::optional<int> winning_twin(const SymmetryEvidence<Scalar>& evidence,
                                const ReorientationControllerParams<Scalar>& params = {}) {
  if (!evidence.available || evidence.order() < 1) return std::nullopt;
  const int k = evidence.most_confident();
  Scalar second = -std::numeric_limits<Scalar>::infinity();
  for (int m = 0; m < evidence.order(); ++m)
    if (m != k) second = std::max(second, evidence.confidence[static_cast<std::size_t>(m)]);
  const Scalar ck = evidence.confidence[static_cast<std::size_t>(k)];
  if (ck < params.injection_min_confidence || (evidence.order() > 1 && !(ck - second > params.margin)))
    return std::nullopt;
  return k;
}

/// Which twin of `hypothesis` to inject, given fused `evidence` about `estimate`: when the evidence
/// clearly names twin k (winning_twin), the robot is at g_k·estimate, and the answer is the m that brings
/// g_m·hypothesis nearest to it (under `metric`); nullopt (veto) when the evidence is unavailable or
/// ambiguous.
template <class Scalar>
std::optional<int> injection_twin(const SymmetryGroup<Scalar>& group, const SymmetryEvidence<Scalar>& evidence,
                                        const Pose2<Scalar>& estimate, const Pose2<Scalar>& hypothesis,
                                        const ReorientationControllerParams<Scalar>& params = {},
                                        const PoseMetric<Scalar>& metric = {}) {
  REORIENT_CHECK(evidence.order() == group.order(), "injection_twin: evidence has ", evidence.order(),
                 " confidences, the group has order ", group.order());
  const std::optional<int> k = winning_twin(evidence, params);
  if (!k) return std::nullopt;
  return group.closest_element(hypothesis, group.apply(*k, estimate), metric);
}

/// The gate of injection_twin() as a function object (evidence and estimate of one cycle).
template <class Scalar>
class EvidenceInjectionGate {
 public:
  EvidenceInjectionGate(SymmetryGroup<Scalar> group, const SymmetryEvidence<Scalar>& evidence,
                        const Pose2<Scalar>& estimate, const ReorientationControllerParams<Scalar>& params = {},
                        const PoseMetric<Scalar>& metric = {})
      : group_(std::move(group)), metric_(metric) {
    params.validate();
    REORIENT_CHECK(evidence.order() == group_.order(), "EvidenceInjectionGate: evidence has ", evidence.order(),
                   " confidences, the group has order ", group_.order());
    if (evidence.available) evidence.validate();
    // Decided once per cycle: which twin of the estimate the robot is at (nullopt: veto every hypothesis).
    const std::optional<int> k = winning_twin(evidence, params);
    if (k) target_ = group_.apply(*k, estimate);
  }

  std::optional<int> operator()(const Pose2<Scalar>& hypothesis) const {
    if (!target_) return std::nullopt;
    return group_.closest_element(hypothesis, *target_, metric_);
  }

  /// The pose the robot is taken to be at, g_k·estimate; nullopt when the gate vetoes everything.
  const std::optional<Pose2<Scalar>>& target() const { return target_; }

 private:
  SymmetryGroup<Scalar> group_;
  PoseMetric<Scalar> metric_;
  std::optional<Pose2<Scalar>> target_;
};

/// The gate of estimate_twin_injection (estimate_twin_injection.hpp): every hypothesis is injected as its
/// twin nearest `estimate` (under `metric`), never vetoed.
template <class Scalar>
class EstimateInjectionGate {
 public:
  EstimateInjectionGate(SymmetryGroup<Scalar> group, const Pose2<Scalar>& estimate, const PoseMetric<Scalar>& metric = {})
      : group_(std::move(group)), estimate_(estimate), metric_(metric) {}

  std::optional<int> operator()(const Pose2<Scalar>& hypothesis) const {
    return group_.closest_element(hypothesis, estimate_, metric_);
  }

 private:
  SymmetryGroup<Scalar> group_;
  Pose2<Scalar> estimate_;
  PoseMetric<Scalar> metric_;
};

/// The gate of twin_by_regions() (goal confidences, §3.6.2) as a function object: the camera of
/// each hypothesis H is camera_view(H, head_yaw, head_pitch, mount); `fractions` are this cycle's
/// region_fractions for `regions`.
template <class Scalar>
class RegionInjectionGate {
 public:
  RegionInjectionGate(Cylinder<Scalar> cylinder, SymmetryGroup<Scalar> group, std::vector<ViewRegion> regions,
                      std::vector<Scalar> fractions, Scalar min_fraction, Scalar head_yaw, Scalar head_pitch,
                      const CameraMount<Scalar>& mount = {})
      : cylinder_(std::move(cylinder)),
        group_(std::move(group)),
        regions_(std::move(regions)),
        fractions_(std::move(fractions)),
        min_fraction_(min_fraction),
        head_yaw_(head_yaw),
        head_pitch_(head_pitch),
        mount_(mount) {
    using std::isfinite;
    check_regions(cylinder_, regions_);
    REORIENT_CHECK(fractions_.size() == regions_.size(), "RegionInjectionGate: ", fractions_.size(),
                   " fractions for ", regions_.size(), " regions");
    REORIENT_CHECK(isfinite(min_fraction_), "RegionInjectionGate: min_fraction must be finite, got ", min_fraction_);
    REORIENT_CHECK(isfinite(head_yaw_) && isfinite(head_pitch_), "RegionInjectionGate: head angles must be finite, got ",
                   head_yaw_, ", ", head_pitch_);
    mount_.validate();
  }

  std::optional<int> operator()(const Pose2<Scalar>& hypothesis) const {
    return twin_by_regions(cylinder_, group_, camera_view(hypothesis, head_yaw_, head_pitch_, mount_), regions_,
                                 fractions_, min_fraction_);
  }

 private:
  Cylinder<Scalar> cylinder_;
  SymmetryGroup<Scalar> group_;
  std::vector<ViewRegion> regions_;
  std::vector<Scalar> fractions_;
  Scalar min_fraction_, head_yaw_, head_pitch_;
  CameraMount<Scalar> mount_;
};

/// Gate from fused evidence (see EvidenceInjectionGate).
template <class Scalar>
EvidenceInjectionGate<Scalar> injection_gate(const SymmetryGroup<Scalar>& group, const SymmetryEvidence<Scalar>& evidence,
                                             const Pose2<Scalar>& estimate,
                                             const ReorientationControllerParams<Scalar>& params = {},
                                             const PoseMetric<Scalar>& metric = {}) {
  return EvidenceInjectionGate<Scalar>(group, evidence, estimate, params, metric);
}

/// Gate from goal confidences (see RegionInjectionGate).
template <class Scalar>
RegionInjectionGate<Scalar> injection_gate(const Cylinder<Scalar>& cylinder, const SymmetryGroup<Scalar>& group,
                                           const std::vector<ViewRegion>& regions, const std::vector<Scalar>& fractions,
                                           Scalar min_fraction, Scalar head_yaw, Scalar head_pitch,
                                           const CameraMount<Scalar>& mount = {}) {
  return RegionInjectionGate<Scalar>(cylinder, group, regions, fractions, min_fraction, head_yaw, head_pitch, mount);
}

}  // namespace reorient
