#pragma once
/// @file
/// Jump guard: an addition to the training policy, a component of the ReorientationController's
/// parameters (ReorientationControllerParams::jump_guard; absent = the thesis, §3.4.3, which trains
/// every frame whose pose the caller trusts and, autonomously, every frame the controller trusts).
///
/// "Pose trusted" is the caller's word that the localization is right, but a walking robot's MCL does
/// not always keep it: with realistic percepts its estimate (the heaviest particle cluster) can leave
/// the truth for a few frames — another cluster outweighs it, or the cloud follows a misread line — and
/// come back (docs/calibration.md, "Training poses"). A frame learnt at such an estimate puts the hall
/// on the wrong tiles, and a calibration that takes it for the truth is biased by it. The robot cannot
/// see the truth, but it can see the estimate jump: between two cycles the estimate should move as the
/// odometry says. With this component ReorientingLocalization compares the estimate with the previous
/// cycle's estimate moved by the odometry; a difference beyond max_shift or max_turn is a jump, and no
/// frame trains (trusted by the caller or not) until settle_s have passed without one. A reset
/// (reinitialize(), reset_orientation()) and the controller's own commands are not jumps.

#include <cmath>

#include "reorient/error.hpp"

namespace reorient {

template <class Scalar>
struct JumpGuardParams {
  /// m, > 0: the estimate moved farther than the odometry says by more than this is a jump. A cycle's
  /// own scatter (the cluster's mean moving with resampling) is a few centimetres.
  Scalar max_shift{Scalar(0.1)};
  /// rad, > 0: the same for the heading.
  Scalar max_turn{Scalar(0.1)};
  /// s, ≥ 0: after a jump, no training for this long (the estimate may jump back); the jumping cycle
  /// itself never trains, so 0 leaves out exactly the cycles that jump.
  Scalar settle_s{Scalar(1)};

  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(max_shift) && max_shift > Scalar(0), "JumpGuardParams: max_shift must be finite and > 0 m, got ",
                   max_shift);
    REORIENT_CHECK(isfinite(max_turn) && max_turn > Scalar(0), "JumpGuardParams: max_turn must be finite and > 0 rad, got ",
                   max_turn);
    REORIENT_CHECK(isfinite(settle_s) && settle_s >= Scalar(0), "JumpGuardParams: settle_s must be finite and >= 0 s, got ",
                   settle_s);
  }
  bool operator==(const JumpGuardParams& o) const {
    return max_shift == o.max_shift && max_turn == o.max_turn && settle_s == o.settle_s;
  }
};

}  // namespace reorient
