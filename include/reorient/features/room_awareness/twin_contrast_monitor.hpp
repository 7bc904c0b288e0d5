#pragma once
/// @file
/// TwinContrastMonitor: an addition to the thesis' room-awareness, a component of RoomAwareness
/// (RoomAwarenessParams::components; absent = the thesis, which has no such check).
///
/// Each frame it computes the twin distances D_m and the contrast κ of twin_contrast.hpp and keeps
/// κ̄, the mean of κ over the confidence's average_cycles frames (frames without a contrast count 0).
/// Three optional parts act on them:
///
/// * the gate (`gate`): the room-awareness' evidence is available only while κ̄ reaches `open_at`, and
///   stays so until κ̄ falls below half of it, so that it does not flicker while the head sweeps across
///   parts of the hall of varying contrast. Guards against halls that look alike from the twins, where
///   the view confidences would confirm any estimate.
/// * the contrast evidence (`evidence`): D̄_m, an exponential average over about average_cycles frames
///   of the twin distances (frames with a twin unmeasured leave it unchanged), becomes
///   c_m ∝ exp(−(D̄_m − min D̄) / T) — a direct comparison of the perception with the model under each
///   twin, next to the view filter's. It is available only while the gate is open (or there is no gate):
///   where the hall does not tell the twins apart, the small differences left in D̄ are noise and the
///   training history, not evidence.
///
/// * truncation (`tile_outliers`): each perceived tile's term of D_m counts at most `max_distance`, for
///   the gate's κ and the evidence alike. The mean of eq. 3.21 over the view lets one tile that is far
///   from its model — a person before the wall, or a model tile learnt while one stood there — and
///   happens to match the twin's tile outvote every other tile of the view.
///
/// Indexing follows the estimate: when the estimate moves to its k-th twin, relabel(k) re-indexes D̄.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/background_model.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/distances.hpp"
#include "reorient/features/room_awareness/room_awareness_component.hpp"
#include "reorient/features/room_awareness/twin_contrast.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"

namespace reorient {

/// The gate on the room-awareness' evidence.
template <class Scalar>
struct TwinContrastGateParams {
  /// — (0, 1]: κ̄ at which the gate opens; it closes below open_at / 2.
  Scalar open_at{0.2};

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(open_at) && open_at > Scalar(0) && open_at <= Scalar(1),
                   "TwinContrastGateParams: open_at must be in (0, 1], got ", open_at);
  }
  bool operator==(const TwinContrastGateParams& o) const { return open_at == o.open_at; }
};

/// The twin distances' own verdict, fused next to the view confidences.
template <class Scalar>
struct ContrastEvidenceParams {
  /// SSD units (eq. 3.21), > 0: temperature T of c_m ∝ exp(−D̄_m / T).
  Scalar temperature{0.05};

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(temperature) && temperature > Scalar(0),
                   "ContrastEvidenceParams: temperature must be finite and > 0, got ", temperature);
  }
  bool operator==(const ContrastEvidenceParams& o) const { return temperature == o.temperature; }
};

/// Truncated twin distances (twin_distances): one tile's term counts at most `max_distance`, so that a
/// tile that matches no model — something in front of the wall now, or while it was trained — cannot
/// outvote the rest of the view.
template <class Scalar>
struct TileOutlierParams {
  /// SSD units (eq. 3.21), > 0: the most one tile's distance counts. Another part of a hall is typically
  /// 0.1–1 away (docs/room-awareness.md); beyond that a tile only says "not this".
  Scalar max_distance{0.5};

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(max_distance) && max_distance > Scalar(0),
                   "TileOutlierParams: max_distance must be finite and > 0, got ", max_distance);
  }
  bool operator==(const TileOutlierParams& o) const { return max_distance == o.max_distance; }
};

template <class Scalar>
class TwinContrastMonitor;

template <class Scalar>
struct TwinContrastParams {
  using Component = TwinContrastMonitor<Scalar>;
  int min_tiles{3};       ///< perceived tiles a frame needs for a contrast, ≥ 1
  Scalar floor{0.2};      ///< τ of the contrast, in the SSD units of eq. 3.21, ≥ 0
  std::optional<TwinContrastGateParams<Scalar>> gate;     ///< absent: the evidence is never held back
  std::optional<ContrastEvidenceParams<Scalar>> evidence;  ///< absent: no contrast evidence
  std::optional<TileOutlierParams<Scalar>> tile_outliers;  ///< absent: every perceived tile counts

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(min_tiles >= 1, "TwinContrastParams: min_tiles must be >= 1, got ", min_tiles);
    REORIENT_CHECK(isfinite(floor) && floor >= Scalar(0), "TwinContrastParams: floor must be finite and >= 0, got ",
                   floor);
    if (gate) gate->validate();
    if (evidence) evidence->validate();
    if (tile_outliers) tile_outliers->validate();
  }
  bool operator==(const TwinContrastParams& o) const {
    return min_tiles == o.min_tiles && floor == o.floor && gate == o.gate && evidence == o.evidence &&
           tile_outliers == o.tile_outliers;
  }
};

template <class Scalar>
class TwinContrastMonitor : public ComponentBase<TwinContrastMonitor<Scalar>, Scalar> {
 public:
  /// `order` n of the symmetry group, `average_cycles` of the view confidence (≥ 1), `distance` the view
  /// filter's (its unseen-tile rule scores unseen rotated tiles).
  TwinContrastMonitor(const TwinContrastParams<Scalar>& params, int order, int average_cycles,
                      const ViewDistanceParams<Scalar>& distance)
      : params_(params), order_(order), average_cycles_(average_cycles), distance_(distance), evidence_(order) {
    params_.validate();
    REORIENT_CHECK(average_cycles >= 1, "TwinContrastMonitor: average_cycles must be >= 1, got ", average_cycles);
    history_.assign(static_cast<std::size_t>(average_cycles), Scalar(0));
    evidence_.set_neutral(order_);
  }
  TwinContrastMonitor(const TwinContrastParams<Scalar>& params, const RoomAwarenessContext<Scalar>& c)
      : TwinContrastMonitor(params, c.group.order(), c.confidence.average_cycles, c.filter.distance) {}

  /// One frame's perception, labelled by the estimate's projection, against the model.
  void observe(const Cylinder<Scalar>& cylinder, const BackgroundModel<Scalar>& model,
               const PerceivedTiles<Scalar>& perceived) override {
    reorient::twin_distances(cylinder, model, perceived, order_, distance_, params_.min_tiles, distances_,
                             params_.tile_outliers ? params_.tile_outliers->max_distance
                                                   : std::numeric_limits<Scalar>::infinity());
    const Scalar k = reorient::twin_contrast(distances_, params_.floor);
    history_[next_] = k;
    next_ = (next_ + 1) % history_.size();
    Scalar sum(0);
    for (const Scalar v : history_) sum += v;
    contrast_ = sum / Scalar(history_.size());
    if (params_.gate) {
      const Scalar open_at = params_.gate->open_at;
      open_ = contrast_ >= open_at || (open_ && contrast_ >= open_at / Scalar(2));
    }
    if (params_.evidence) update_evidence();
  }

  /// Whether the room-awareness' evidence may be available (always, without a gate).
  bool open() const { return !params_.gate || open_; }
  bool evidence_open() const override { return open(); }

  /// The contrast evidence of the last update, indexed like the view confidences; unavailable without
  /// the `evidence` part, before a frame with a distance for every twin, after reset(), and while the
  /// gate is closed.
  const SymmetryEvidence<Scalar>& evidence() const { return evidence_; }
  const SymmetryEvidence<Scalar>* own_evidence() const override { return params_.evidence ? &evidence_ : nullptr; }

  /// Hysteresis (§3.6.1), with the view confidences: the averaged distances start over.
  void reset() override {
    mean_distances_.clear();
    evidence_.set_neutral(order_);
  }

  /// The estimate jumped to its k-th twin: distance m of the old frame is distance m − k of the new one.
  void relabel(int k) override { reindex_to_twin(mean_distances_, k); }

  /// κ̄ (0 before the first frame).
  Scalar contrast() const { return contrast_; }
  /// The last frame's D_m (+∞ where too few tiles matched).
  const std::vector<Scalar>& distances() const { return distances_; }
  const TwinContrastParams<Scalar>& params() const { return params_; }

 private:
  void update_evidence() {
    bool finite = true;
    for (const Scalar d : distances_) finite = finite && d < std::numeric_limits<Scalar>::infinity();
    if (finite) {
      if (mean_distances_.empty()) {
        mean_distances_ = distances_;
      } else {
        const Scalar a = Scalar(1) / Scalar(average_cycles_);
        for (int m = 0; m < order_; ++m)
          mean_distances_[static_cast<std::size_t>(m)] +=
              a * (distances_[static_cast<std::size_t>(m)] - mean_distances_[static_cast<std::size_t>(m)]);
      }
    }
    if (mean_distances_.empty()) {
      evidence_.set_neutral(order_);
      return;
    }
    const Scalar T = params_.evidence->temperature;
    const Scalar lo = *std::min_element(mean_distances_.begin(), mean_distances_.end());
    evidence_.confidence.resize(static_cast<std::size_t>(order_));
    Scalar sum(0);
    for (int m = 0; m < order_; ++m) {
      using std::exp;
      const Scalar w = exp(-(mean_distances_[static_cast<std::size_t>(m)] - lo) / T);
      evidence_.confidence[static_cast<std::size_t>(m)] = w;
      sum += w;
    }
    for (auto& c : evidence_.confidence) c /= sum;
    evidence_.available = open();
  }

  TwinContrastParams<Scalar> params_;
  int order_;
  int average_cycles_;
  ViewDistanceParams<Scalar> distance_;
  std::vector<Scalar> distances_;
  std::vector<Scalar> mean_distances_;
  std::vector<Scalar> history_;
  std::size_t next_{0};
  Scalar contrast_{0};
  bool open_{false};
  SymmetryEvidence<Scalar> evidence_;
};

}  // namespace reorient
