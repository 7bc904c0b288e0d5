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

namespace reorient {

/// The pause has no parameters of its own (it uses the controller's margin): its section's presence
/// switches it on.
template <class Scalar>
struct AmbiguityPauseParams {
  void validate() const {}
  bool operator==(const AmbiguityPauseParams&) const { return true; }
};

}  // namespace reorient
