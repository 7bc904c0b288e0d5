#pragma once
/// @file
/// EstablishedTilesOnly: an addition to the thesis' background training in play (§3.4.3, eq.
/// 3.16–3.17), a component of RoomAwareness (RoomAwarenessParams::components; absent = the thesis,
/// which learns a frame the behaviour trusts exactly as one the caller vouches for).
///
/// In play the pose a frame is learnt at is the localization's. A robot carried onto a twin without
/// knowing it stands where its training never looked and takes the view for the tiles of the twin's
/// place: where those were never learnt, learning them from the wrong pose makes the wrong pose explain
/// the next view better, frame after frame (docs/experiments.md, "What the kidnapped robot's failures
/// are"). With this component a frame the behaviour trusts (PoseTrust::behaviour) only refines tiles
/// seen at least `min_count` times; new tiles are established only while the caller vouches for the
/// pose (PoseTrust::caller: the training phase). Since a tile below `min_count` can then only grow in
/// the training phase, "established" means established by it. The model's counts stop at its window N,
/// so a `min_count` above N asks for N.

#include <algorithm>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/background_model.hpp"
#include "reorient/features/room_awareness/colour_histogram.hpp"
#include "reorient/features/room_awareness/room_awareness_component.hpp"

namespace reorient {

template <class Scalar>
class EstablishedTilesOnly;

template <class Scalar>
struct EstablishedTilesOnlyParams {
  using Component = EstablishedTilesOnly<Scalar>;
  int min_count{1};  ///< sightings in the training phase that let play refine a tile, ≥ 1

  void validate() const {
    REORIENT_CHECK(min_count >= 1, "EstablishedTilesOnlyParams: min_count must be >= 1, got ", min_count);
  }
  bool operator==(const EstablishedTilesOnlyParams& o) const { return min_count == o.min_count; }
};

template <class Scalar>
class EstablishedTilesOnly : public ComponentBase<EstablishedTilesOnly<Scalar>, Scalar> {
 public:
  explicit EstablishedTilesOnly(const EstablishedTilesOnlyParams<Scalar>& params) : params_(params) {
    params_.validate();
  }
  EstablishedTilesOnly(const EstablishedTilesOnlyParams<Scalar>& params, const RoomAwarenessContext<Scalar>&)
      : EstablishedTilesOnly(params) {}

  bool refuses(const BackgroundModel<Scalar>& model, int tile, const ColourHistogram<Scalar>&,
               PoseTrust trust) const override {
    return trust == PoseTrust::behaviour && model.count(tile) < std::min(params_.min_count, model.window());
  }

  const EstablishedTilesOnlyParams<Scalar>& params() const { return params_; }

 private:
  EstablishedTilesOnlyParams<Scalar> params_;
};

}  // namespace reorient
