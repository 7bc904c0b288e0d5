#pragma once
/// @file
/// TrainingGuard: an addition to the thesis' background training (eq. 3.16–3.17), a component of
/// RoomAwareness (RoomAwarenessParams::components; absent = the thesis, which learns every perceived
/// tile of every trusted frame).
///
/// A pose that is wrong without the robot knowing it (kidnapped onto a twin) maps the view onto tiles
/// that already hold another part of the hall, and training would overwrite the hall it has learnt.
/// The guard refuses a perceived histogram whose SSD (eq. 3.21) to an established tile's mean exceeds
/// `max_distance`: a right pose sees what the tile holds, up to lighting (SSD ≈ 0.001–0.07 in the
/// simulated halls), another part of the hall is 0.2–1 away. "Established": seen at least `min_count`
/// times, so that the first sightings of a tile always train.

#include <cmath>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/background_model.hpp"
#include "reorient/features/room_awareness/colour_histogram.hpp"
#include "reorient/features/room_awareness/distances.hpp"
#include "reorient/features/room_awareness/room_awareness_component.hpp"

namespace reorient {

template <class Scalar>
class TrainingGuard;

template <class Scalar>
struct TrainingGuardParams {
  using Component = TrainingGuard<Scalar>;
  Scalar max_distance{0.15};  ///< SSD units, > 0
  int min_count{10};          ///< sightings that make a tile established, ≥ 1

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(max_distance) && max_distance > Scalar(0),
                   "TrainingGuardParams: max_distance must be finite and > 0, got ", max_distance);
    REORIENT_CHECK(min_count >= 1, "TrainingGuardParams: min_count must be >= 1, got ", min_count);
  }
  bool operator==(const TrainingGuardParams& o) const {
    return max_distance == o.max_distance && min_count == o.min_count;
  }
};

template <class Scalar>
class TrainingGuard : public ComponentBase<TrainingGuard<Scalar>, Scalar> {
 public:
  explicit TrainingGuard(const TrainingGuardParams<Scalar>& params) : params_(params) { params_.validate(); }
  TrainingGuard(const TrainingGuardParams<Scalar>& params, const RoomAwarenessContext<Scalar>&) : TrainingGuard(params) {}

  /// Whether training `tile` with `h` would contradict what the model established there.
  bool refuses(const BackgroundModel<Scalar>& model, int tile, const ColourHistogram<Scalar>& h,
               PoseTrust) const override {
    return model.count(tile) >= params_.min_count && ssd_distance(model.mean(tile), h) > params_.max_distance;
  }

  const TrainingGuardParams<Scalar>& params() const { return params_; }

 private:
  TrainingGuardParams<Scalar> params_;
};

}  // namespace reorient
