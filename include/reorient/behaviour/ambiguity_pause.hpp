#pragma once
/// @file
/// The ambiguity pause: an addition to the thesis' training policy, a component of the
/// ReorientationController (ReorientationControllerParams::ambiguity_pause; absent = the thesis).
///
/// The thesis trains the background whenever the robot is up, in play and well localized (§3.4.3). A
/// robot standing on the wrong twin then learns the wrong background, and the evidence that would have
/// flipped it fades — the cause of the thesis' failed trials (§4.3). With this component, training also
/// pauses (TrainingPause::ambiguous) while the fused evidence does not favour the estimate by the
/// controller's margin: c_0 < max_{m≠0} c_m + margin, judged on the last available evidence while none
/// is available.
///
/// Its `silence` component bounds how long a verdict stands in for unavailable evidence. Without it, the
/// last available verdict stands for as long as the feature is silent, and with none since the last
/// command or reset the robot trains on pose trust alone. So a robot carried to the twin while its gate
/// is shut trains on the wrong twin, blind, and its model comes to agree with the wrong estimate
/// (docs/experiments.md). With it, silent evidence trains only within `after_s` of the last available
/// verdict (one for the pose), and not at all before the first: an autonomous robot trains on evidence,
/// and a model bootstraps in a phase whose pose the caller trusts (LocalizationFrame::pose_trusted).

#include <cmath>
#include <optional>

#include "reorient/error.hpp"

namespace reorient {

/// How long the last available verdict stands in for silent evidence.
template <class Scalar>
struct SilenceParams {
  /// s, ≥ 0 and finite: silent evidence trains only this long after the last available verdict
  /// (default: the controller's default settle_s).
  Scalar after_s{Scalar(1)};

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(after_s) && after_s >= Scalar(0),
                   "SilenceParams: after_s must be finite and >= 0 s, got ", after_s);
  }
  bool operator==(const SilenceParams& o) const { return after_s == o.after_s; }
};

/// The pause uses the controller's margin; its section's presence switches it on.
template <class Scalar>
struct AmbiguityPauseParams {
  /// Silent evidence trains only within after_s of the last verdict, never before the first. Absent, the
  /// last verdict stands while the evidence is silent, and with none the robot trains on pose trust.
  std::optional<SilenceParams<Scalar>> silence;

  void validate() const {
    if (silence) silence->validate();
  }
  bool operator==(const AmbiguityPauseParams& o) const { return silence == o.silence; }
};

}  // namespace reorient
