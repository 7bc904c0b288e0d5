#pragma once
/// @file
/// RoomAwareness: the visual room-awareness feature (thesis ch. 3) behind the SymmetryBreakingFeature
/// interface — the background model (§3.4.3), the view-direction filter (§3.5) and the view and goal
/// confidences (§3.6) composed into one per-frame call that returns SymmetryEvidence.
///
/// Per frame, update():
///  1. if the estimate moved to one of the previous estimate's twins (the self-localization flipped or
///     switched clusters), the confidence history is re-indexed to the new estimate's twins;
///  2. the view filter runs one cycle: motion from the camera views, distances of the perceived tiles
///     against the model around the view centre tile of the estimate's camera, resampling, injection;
///  3. the view confidences get this cycle's weight fractions at the twins' expected view points; the
///     goal confidences are the weight fractions in the labelled regions;
///  4. only if someone vouches for the pose (PoseTrust: the caller, or the behaviour in play), the
///     perceived histograms train the model — after the measurement, so that a frame is never compared
///     with itself;
///  5. the evidence: the smoothed view confidences, available when enough of the wall is trained
///     (min_trained_fraction), the filter measured within the averaging window and the camera is inside
///     the cylinder; the landmark is the region holding at least landmark_fraction of the weight.
///
/// The optional components (RoomAwarenessParams::components) act through the hooks of
/// room_awareness_component.hpp at these steps; the feature never names one.
///
/// The camera views passed in must be those of `estimate` (camera_view(estimate, head_yaw, head_pitch)).
/// The cylinder must be centred on the symmetry centre: the room's twins are rotations about it.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/background_model.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/distances.hpp"
#include "reorient/features/room_awareness/room_awareness_component.hpp"
#include "reorient/features/room_awareness/room_awareness_components.hpp"
#include "reorient/features/room_awareness/view_confidence.hpp"
#include "reorient/features/room_awareness/view_filter.hpp"
#include "reorient/features/room_awareness/view_motion_models.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/geometry/pose_metric.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace reorient {

/// The feature's parameters. Default-constructed, they are the library's default configuration: the
/// thesis' final configuration (§4.3) with none of the optional components (docs/configuration.md,
/// "The default configuration", lists where it still differs from the thesis). Each component is on
/// when its parameters are in `components`, with those parameters, and off, at no cost, when not.
template <class Scalar>
struct RoomAwarenessParams {
  CylinderParams<Scalar> cylinder{};          ///< the wall (thesis: r = 4 m, 2 × 26 tiles)
  int model_window{50};                       ///< cycles, N of eq. 3.16–3.17
  ViewFilterParams<Scalar> filter{};          ///< defaults = the thesis' final configuration (§4.3)
  ViewConfidenceParams<Scalar> confidence{};  ///< window and moving average
  Scalar min_trained_fraction{0.5};           ///< fraction of tiles seen at least once before evidence is available
  Scalar landmark_fraction{0.5};              ///< weight fraction in a region to report it as the landmark in view
  std::uint32_t seed{20121212};               ///< the feature's RNG (motion noise, resampling, injection)
  /// The optional components (e.g. twin_aware_motion.hpp, twin_contrast_monitor.hpp, training_guard.hpp,
  /// established_tiles_only.hpp).
  RoomAwarenessComponents<Scalar> components;

  void validate() const {
    using std::isfinite;
    cylinder.validate();
    REORIENT_CHECK(model_window >= 1, "RoomAwarenessParams: model_window must be >= 1, got ", model_window);
    filter.validate();
    confidence.validate();
    REORIENT_CHECK(
        isfinite(min_trained_fraction) && min_trained_fraction >= Scalar(0) && min_trained_fraction <= Scalar(1),
        "RoomAwarenessParams: min_trained_fraction must be in [0, 1], got ", min_trained_fraction);
    REORIENT_CHECK(isfinite(landmark_fraction) && landmark_fraction >= Scalar(0) && landmark_fraction <= Scalar(1),
                   "RoomAwarenessParams: landmark_fraction must be in [0, 1], got ", landmark_fraction);
    components.validate();
  }
};

template <class S>
class RoomAwareness {
 public:
  using Scalar = S;
  using Perceived = PerceivedTiles<Scalar>;

  /// Throws InvalidArgument for bad params, columns that are not a multiple of n, a cylinder not centred
  /// on the symmetry centre, or a bad region.
  RoomAwareness(const SymmetryGroup<Scalar>& group, const RoomAwarenessParams<Scalar>& params = {},
                std::vector<ViewRegion> regions = {})
      : group_(group),
        params_(checked(params, group)),
        cylinder_(params_.cylinder),
        model_(cylinder_.tiles(), params_.model_window),
        filter_(cylinder_, params_.filter),
        confidence_(cylinder_, group.order(), params_.confidence),
        regions_(std::move(regions)),
        rng_(params_.seed) {
    check_regions(cylinder_, regions_);
    fractions_.assign(regions_.size(), Scalar(0));
    components_ = params_.components.make({group_, cylinder_, params_.filter, params_.confidence});
    // The view confidences' evidence, then each component's own.
    std::size_t own = 1;
    for (const auto& c : components_) {
      own += c->own_evidence() ? 1 : 0;
      turns_about_twins_ = turns_about_twins_ || c->turns_about_twins();
    }
    evidences_.assign(own, SymmetryEvidence<Scalar>(group_.order()));
  }

  /// One frame (see the file comment), learnt unless `trust` is PoseTrust::none. Returns the evidence
  /// for `estimate`'s twins, valid until the next call. Throws InvalidArgument for a bad camera view or
  /// perceived tile, before changing any state.
  const SymmetryEvidence<Scalar>& update(const Perceived& perceived, const CameraMotion<Scalar>& camera,
                                         const Pose2<Scalar>& estimate, PoseTrust trust) {
    camera.validate();
    check_perceived(cylinder_, perceived);
    if (last_estimate_) {
      const int k = group_.closest_element(*last_estimate_, estimate, metric_);
      if (k != 0) {
        confidence_.relabel(k);
        for (auto& c : components_) c->relabel(k);
      }
    }
    last_estimate_ = estimate;

    const SymmetryGroup<Scalar>* twins = twins_to_turn_about();
    const auto view = expected_view_point(cylinder_, camera.current);
    if (view) {
      const int center_tile = cylinder_.tile_at(view->theta, clamp_to_band(cylinder_, view->z));
      filter_.update(camera, model_, perceived, center_tile, rng_, twins);
      confidence_.update(filter_.particles(), view->theta);
    } else {
      filter_.predict(camera, rng_, twins);
      filter_.clear_measurement();
    }
    cycles_since_measurement_ = filter_.has_measurement() ? 0 : std::min(cycles_since_measurement_ + 1, kLongAgo);
    reorient::region_fractions(cylinder_, filter_.particles(), regions_, fractions_);

    for (auto& c : components_) c->observe(cylinder_, model_, perceived);
    rejected_ = 0;
    if (trust != PoseTrust::none)
      for (const auto& [tile, histogram] : perceived) {
        if (refused(tile, histogram, trust)) {
          ++rejected_;
          continue;
        }
        model_.update(tile, histogram);
      }

    SymmetryEvidence<Scalar>& own = evidences_[0];
    own.confidence.assign(confidence_.confidences().begin(), confidence_.confidences().end());
    own.available = view.has_value() && trained_fraction() >= params_.min_trained_fraction &&
                          cycles_since_measurement_ < params_.confidence.average_cycles;
    for (const auto& c : components_) own.available = own.available && c->evidence_open();
    own.landmark.clear();
    for (std::size_t i = 0; i < regions_.size(); ++i)
      if (fractions_[i] >= params_.landmark_fraction && fractions_[i] > Scalar(0)) {
        own.landmark = regions_[i].label;
        break;
      }
    std::size_t next = 1;
    for (const auto& c : components_)
      if (const SymmetryEvidence<Scalar>* e = c->own_evidence()) evidences_[next++] = *e;
    return own;
  }
  /// The frame learnt (`pose_trusted`) as one whose pose the caller knows, or not learnt.
  const SymmetryEvidence<Scalar>& update(const Perceived& perceived, const CameraMotion<Scalar>& camera,
                                         const Pose2<Scalar>& estimate, bool pose_trusted) {
    return update(perceived, camera, estimate, pose_trusted ? PoseTrust::caller : PoseTrust::none);
  }

  /// Every evidence the last update produced, to be fused with combine(): the view confidences first
  /// (= last_evidence()), then the own evidence of each component that has one, in the components'
  /// order. Callers fuse this list and need not know which components exist.
  const std::vector<SymmetryEvidence<Scalar>>& evidences() const { return evidences_; }

  /// SymmetryBreakingFeature: the last update's evidence, re-indexed to the twins of `estimate` — the
  /// confidences belong to the orbit, so for an estimate nearest to the last one's k-th twin, c_m is the
  /// last c_{m+k}. Neutral and unavailable before the first update.
  SymmetryEvidence<Scalar> evidence(const SymmetryGroup<Scalar>& group, const Pose2<Scalar>& estimate) const {
    REORIENT_CHECK(group.order() == group_.order(), "RoomAwareness::evidence: group of order ", group.order(),
                   ", the feature was built for order ", group_.order());
    SymmetryEvidence<Scalar> out = evidences_[0];
    if (last_estimate_) reindex_to_twin(out.confidence, group_.closest_element(*last_estimate_, estimate, metric_));
    return out;
  }

  /// Hysteresis (§3.6.1): the behaviour calls this after acting on the confidences.
  /// The view filter alone for one frame, measured by a given table of tile distances instead of the
  /// perceived histograms — the artificial ideal measurement of thesis §4.2.5 (ideal_distances, eq.
  /// 3.24) — or, with none, moved only (a frame without a view of the wall). The particles move, are
  /// weighed and resampled as in update(), with the feature's own random stream; confidences, regions
  /// and background are left alone. For evaluating the filter offline (reorient replay --measurement).
  void update_view_only(const CameraMotion<Scalar>& camera, const std::vector<Scalar>* tile_distances) {
    camera.validate();
    const SymmetryGroup<Scalar>* twins = twins_to_turn_about();
    if (tile_distances) {
      filter_.update(camera, *tile_distances, rng_, twins);
    } else {
      filter_.predict(camera, rng_, twins);
      filter_.clear_measurement();
    }
  }

  void reset_confidences() {
    confidence_.reset();
    evidences_[0].confidence.assign(evidences_[0].confidence.size(), Scalar(0));
    for (auto& c : components_) c->reset();
  }

  /// Replaces the background model (e.g. one loaded with BackgroundModel::load); tiles must match.
  void set_model(BackgroundModel<Scalar> model) {
    check_model(cylinder_, model);
    model_ = std::move(model);
  }

  /// Fraction of the wall's tiles seen at least once.
  Scalar trained_fraction() const {
    int seen = 0;
    for (int t = 0; t < model_.tiles(); ++t) seen += model_.seen(t) ? 1 : 0;
    return Scalar(seen) / Scalar(model_.tiles());
  }

  const SymmetryEvidence<Scalar>& last_evidence() const { return evidences_[0]; }
  /// The component of type C (e.g. TwinContrastMonitor<Scalar>, for κ̄ and D_m), or nullptr when the
  /// params do not switch it on.
  template <class C>
  const C* component() const {
    for (const auto& c : components_)
      if (const auto* found = dynamic_cast<const C*>(c.get())) return found;
    return nullptr;
  }
  /// Perceived tiles the last update did not learn because a component refused them.
  int rejected_tiles() const { return rejected_; }
  const BackgroundModel<Scalar>& model() const { return model_; }
  /// Mutable for pausing training (set_training) and the like.
  BackgroundModel<Scalar>& model() { return model_; }
  const ViewDirectionFilter<Scalar>& filter() const { return filter_; }
  ViewDirectionFilter<Scalar>& filter() { return filter_; }
  const ViewConfidence<Scalar>& confidence() const { return confidence_; }
  const std::vector<ViewRegion>& regions() const { return regions_; }
  /// Goal confidences of the last update, one per region (§3.6.2).
  const std::vector<Scalar>& region_fractions() const { return fractions_; }
  const Cylinder<Scalar>& cylinder() const { return cylinder_; }
  const SymmetryGroup<Scalar>& group() const { return group_; }
  const RoomAwarenessParams<Scalar>& params() const { return params_; }

 private:
  bool refused(int tile, const ColourHistogram<Scalar>& h, PoseTrust trust) const {
    for (const auto& c : components_)
      if (c->refuses(model_, tile, h, trust)) return true;
    return false;
  }

  static const RoomAwarenessParams<Scalar>& checked(const RoomAwarenessParams<Scalar>& p,
                                                    const SymmetryGroup<Scalar>& group) {
    p.validate();
    REORIENT_CHECK(p.cylinder.columns % group.order() == 0, "RoomAwareness: ", p.cylinder.columns,
                   " cylinder columns cannot follow the map's ", group.order(), "-fold rotation; choose a multiple of ",
                   group.order());
    const Scalar off = (p.cylinder.center - group.center()).norm();
    REORIENT_CHECK(off <= Scalar(1e-3), "RoomAwareness: the cylinder centre (", p.cylinder.center.x(), ", ",
                   p.cylinder.center.y(), ") must be the symmetry centre (", group.center().x(), ", ",
                   group.center().y(), "): the room's twins are rotations about it");
    return p;
  }

  SymmetryGroup<Scalar> group_;
  RoomAwarenessParams<Scalar> params_;
  Cylinder<Scalar> cylinder_;
  BackgroundModel<Scalar> model_;
  ViewDirectionFilter<Scalar> filter_;
  ViewConfidence<Scalar> confidence_;
  std::vector<ViewRegion> regions_;
  std::vector<Scalar> fractions_;
  std::mt19937 rng_;
  PoseMetric<Scalar> metric_{};
  std::optional<Pose2<Scalar>> last_estimate_;
  RoomAwarenessComponentList<Scalar> components_;
  /// The group F^R turns the twin cameras by, when a component asks for it.
  const SymmetryGroup<Scalar>* twins_to_turn_about() const { return turns_about_twins_ ? &group_ : nullptr; }
  bool turns_about_twins_{false};  ///< some component asks for the twin-aware F^R (fixed at construction)
  /// evidences()[0] is the view confidences' evidence (last_evidence()); the rest the components'.
  std::vector<SymmetryEvidence<Scalar>> evidences_;
  int rejected_{0};
  static constexpr int kLongAgo = 1 << 30;
  int cycles_since_measurement_{kLongAgo};
};

using RoomAwarenessd = RoomAwareness<double>;
using RoomAwarenessf = RoomAwareness<float>;

}  // namespace reorient
