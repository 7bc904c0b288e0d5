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
///  4. only if the caller says the pose is trusted, the perceived histograms train the model — after
///     the measurement, so that a frame is never compared with itself;
///  5. the evidence: the smoothed view confidences, available when enough of the wall is trained
///     (min_trained_fraction), the filter measured within the averaging window and the camera is inside
///     the cylinder; the landmark is the region holding at least landmark_fraction of the weight.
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
#include "reorient/features/room_awareness/twin_contrast.hpp"
#include "reorient/features/room_awareness/view_confidence.hpp"
#include "reorient/features/room_awareness/view_filter.hpp"
#include "reorient/features/room_awareness/view_motion_models.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/geometry/pose_metric.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace reorient {

template <class Scalar>
struct RoomAwarenessParams {
  CylinderParams<Scalar> cylinder{};          ///< the wall (thesis: r = 4 m, 2 × 26 tiles)
  int model_window{50};                       ///< cycles, N of eq. 3.16–3.17
  ViewFilterParams<Scalar> filter{};          ///< defaults = the thesis' final configuration (§4.3)
  ViewConfidenceParams<Scalar> confidence{};  ///< window and moving average
  Scalar min_trained_fraction{0.5};           ///< fraction of tiles seen at least once before evidence is available
  Scalar landmark_fraction{0.5};              ///< weight fraction in a region to report it as the landmark in view
  bool twin_aware_motion{true};               ///< F^R about the twin camera nearest each particle (ViewMotion::apply)
  std::uint32_t seed{20121212};               ///< the feature's RNG (motion noise, resampling, injection)
  /// Evidence is available only while the twin contrast (twin_contrast.hpp), averaged over the
  /// confidence's average_cycles, reaches this (and until it falls below half of it again), in [0, 1];
  /// 0 disables the check (the thesis has none).
  /// Guards against halls that look alike from the twins, where the view confidences would confirm any
  /// estimate.
  Scalar min_twin_contrast{0};
  int min_contrast_tiles{3};  ///< perceived tiles a frame needs for a contrast, ≥ 1
  Scalar contrast_floor{0.2};  ///< τ of the contrast, in the SSD units of eq. 3.21, ≥ 0
  /// Temperature T of the contrast evidence (contrast_evidence()), in SSD units; 0 disables it. The twin
  /// distances, averaged over average_cycles, become c_m ∝ exp(−D̄_m / T): a direct comparison of the
  /// perception with the model under each twin, next to the view filter's.
  Scalar contrast_evidence_temperature{0};
  /// Training rejects a perceived histogram whose SSD (eq. 3.21) to an established tile's model exceeds
  /// this, in SSD units; 0 disables the check (the thesis learns every trusted frame, eq. 3.16–3.17). A
  /// pose that is wrong maps the view onto tiles that already hold another part of the hall; a right pose
  /// sees what the tile holds, up to lighting (SSD ≈ 0.001–0.07 in the simulated halls, against 0.2–1 for
  /// another part). "Established": seen at least training_outlier_min_count times.
  Scalar training_outlier_distance{0};
  int training_outlier_min_count{10};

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
    REORIENT_CHECK(isfinite(min_twin_contrast) && min_twin_contrast >= Scalar(0) && min_twin_contrast <= Scalar(1),
                   "RoomAwarenessParams: min_twin_contrast must be in [0, 1], got ", min_twin_contrast);
    REORIENT_CHECK(isfinite(contrast_floor) && contrast_floor >= Scalar(0),
                   "RoomAwarenessParams: contrast_floor must be finite and >= 0, got ", contrast_floor);
    REORIENT_CHECK(isfinite(contrast_evidence_temperature) && contrast_evidence_temperature >= Scalar(0),
                   "RoomAwarenessParams: contrast_evidence_temperature must be finite and >= 0, got ",
                   contrast_evidence_temperature);
    REORIENT_CHECK(isfinite(training_outlier_distance) && training_outlier_distance >= Scalar(0),
                   "RoomAwarenessParams: training_outlier_distance must be finite and >= 0, got ",
                   training_outlier_distance);
    REORIENT_CHECK(training_outlier_min_count >= 1,
                   "RoomAwarenessParams: training_outlier_min_count must be >= 1, got ", training_outlier_min_count);
    REORIENT_CHECK(min_contrast_tiles >= 1, "RoomAwarenessParams: min_contrast_tiles must be >= 1, got ",
                   min_contrast_tiles);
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
        evidence_(group.order()),
        rng_(params_.seed) {
    check_regions(cylinder_, regions_);
    fractions_.assign(regions_.size(), Scalar(0));
    contrast_evidence_.set_neutral(group_.order());
  }

  /// One frame (see the file comment). Returns the evidence for `estimate`'s twins, valid until the next
  /// call. Throws InvalidArgument for a bad camera view or perceived tile, before changing any state.
  const SymmetryEvidence<Scalar>& update(const Perceived& perceived, const CameraMotion<Scalar>& camera,
                                         const Pose2<Scalar>& estimate, bool pose_trusted) {
    camera.validate();
    check_perceived(cylinder_, perceived);
    if (last_estimate_) {
      const int k = group_.closest_element(*last_estimate_, estimate, metric_);
      if (k != 0) {
        confidence_.relabel(k);
        relabel_distances(k);
      }
    }
    last_estimate_ = estimate;

    const SymmetryGroup<Scalar>* twins = params_.twin_aware_motion ? &group_ : nullptr;
    const auto view = expected_view_point(cylinder_, camera.current);
    if (view) {
      const int centre_tile = cylinder_.tile_at(view->theta, clamp_to_band(cylinder_, view->z));
      filter_.update(camera, model_, perceived, centre_tile, rng_, twins);
      confidence_.update(filter_.particles(), view->theta);
    } else {
      filter_.predict(camera, rng_, twins);
      filter_.clear_measurement();
    }
    cycles_since_measurement_ = filter_.has_measurement() ? 0 : std::min(cycles_since_measurement_ + 1, kLongAgo);
    reorient::region_fractions(cylinder_, filter_.particles(), regions_, fractions_);

    update_contrast(perceived);
    rejected_ = 0;
    if (pose_trusted)
      for (const auto& [tile, histogram] : perceived) {
        if (contradicts_model(tile, histogram)) {
          ++rejected_;
          continue;
        }
        model_.update(tile, histogram);
      }

    evidence_.confidence.assign(confidence_.confidences().begin(), confidence_.confidences().end());
    evidence_.available = view.has_value() && trained_fraction() >= params_.min_trained_fraction &&
                          cycles_since_measurement_ < params_.confidence.average_cycles &&
                          contrast_open();
    evidence_.landmark.clear();
    for (std::size_t i = 0; i < regions_.size(); ++i)
      if (fractions_[i] >= params_.landmark_fraction && fractions_[i] > Scalar(0)) {
        evidence_.landmark = regions_[i].label;
        break;
      }
    return evidence_;
  }

  /// SymmetryBreakingFeature: the last update's evidence, re-indexed to the twins of `estimate` — the
  /// confidences belong to the orbit, so for an estimate nearest to the last one's k-th twin, c_m is the
  /// last c_{m+k}. Neutral and unavailable before the first update.
  SymmetryEvidence<Scalar> evidence(const SymmetryGroup<Scalar>& group, const Pose2<Scalar>& estimate) const {
    REORIENT_CHECK(group.order() == group_.order(), "RoomAwareness::evidence: group of order ", group.order(),
                   ", the feature was built for order ", group_.order());
    SymmetryEvidence<Scalar> out = evidence_;
    if (!last_estimate_) return out;
    const int n = group_.order();
    const int k = group_.closest_element(*last_estimate_, estimate, metric_);
    for (int m = 0; m < n; ++m)
      out.confidence[static_cast<std::size_t>(m)] = evidence_.confidence[static_cast<std::size_t>((m + k) % n)];
    return out;
  }

  /// Hysteresis (§3.6.1): the behaviour calls this after acting on the confidences.
  void reset_confidences() {
    confidence_.reset();
    evidence_.confidence.assign(evidence_.confidence.size(), Scalar(0));
    mean_distances_.clear();
    contrast_evidence_.set_neutral(group_.order());
  }

  /// The contrast evidence of the last update (params.contrast_evidence_temperature > 0): c_m ∝
  /// exp(−(D̄_m − min D̄) / T) over the averaged twin distances, indexed like last_evidence(); unavailable
  /// when disabled, before a frame with a distance for every twin, after reset_confidences(), and while
  /// the averaged contrast is below min_twin_contrast.
  const SymmetryEvidence<Scalar>& contrast_evidence() const { return contrast_evidence_; }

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

  const SymmetryEvidence<Scalar>& last_evidence() const { return evidence_; }
  /// The twin contrast κ averaged over the last average_cycles frames (0 before the first frame), and
  /// the last frame's twin distances D_m (twin_contrast.hpp).
  Scalar twin_contrast() const { return contrast_; }
  /// Perceived tiles the last update did not learn because they contradicted the model
  /// (training_outlier_distance).
  int rejected_tiles() const { return rejected_; }
  const std::vector<Scalar>& twin_distances() const { return twin_distances_; }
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
  SymmetryEvidence<Scalar> evidence_;
  std::mt19937 rng_;
  PoseMetric<Scalar> metric_{};
  std::optional<Pose2<Scalar>> last_estimate_;
  // κ of the frame into a moving average over average_cycles (frames without a contrast count as 0).
  void update_contrast(const Perceived& perceived) {
    const int n = group_.order();
    reorient::twin_distances(cylinder_, model_, perceived, n, params_.filter.distance, params_.min_contrast_tiles,
                             twin_distances_);
    const Scalar k = reorient::twin_contrast(twin_distances_, params_.contrast_floor);
    const std::size_t window = static_cast<std::size_t>(params_.confidence.average_cycles);
    if (contrast_history_.size() != window) contrast_history_.assign(window, Scalar(0));
    contrast_history_[contrast_next_] = k;
    contrast_next_ = (contrast_next_ + 1) % window;
    Scalar sum(0);
    for (const Scalar v : contrast_history_) sum += v;
    contrast_ = sum / Scalar(window);
    // Hysteresis: the gate opens at min_twin_contrast and closes only below half of it, so that the
    // evidence does not flicker while the head sweeps across parts of the hall of varying contrast.
    const Scalar open_at = params_.min_twin_contrast;
    gate_open_ = open_at <= Scalar(0) || contrast_ >= open_at || (gate_open_ && contrast_ >= open_at / Scalar(2));
    update_contrast_evidence();
  }

  bool contradicts_model(int tile, const ColourHistogram<Scalar>& h) const {
    const Scalar limit = params_.training_outlier_distance;
    return limit > Scalar(0) && model_.count(tile) >= params_.training_outlier_min_count &&
           ssd_distance(model_.mean(tile), h) > limit;
  }

  bool contrast_open() const { return params_.min_twin_contrast <= Scalar(0) || gate_open_; }

  // D̄_m: exponential average over about average_cycles frames of the twin distances; frames with a twin
  // unmeasured (+∞) leave it unchanged.
  void update_contrast_evidence() {
    const Scalar T = params_.contrast_evidence_temperature;
    const int n = group_.order();
    if (!(T > Scalar(0))) return;
    bool finite = true;
    for (const Scalar d : twin_distances_) finite = finite && d < std::numeric_limits<Scalar>::infinity();
    if (finite) {
      if (mean_distances_.empty()) {
        mean_distances_ = twin_distances_;
      } else {
        const Scalar a = Scalar(1) / Scalar(params_.confidence.average_cycles);
        for (int m = 0; m < n; ++m)
          mean_distances_[static_cast<std::size_t>(m)] +=
              a * (twin_distances_[static_cast<std::size_t>(m)] - mean_distances_[static_cast<std::size_t>(m)]);
      }
    }
    if (mean_distances_.empty()) {
      contrast_evidence_.set_neutral(n);
      return;
    }
    const Scalar lo = *std::min_element(mean_distances_.begin(), mean_distances_.end());
    contrast_evidence_.confidence.resize(static_cast<std::size_t>(n));
    Scalar sum(0);
    for (int m = 0; m < n; ++m) {
      using std::exp;
      const Scalar w = exp(-(mean_distances_[static_cast<std::size_t>(m)] - lo) / T);
      contrast_evidence_.confidence[static_cast<std::size_t>(m)] = w;
      sum += w;
    }
    for (auto& c : contrast_evidence_.confidence) c /= sum;
    // The same gate as the view confidences': where the hall does not tell the twins apart, the small
    // differences left in D̄ are noise and the training history, not evidence.
    contrast_evidence_.available = contrast_open();
  }

  // The estimate jumped to its k-th twin: distance m of the old frame is distance m − k of the new one.
  void relabel_distances(int k) {
    if (mean_distances_.empty()) return;
    const int n = group_.order();
    std::vector<Scalar> old = mean_distances_;
    for (int m = 0; m < n; ++m)
      mean_distances_[static_cast<std::size_t>(m)] = old[static_cast<std::size_t>((m + k) % n)];
  }

  std::vector<Scalar> twin_distances_;
  std::vector<Scalar> mean_distances_;
  SymmetryEvidence<Scalar> contrast_evidence_;
  std::vector<Scalar> contrast_history_;
  std::size_t contrast_next_{0};
  Scalar contrast_{0};
  bool gate_open_{false};
  int rejected_{0};
  static constexpr int kLongAgo = 1 << 30;
  int cycles_since_measurement_{kLongAgo};
};

using RoomAwarenessd = RoomAwareness<double>;
using RoomAwarenessf = RoomAwareness<float>;

}  // namespace reorient
