#pragma once
/// @file
/// The reorientation behaviour: per cycle, turns the fused symmetry evidence and the robot's state into a
/// reorientation command (none, flip(m), purge), a background-training switch, a confidence-reset
/// request and — through injection_gate() (injection_gates.hpp) — the self-localization's injection
/// hook. Header-only, Eigen and std only; a value type without global state, deterministic (same inputs,
/// same decisions).
///
/// Thesis references: §3.3 (the commands), §3.4.3 (training is paused by the behaviour), §3.6.1 (view
/// confidences, reset after acting: hysteresis, Fig. 3.23), §3.6.2 (injection only for an identified
/// goal), §3.7 (the behaviour owns these decisions), §4.3 (closed-loop trials; a robot that keeps
/// training while its pose is wrong learns the wrong background). The rules and their defaults are in
/// ReorientationControllerParams and docs/behaviour.md.
///
/// Frames. The evidence given to step() at time t refers to the estimate P̂ as it is at t, i.e. after
/// the caller applied every earlier Decision: c_m says "the robot is really at g_m·P̂". After flip(m) the
/// caller moves the belief (P̂ ← g_m·P̂) and, because Decision::reset_confidences is set, resets the view
/// confidences; the evidence then re-accumulates from zero in the new frame, where the twin that won
/// before is now m = 0. Evidence that still asks for a flip right after a flip, without ever having
/// dropped, is treated as stale (old frame, or a caller that forgot the reset): flips are re-armed only
/// by a cycle in which no flip condition holds (see ReorientationController::step).

#include <cmath>
#include <cstddef>
#include <optional>

#include "reorient/behaviour/ambiguity_pause.hpp"
#include "reorient/behaviour/estimate_twin_injection.hpp"
#include "reorient/behaviour/jump_guard.hpp"
#include "reorient/behaviour/streaks_through_silence.hpp"
#include "reorient/enum_names.hpp"
#include "reorient/error.hpp"
#include "reorient/features/confidence_calibration.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"

namespace reorient {

/// What gates the self-localization's injection of a hypothesis from a landmark sighting when the goal's
/// identity is to be known (ReorientingLocalizationParams::gate_injection; injection_gates.hpp).
enum class InjectionGateKind {
  evidence,          ///< the fused evidence names the twin the robot is at (EvidenceInjectionGate)
  goal_confidences,  ///< the goal confidences say which goal is in view (RegionInjectionGate, §3.6.2)
};
template <>
struct EnumNames<InjectionGateKind> {
  static constexpr std::array<std::pair<const char*, InjectionGateKind>, 2> values{{
      {"evidence", InjectionGateKind::evidence},
      {"goal_confidences", InjectionGateKind::goal_confidences},
  }};
};

/// Parameters of ReorientationController; the field names are the YAML keys. Defaults assume fused
/// evidence from combine() (normalised, Σ c_m = 1) at about 30 cycles per second.
template <class Scalar>
struct ReorientationControllerParams {
  /// — (0, 1]: c_m (m ≠ 0) must exceed this for flip(m) (thesis §3.3: flip when the reflected view wins).
  Scalar flip_threshold{Scalar(0.7)};
  /// — (0, 1]: c_0 must exceed this for purge (§3.3: purge when the current view wins).
  Scalar purge_threshold{Scalar(0.7)};
  /// — [0, 1): the winner must beat the loser by more than this: c_m − c_0 for a flip, c_0 − max_{m≠0} c_m
  /// for a purge and for trusting the pose (training), c_best − c_second for the injection gate.
  Scalar margin{Scalar(0.2)};
  /// cycles, ≥ 1: consecutive cycles a flip (same m) or purge condition must hold before it is issued.
  /// Default = ViewConfidenceParams::average_cycles: combine() normalises, so a view confidence that
  /// restarts from 0 after reset() wins the fused evidence in its first cycle (0.1 against 0 gives
  /// ≈ 0.92); this streak restores the window-long hysteresis of §3.6.1 on the fused side.
  int min_cycles{10};
  /// — [0, 1): purge only while more than this fraction of the belief's weight sits off the estimate's
  /// own twin cluster (otherwise there is nothing to purge).
  Scalar purge_min_twin_weight{Scalar(0.05)};
  /// s, ≥ 0: after any command, no further command for this long.
  Scalar cooldown_s{Scalar(3)};
  /// s, ≥ 0: after a command or a localization reset, background training stays paused this long.
  Scalar settle_s{Scalar(1)};
  /// — [0, 1]: training needs the estimate's cluster to hold at least this fraction of the weight.
  Scalar min_cluster_weight{Scalar(0.5)};
  /// m, ≥ 0 (may be +inf): training needs the estimate's cluster spread to be at most this.
  Scalar max_cluster_spread{Scalar(0.5)};
  /// — (0, 1]: the injection gate on fused evidence needs the winning twin's confidence to reach this.
  Scalar injection_min_confidence{Scalar(0.6)};
  /// Which gate, when injection is gated. §3.6.2 gates on the goal confidences.
  InjectionGateKind injection_gate{InjectionGateKind::evidence};
  /// — (0, 1]: the goal-confidence gate needs this fraction of the view particles in the goal's region.
  Scalar goal_min_fraction{Scalar(0.5)};
  /// Pause training while the evidence does not favour the estimate (ambiguity_pause.hpp). Absent, the
  /// background is trained whenever the robot is up, in play and well localized — the thesis' policy
  /// (§3.4.3), which lets a robot standing on the wrong twin learn the wrong background (§4.3's failures).
  std::optional<AmbiguityPauseParams<Scalar>> ambiguity_pause;
  /// Read the evidence as calibrated probabilities (confidence_calibration.hpp) before every rule below,
  /// so that the thresholds are probabilities of being at the twin. Absent, the rules read the fused
  /// evidence as it comes.
  std::optional<ConfidenceCalibrationParams<Scalar>> confidence_calibration;
  /// Without the goal's identity, inject each sensor-resetting hypothesis on its twin nearest the
  /// estimate (estimate_twin_injection.hpp). Absent, hypotheses are injected as proposed (the thesis).
  std::optional<EstimateTwinInjectionParams<Scalar>> estimate_twin_injection;
  /// Cycles without evidence neither count nor clear the flip and purge streaks
  /// (streaks_through_silence.hpp). Absent, such a cycle clears them (rule 2).
  std::optional<StreaksThroughSilenceParams<Scalar>> streaks_through_silence;
  /// No training while the localization's estimate jumps against the odometry, even on frames whose
  /// pose the caller trusts (jump_guard.hpp; ReorientingLocalization applies it). Absent, a trusted frame
  /// always trains (§3.4.3).
  std::optional<JumpGuardParams<Scalar>> jump_guard;

  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const {
    using std::isfinite;
    using std::isnan;
    const auto unit_open_closed = [](const char* name, Scalar v) {
      REORIENT_CHECK(isfinite(v) && v > Scalar(0) && v <= Scalar(1), "ReorientationControllerParams: ", name,
                     " must be in (0, 1], got ", v);
    };
    const auto unit_closed_open = [](const char* name, Scalar v) {
      REORIENT_CHECK(isfinite(v) && v >= Scalar(0) && v < Scalar(1), "ReorientationControllerParams: ", name,
                     " must be in [0, 1), got ", v);
    };
    const auto seconds = [](const char* name, Scalar v) {
      REORIENT_CHECK(isfinite(v) && v >= Scalar(0), "ReorientationControllerParams: ", name,
                     " must be finite and >= 0 s, got ", v);
    };
    unit_open_closed("flip_threshold", flip_threshold);
    unit_open_closed("purge_threshold", purge_threshold);
    unit_closed_open("margin", margin);
    REORIENT_CHECK(min_cycles >= 1, "ReorientationControllerParams: min_cycles must be >= 1, got ", min_cycles);
    unit_closed_open("purge_min_twin_weight", purge_min_twin_weight);
    seconds("cooldown_s", cooldown_s);
    seconds("settle_s", settle_s);
    REORIENT_CHECK(isfinite(min_cluster_weight) && min_cluster_weight >= Scalar(0) && min_cluster_weight <= Scalar(1),
                   "ReorientationControllerParams: min_cluster_weight must be in [0, 1], got ", min_cluster_weight);
    REORIENT_CHECK(!isnan(max_cluster_spread) && max_cluster_spread >= Scalar(0),
                   "ReorientationControllerParams: max_cluster_spread must be >= 0 m, got ", max_cluster_spread);
    unit_open_closed("injection_min_confidence", injection_min_confidence);
    unit_open_closed("goal_min_fraction", goal_min_fraction);
    if (ambiguity_pause) ambiguity_pause->validate();
    if (confidence_calibration) confidence_calibration->validate();
    if (estimate_twin_injection) estimate_twin_injection->validate();
    if (streaks_through_silence) streaks_through_silence->validate();
    if (jump_guard) jump_guard->validate();
  }
};

/// What the behaviour knows in one cycle.
template <class Scalar>
struct ReorientationInput {
  /// The fused evidence of all features (combine()), about the current estimate (file comment: frames).
  SymmetryEvidence<Scalar> evidence;
  bool fallen{false};     ///< the robot is lying or getting up
  bool penalised{false};  ///< the robot is penalised (off the field, camera on the wrong scene)
  bool reset{false};      ///< the localization was (re)initialised in this cycle (an event, not a state)
  /// — [0, 1]: weight fraction of the estimate's cluster (localization quality).
  Scalar cluster_weight{Scalar(1)};
  /// m, ≥ 0: spread of the estimate's cluster (e.g. RMS distance of its hypotheses to the estimate).
  Scalar cluster_spread{Scalar(0)};
  /// — [0, 1]: weight fraction off the estimate's twin cluster, 1 − twin_weights(…)[0].
  Scalar twin_weight{Scalar(0)};
  /// s, non-decreasing from cycle to cycle.
  Scalar time{Scalar(0)};
};

enum class ReorientationCommand { none, flip, purge };
template <>
struct EnumNames<ReorientationCommand> {
  static constexpr std::array<std::pair<const char*, ReorientationCommand>, 3> values{{
    {"none", ReorientationCommand::none},
    {"flip", ReorientationCommand::flip},
    {"purge", ReorientationCommand::purge},
  }};
};


/// Why background training is paused (the first reason that applies, in this order).
enum class TrainingPause { none, fallen, penalised, settling, poor_localization, ambiguous };
template <>
struct EnumNames<TrainingPause> {
  static constexpr std::array<std::pair<const char*, TrainingPause>, 6> values{{
    {"none", TrainingPause::none},
    {"fallen", TrainingPause::fallen},
    {"penalised", TrainingPause::penalised},
    {"settling", TrainingPause::settling},
    {"poor_localization", TrainingPause::poor_localization},
    {"ambiguous", TrainingPause::ambiguous},
  }};
};


/// What the caller does in this cycle.
struct ReorientationDecision {
  ReorientationCommand command{ReorientationCommand::none};
  int m{0};  ///< for flip: move the estimate's cluster to its m-th twin, m ∈ [1, n); 0 otherwise
  /// Set BackgroundModel training (RoomAwareness' pose_trusted) from this.
  bool train_background{false};
  /// Call the view confidences' reset() (RoomAwareness::reset_confidences()): set in the cycle of a
  /// command and of a localization reset.
  bool reset_confidences{false};
  TrainingPause pause{TrainingPause::none};  ///< why train_background is false (none when it is true)
};

/// The reorientation behaviour of thesis §3.7 for an n-fold symmetric map (see the file comment).
template <class Scalar>
class ReorientationController {
 public:
  using Params = ReorientationControllerParams<Scalar>;
  using Input = ReorientationInput<Scalar>;
  using Decision = ReorientationDecision;

  /// `order` n of the map's symmetry group (≥ 1). Throws InvalidArgument on bad params or n.
  explicit ReorientationController(int order, const Params& params = {}) : order_(order), params_(params) {
    REORIENT_CHECK(order >= 1, "ReorientationController: order n must be >= 1, got ", order);
    params_.validate();
    if (params_.confidence_calibration) calibration_.emplace(*params_.confidence_calibration);
  }

  int order() const { return order_; }
  const Params& params() const { return params_; }

  /// One behaviour cycle. Rules (defaults in ReorientationControllerParams); with
  /// confidence_calibration, every c_m below is the calibrated probability of twin m:
  ///  1. Fallen or penalised: the evidence is ignored (no command, streaks cleared), training paused.
  ///  2. Unavailable evidence: no command, streaks cleared (with streaks_through_silence: kept as they
  ///     are); training by the other rules.
  ///  3. flip(m): c_m > flip_threshold and c_m − c_0 > margin (m = the most confident twin ≠ 0) for
  ///     min_cycles consecutive cycles with the same m, and flips are armed.
  ///  4. purge: c_0 > purge_threshold, c_0 − max_{m≠0} c_m > margin and twin_weight >
  ///     purge_min_twin_weight for min_cycles consecutive cycles.
  ///  5. No command within cooldown_s of the last one (streaks still count, from the last command on).
  ///  6. A command sets reset_confidences and clears the streaks (hysteresis, §3.6.1, Fig. 3.23); a
  ///     flip disarms flips until a cycle whose (considered) evidence shows no flip condition — a reset
  ///     view confidence gives such a cycle at once, stale evidence never does.
  ///  7. Training (§3.4.3, §4.3) only when none of: fallen, penalised, within settle_s of a command or a
  ///     reset, cluster_weight < min_cluster_weight or cluster_spread > max_cluster_spread, evidence
  ///     with c_0 < max_{m≠0} c_m + margin — the current evidence, or while it is unavailable the last
  ///     available one since the last command or reset (so a feature that falls silent for a few frames
  ///     does not let a robot on the wrong twin learn its wrong view; with no verdict yet, training
  ///     bootstraps). With ambiguity_pause.silence, unavailable evidence trains only within after_s of
  ///     the last available evidence since the last command or reset, and not before it.
  /// Throws InvalidArgument for evidence of another order, invalid available evidence, an input number
  /// out of range, or a time earlier than the previous cycle's (the state is then unchanged).
  Decision step(const Input& in) {
    check(in);
    last_time_ = in.time;
    Decision d;
    if (in.reset) {
      last_event_ = in.time;
      flip_streak_ = purge_streak_ = 0;
      flip_armed_ = true;
      d.reset_confidences = true;
    }

    const SymmetryEvidence<Scalar>& e = calibrated(in.evidence);
    const bool considered = !in.fallen && !in.penalised && e.available;
    int flip_m = -1;
    bool purge_condition = false;
    if (considered && order_ > 1) {
      const int k = best_twin(e);
      const Scalar c0 = e.confidence[0], ck = e.confidence[static_cast<std::size_t>(k)];
      if (ck > params_.flip_threshold && ck - c0 > params_.margin) flip_m = k;
      purge_condition = c0 > params_.purge_threshold && c0 - ck > params_.margin &&
                        in.twin_weight > params_.purge_min_twin_weight;
    }
    if (!in.fallen && !in.penalised && flip_m < 0) flip_armed_ = true;  // rule 6: re-armed
    const bool silent = !in.fallen && !in.penalised && !e.available;
    // Rule 2; with streaks_through_silence a cycle without evidence leaves the streaks as they are.
    if (!silent || !params_.streaks_through_silence) {
      if (flip_m >= 0 && flip_armed_) {
        flip_streak_ = flip_m == flip_m_ ? flip_streak_ + 1 : 1;
        flip_m_ = flip_m;
      } else {
        flip_streak_ = 0;
      }
      purge_streak_ = purge_condition ? purge_streak_ + 1 : 0;
    }

    const bool cooling = last_command_ && in.time - *last_command_ < params_.cooldown_s;
    if (!cooling && considered) {
      if (flip_streak_ >= params_.min_cycles) {
        d.command = ReorientationCommand::flip;
        d.m = flip_m_;
        flip_armed_ = false;
      } else if (purge_streak_ >= params_.min_cycles) {
        d.command = ReorientationCommand::purge;
      }
    }
    if (d.command != ReorientationCommand::none) {
      last_command_ = last_event_ = in.time;
      flip_streak_ = purge_streak_ = 0;
      d.reset_confidences = true;
    }
    // Rule 7's memory: while the evidence is unavailable, its last available verdict about the pose
    // still holds; a command or a reset starts afresh (the evidence was about the old estimate).
    if (in.reset || d.command != ReorientationCommand::none) {
      last_against_ = false;
      last_verdict_.reset();
    } else if (considered && order_ > 1) {
      last_against_ = against(e);
      last_verdict_ = in.time;
    }

    d.pause = training_pause(in, e);
    d.train_background = d.pause == TrainingPause::none;
    return d;
  }

  /// Time of the last command, if any.
  std::optional<Scalar> last_command_time() const { return last_command_; }
  /// Consecutive cycles the current flip condition has held (0 when none or disarmed), and its m.
  int flip_streak() const { return flip_streak_; }
  int flip_candidate() const { return flip_m_; }
  /// Consecutive cycles the purge condition has held.
  int purge_streak() const { return purge_streak_; }
  /// Whether a flip can be issued (rule 6).
  bool flip_armed() const { return flip_armed_; }

 private:
  /// The most confident m ≠ 0 (ties: the smallest m); requires n > 1.
  static int best_twin(const SymmetryEvidence<Scalar>& e) {
    int k = 1;
    for (int m = 2; m < e.order(); ++m)
      if (e.confidence[static_cast<std::size_t>(m)] > e.confidence[static_cast<std::size_t>(k)]) k = m;
    return k;
  }

  void check(const Input& in) const {
    using std::isfinite;
    REORIENT_CHECK(in.evidence.order() == order_, "ReorientationController::step: evidence has ", in.evidence.order(),
                   " confidences, the controller is for n = ", order_);
    if (in.evidence.available) in.evidence.validate();
    const auto unit = [](const char* name, Scalar v) {
      REORIENT_CHECK(isfinite(v) && v >= Scalar(0) && v <= Scalar(1), "ReorientationController::step: ", name,
                     " must be in [0, 1], got ", v);
    };
    unit("cluster_weight", in.cluster_weight);
    unit("twin_weight", in.twin_weight);
    REORIENT_CHECK(isfinite(in.cluster_spread) && in.cluster_spread >= Scalar(0),
                   "ReorientationController::step: cluster_spread must be finite and >= 0 m, got ", in.cluster_spread);
    REORIENT_CHECK(isfinite(in.time), "ReorientationController::step: time must be finite, got ", in.time);
    REORIENT_CHECK(!last_time_ || in.time >= *last_time_, "ReorientationController::step: time went back from ",
                   *last_time_, " s to ", in.time, " s");
  }

  TrainingPause training_pause(const Input& in, const SymmetryEvidence<Scalar>& e) const {
    if (in.fallen) return TrainingPause::fallen;
    if (in.penalised) return TrainingPause::penalised;
    if (last_event_ && in.time - *last_event_ < params_.settle_s) return TrainingPause::settling;
    if (in.cluster_weight < params_.min_cluster_weight || in.cluster_spread > params_.max_cluster_spread)
      return TrainingPause::poor_localization;
    if (params_.ambiguity_pause && order_ > 1) {
      const auto& silence = params_.ambiguity_pause->silence;
      const bool expired =
          silence && !e.available && (!last_verdict_ || in.time - *last_verdict_ > silence->after_s);
      if ((e.available ? against(e) : last_against_) || expired) return TrainingPause::ambiguous;
    }
    return TrainingPause::none;
  }

  /// The evidence the rules read: `in` itself, or its calibration (kept in calibrated_, reused storage).
  const SymmetryEvidence<Scalar>& calibrated(const SymmetryEvidence<Scalar>& in) {
    if (!calibration_) return in;
    calibration_->apply(in, calibrated_);
    return calibrated_;
  }

  /// The evidence does not favour the estimate: c_0 < max_{m≠0} c_m + margin.
  bool against(const SymmetryEvidence<Scalar>& e) const {
    return e.confidence[0] < e.confidence[static_cast<std::size_t>(best_twin(e))] + params_.margin;
  }

  int order_;
  Params params_;
  std::optional<Scalar> last_time_, last_command_, last_event_;
  std::optional<Scalar> last_verdict_;  ///< time of the last available evidence since the last command/reset
  int flip_streak_{0}, flip_m_{-1}, purge_streak_{0};
  bool flip_armed_{true};
  bool last_against_{false};  ///< the last available evidence (since the last command/reset) was against the pose
  std::optional<ConfidenceCalibration<Scalar>> calibration_;  ///< built once from params_.confidence_calibration
  SymmetryEvidence<Scalar> calibrated_;
};

using ReorientationControllerf = ReorientationController<float>;
using ReorientationControllerd = ReorientationController<double>;

}  // namespace reorient
