#pragma once
/// @file
/// Injection on the estimate's twin: an addition to the thesis' sensor resetting for a robot that cannot
/// tell the goals apart, a component of the ReorientationController's parameters
/// (ReorientationControllerParams::estimate_twin_injection; absent = the thesis).
///
/// Without the goal's identity (the "unknown" rows of Table 4.1, §3.6.2) the thesis injects every
/// hypothesis a landmark sighting proposes as it comes; on a symmetric map the sighting proposes each twin
/// equally often, so the localization jumps between twins by itself, a coin with no evidence behind it —
/// and every jump is a new chance for the feature's evidence, which refers to the estimate, to lag behind
/// and command the wrong way. With this component each hypothesis H is injected as its twin g_m·H nearest
/// the current estimate (EstimateInjectionGate, injection_gates.hpp): sensor resetting still recovers the
/// position and heading, and only the reorientation commands change the twin, on evidence. It uses no
/// knowledge of which goal is in view, so it applies exactly where the goal identity is unknown; with
/// the identity known (gate_injection) the gate the controller names decides instead.

namespace reorient {

/// The component has no parameters: its section's presence switches it on.
template <class Scalar>
struct EstimateTwinInjectionParams {
  void validate() const {}
  bool operator==(const EstimateTwinInjectionParams&) const { return true; }
};

}  // namespace reorient
