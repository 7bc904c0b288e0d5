#pragma once
/// @file
/// Streaks through silence: an addition to the controller's command rules, a component of the
/// ReorientationController's parameters (ReorientationControllerParams::streaks_through_silence; absent =
/// the controller's rule 2, which clears the flip and purge streaks in every cycle without evidence).
///
/// min_cycles makes a command wait for a condition that holds in that many consecutive cycles (the
/// hysteresis of §3.6.1 on the fused side). Behind the twin-contrast gate, evidence comes in spells: the
/// gate opens while the camera looks where the hall tells the twins apart and shuts elsewhere. In a hall
/// whose twins differ only in a small part, every spell can be shorter than min_cycles, so a condition
/// that each spell confirms is never acted upon (docs/experiments.md, the kidnapped robot whose evidence
/// was right in spells of 7 and 9 cycles). With this component a cycle without evidence neither counts
/// nor clears a streak: the streak counts cycles of evidence, and only evidence without the condition
/// (or a fall, a penalty, a command or a reset) ends it.

namespace reorient {

/// The component has no parameters: its section's presence switches it on.
template <class Scalar>
struct StreaksThroughSilenceParams {
  void validate() const {}
  bool operator==(const StreaksThroughSilenceParams&) const { return true; }
};

}  // namespace reorient
