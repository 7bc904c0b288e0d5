#pragma once
/// @file
/// ReorientingLocalization: a robot's whole symmetry-aware self-localization in one object — a
/// MonteCarloLocalization, the visual room-awareness feature and the ReorientationController, wired the
/// way thesis §3.7 wires them, so that a robot calls one cycle() per camera frame:
///
///   odometry + percepts → MCL step (injection through the controller's gate when goal identity is
///   known, §3.6.2) → estimate → perceive the camera image on the estimate's cylinder tiles (§3.4) →
///   room-awareness update (view filter §3.5, view confidences §3.6.1; background trained only when the
///   previous cycle's decision trusted the pose, §3.4.3, and with controller.jump_guard while the estimate
///   follows the odometry) → combine() with any further features →
///   controller (§3.3, §3.7) → the command applied to the MCL (flip, purge) and the confidences reset
///   after acting (Fig. 3.23).
///
/// Events a robot knows about and must report: a fall (the heading is lost: reset_orientation(), and
/// the fallen flag while lying and getting up) and a re-placement by the referee (reinitialize() with
/// the poses the rules allow, e.g. both sideline poses after a penalty — a twin pair). Both mark the
/// cycle as a localization reset for the controller (training settles, confidences restart).
///
/// Templated on the localization (any MonteCarloLocalization<S, Motion, Sensor>, or any type meeting the
/// ReorientableLocalization requirements of reorientable_localization.hpp) so that the same wiring
/// serves the SPL field and any other map; header-only, Eigen and std only. Deterministic: the MCL
/// draws from the generator passed to cycle(), the feature from its own seeded generator.

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "reorient/behaviour/injection_gates.hpp"
#include "reorient/behaviour/reorientable_localization.hpp"
#include "reorient/behaviour/reorientation_controller.hpp"
#include "reorient/belief/mcl/monte_carlo_localization.hpp"
#include "reorient/belief/particle_traits.hpp"
#include "reorient/belief/reorientation.hpp"
#include "reorient/error.hpp"
#include "reorient/features/room_awareness/histogram_extraction.hpp"
#include "reorient/features/room_awareness/look_direction.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"
#include "reorient/geometry/pinhole_camera.hpp"

namespace reorient {

/// Everything ReorientingLocalization adds to its localization; the field names are the YAML keys.
template <class Scalar>
struct ReorientingLocalizationParams {
  RoomAwarenessParams<Scalar> room_awareness{};
  ReorientationControllerParams<Scalar> controller{};
  PerceptionParams<Scalar> perception{};
  CombineParams<Scalar> combine{};
  /// Goal identity known (§3.6.2): the MCL's sensor resetting goes through the injection gate the
  /// controller names (controller.injection_gate: the fused evidence, or the goal confidences of the
  /// goal regions given to the constructor). Otherwise injection is ungated (the "unknown" rows of
  /// Table 4.1).
  bool gate_injection{false};
  CameraMount<Scalar> mount{};

  void validate() const {
    room_awareness.validate();
    controller.validate();
    combine.validate();
    mount.validate();
  }
};

/// One camera frame's inputs.
template <class Scalar>
struct LocalizationFrame {
  /// Motion of the body since the previous cycle in the previous body frame (odometry), as the MCL's
  /// motion model takes it.
  Pose2<Scalar> odometry{};
  /// The camera image of this cycle; without one there is no room-awareness measurement (the view
  /// filter only predicts).
  std::optional<ImageView> image;
  Scalar head_yaw{0};    ///< rad, left positive
  Scalar head_pitch{0};  ///< rad, down positive
  bool fallen{false};    ///< lying or getting up: no training, no commands
  bool penalised{false};  ///< off the field: no training, no commands
  Scalar time{0};        ///< s, non-decreasing
  /// The caller knows the pose is right (e.g. placed by hand before the game): the background is
  /// trained (unless controller.jump_guard sees the estimate jump) and the controller is not consulted.
  bool pose_trusted{false};
  /// Obstacles the robot's own perception detected this cycle (other robots, people), robot frame: tiles
  /// they hide are not measured (tile_projection.hpp, §3.4.3).
  std::vector<ObstacleDisc<Scalar>> obstacles;
};

/// A frame kept from a phase whose pose was trusted, to learn the background again later on another
/// cylinder (relearn_background): the image and what the cycle perceived it with — the pose the
/// localization held, the head readings and the obstacles detected. The image's bytes must outlive the
/// call that uses it.
template <class Scalar>
struct TrainingView {
  ImageView image;
  Pose2<Scalar> pose{};
  Scalar head_yaw{0}, head_pitch{0};
  std::vector<ObstacleDisc<Scalar>> obstacles;
};

/// What one cycle did (valid until the next cycle).
template <class Scalar>
struct LocalizationCycle {
  ParticleCluster<Scalar> estimate;  ///< the MCL's estimate the cycle's decision was taken on
  SymmetryEvidence<Scalar> fused;    ///< combine() of every feature's evidence about `estimate`
  ReorientationDecision decision;    ///< the controller's (trusted frames: none, training unless fallen/penalised)
  bool trained{false};               ///< the background was trained this cycle
  CameraMotion<Scalar> motion{CameraMotion<Scalar>::stationary(CameraView<Scalar>{})};
};

template <class Mcl>
class ReorientingLocalization {
  static_assert(check_reorientable_localization<Mcl>(),
                "ReorientingLocalization<Mcl>: Mcl must meet the ReorientableLocalization requirements");

 public:
  using Scalar = scalar_of<typename Mcl::Belief>;
  using Pose = Pose2<Scalar>;
  using Params = ReorientingLocalizationParams<Scalar>;
  using Feature = RoomAwareness<Scalar>;

  /// `mcl` carries the map's symmetry group; the feature is built for it, with the labelled wall
  /// `regions` (e.g. the goals, view_region_about) whose goal confidences it reports (§3.6.2). Throws
  /// InvalidArgument for bad params, for the goal-confidence gate without regions, and whatever
  /// RoomAwareness rejects (a cylinder off the symmetry centre, columns not a multiple of n, a bad region).
  ReorientingLocalization(Mcl mcl, const PinholeCamera<Scalar>& camera, const Params& params = {},
                          std::vector<ViewRegion> regions = {})
      : mcl_(std::move(mcl)),
        camera_(camera),
        params_(checked(params, regions)),
        feature_(mcl_.symmetry_group(), params_.room_awareness, std::move(regions)),
        controller_(mcl_.symmetry_group().order(), params_.controller),
        gate_evidence_(mcl_.symmetry_group().order()) {
    out_.fused.set_neutral(mcl_.symmetry_group().order());  // before the first cycle: no verdict
  }

  /// One cycle. `extra(estimate)` returns further features' evidence about `estimate` (e.g. teammates'
  /// ball), fused with the room-awareness; pass none for the room-awareness alone.
  template <class Percepts, class Rng>
  const LocalizationCycle<Scalar>& cycle(const LocalizationFrame<Scalar>& in, const Percepts& percepts, Rng& rng) {
    return cycle(in, percepts, rng, [](const Pose&) { return std::optional<SymmetryEvidence<Scalar>>(); });
  }

  template <class Percepts, class Rng, class Extra>
  const LocalizationCycle<Scalar>& cycle(const LocalizationFrame<Scalar>& in, const Percepts& percepts, Rng& rng,
                                         Extra&& extra) {
    static_assert(check_localization_step<Mcl, Percepts, Rng>(),
                  "ReorientingLocalization::cycle: Mcl::step must take the odometry, these percepts and Rng");
    REORIENT_CHECK(std::isfinite(in.time), "ReorientingLocalization::cycle: time must be finite, got ", in.time);
    const SymmetryGroup<Scalar>& group = mcl_.symmetry_group();
    if (!params_.gate_injection) {
      if (params_.controller.estimate_twin_injection)
        // The estimate as the belief is now: a caller may have replaced the belief since the last cycle.
        mcl_.set_injection_hook(EstimateInjectionGate<Scalar>(group, mcl_.estimate().pose));
      else
        mcl_.clear_injection_hook();
    } else if (params_.controller.injection_gate == InjectionGateKind::goal_confidences)
      // The goal confidences of the last update: which goal the view particles say is in view (§3.6.2).
      mcl_.set_injection_hook(injection_gate(feature_.cylinder(), group, feature_.regions(), feature_.region_fractions(),
                                             params_.controller.goal_min_fraction, in.head_yaw, in.head_pitch,
                                             params_.mount));
    else
      mcl_.set_injection_hook(injection_gate(group, gate_evidence_, gate_estimate_, params_.controller));
    mcl_.step(in.odometry, percepts, rng);
    out_.estimate = mcl_.estimate();
    const Pose& est = out_.estimate.pose;

    // The feature sees the camera of the estimate, not of the truth: its twins are the estimate's.
    const CameraView<Scalar> now = camera_view(est, in.head_yaw, in.head_pitch, params_.mount);
    out_.motion = motion_to(last_view_, now);
    seen_.tiles.clear();
    if (in.image) perceive_on(feature_, *in.image, est, in.head_yaw, in.head_pitch, in.obstacles, seen_);
    const bool autonomous = !in.pose_trusted;
    const bool steady = steady_estimate(in, est);
    out_.trained = !in.fallen && !in.penalised && (in.pose_trusted || trusted_next_) && steady;
    const PoseTrust trust = !out_.trained ? PoseTrust::none : in.pose_trusted ? PoseTrust::caller : PoseTrust::behaviour;
    feature_.update(seen_.tiles, out_.motion, est, trust);
    evidence_ = feature_.evidences();
    if (auto more = extra(est)) evidence_.push_back(std::move(*more));
    out_.fused = combine(evidence_, params_.combine);
    gate_evidence_ = out_.fused;
    gate_estimate_ = est;

    out_.decision = ReorientationDecision{};
    if (autonomous) {
      ReorientationInput<Scalar> c;
      c.evidence = out_.fused;
      c.fallen = in.fallen;
      c.penalised = in.penalised;
      c.reset = reset_pending_;
      c.cluster_weight = std::clamp(out_.estimate.weight, Scalar(0), Scalar(1));
      c.cluster_spread = std::sqrt(std::max(Scalar(0), out_.estimate.covariance(0, 0) + out_.estimate.covariance(1, 1)));
      const auto w = twin_weights(mcl_.particles(), split_by_twin(mcl_.particles(), group, est),
                                        group.order());
      c.twin_weight = std::clamp(Scalar(1) - w[0], Scalar(0), Scalar(1));
      c.time = in.time;
      out_.decision = controller_.step(c);
      trusted_next_ = out_.decision.train_background;
    } else {
      // A trusted pose says nothing about the camera: lying or penalised, the view is not the room's
      // (§3.4.3), so the decision reports what was actually done and why.
      out_.decision.train_background = out_.trained;
      if (in.fallen) out_.decision.pause = TrainingPause::fallen;
      else if (in.penalised) out_.decision.pause = TrainingPause::penalised;
      else if (!steady) out_.decision.pause = TrainingPause::poor_localization;
      trusted_next_ = false;  // trust is granted per frame by the caller, never carried over
    }
    reset_pending_ = false;
    apply(out_.decision);
    // A command moves the estimate on purpose: the next cycle compares with where it put it.
    last_estimate_ = out_.decision.command == ReorientationCommand::none ? est : mcl_.estimate().pose;
    last_view_ = camera_view(*last_estimate_, in.head_yaw, in.head_pitch, params_.mount);
    return out_;
  }

  /// After a fall: the heading is lost, the position roughly kept (§3.3, "reset orientation").
  template <class Rng>
  void reset_orientation(Rng& rng) {
    static_assert(localization_has_reset_orientation<Mcl, Rng>::value,
                  "ReorientingLocalization::reset_orientation: needs Mcl::reset_orientation(Rng&)");
    mcl_.reset_orientation(rng);
    localization_reset();
  }

  /// Re-placement (e.g. the sideline after a penalty): the belief becomes equal-weight Gaussian clouds
  /// around `poses` (MonteCarloLocalization::initialize_around), and the next cycle is a reset.
  template <class Rng>
  void reinitialize(const std::vector<Pose>& poses, Scalar sigma_xy, Scalar sigma_theta, Rng& rng) {
    static_assert(localization_has_initialize_around<Mcl, Rng>::value,
                  "ReorientingLocalization::reinitialize: needs Mcl::initialize_around(poses, sigma_xy, "
                  "sigma_theta, Rng&)");
    mcl_.initialize_around(poses, sigma_xy, sigma_theta, rng);
    localization_reset();
  }

  /// Replaces the feature by a fresh one (new seed) that keeps the trained background, e.g. at the start
  /// of a game after a training phase: no view particle or confidence carries over.
  void restart_feature(std::uint32_t seed) {
    RoomAwarenessParams<Scalar> p = params_.room_awareness;
    p.seed = seed;
    Feature fresh(mcl_.symmetry_group(), p, feature_.regions());
    fresh.set_model(feature_.model());
    feature_ = std::move(fresh);
    last_view_.reset();
    gate_evidence_.set_neutral(mcl_.symmetry_group().order());
  }

  /// Uses `mount` for the camera from now on, e.g. a calibration's result after the training phase
  /// (docs/calibration.md). The background keeps what was learnt through the old mount; after a
  /// calibration, relearn_background() from the training's views, or the trial's tiles fall where the
  /// correction moved them, away from the model. Throws InvalidArgument for a non-finite mount.
  void set_mount(const CameraMount<Scalar>& mount) {
    mount.validate();
    params_.mount = mount;
    last_view_.reset();  // the last view was of the old camera
  }

  /// Uses `cylinder` from now on, with a background learned afresh on it from `views` in their order —
  /// e.g. after calibrate_cylinder() at the end of a walking training, the training's own frames
  /// (docs/calibration.md, "The cylinder"). Each view is perceived and learned as a trusted cycle
  /// would (§3.4.3): on the same cylinder and mount, the training's frames give the model the training
  /// built. The feature restarts from the configured seed; the localization is untouched. Throws
  /// InvalidArgument for a cylinder RoomAwareness rejects or a view whose image or readings are bad
  /// (naming it), before changing anything.
  void relearn_background(const CylinderParams<Scalar>& cylinder, const std::vector<TrainingView<Scalar>>& views) {
    RoomAwarenessParams<Scalar> p = params_.room_awareness;
    p.cylinder = cylinder;
    Feature fresh(mcl_.symmetry_group(), p, feature_.regions());
    Perception<Scalar> seen;
    std::optional<CameraView<Scalar>> last;
    for (std::size_t i = 0; i < views.size(); ++i) {
      const TrainingView<Scalar>& v = views[i];
      REORIENT_CHECK(std::isfinite(v.head_yaw) && std::isfinite(v.head_pitch),
                     "ReorientingLocalization::relearn_background: view ", i, " has head readings (", v.head_yaw,
                     ", ", v.head_pitch, "), which must be finite");
      const CameraView<Scalar> now = camera_view(v.pose, v.head_yaw, v.head_pitch, params_.mount);
      try {
        perceive_on(fresh, v.image, v.pose, v.head_yaw, v.head_pitch, v.obstacles, seen);
        fresh.update(seen.tiles, motion_to(last, now), v.pose, PoseTrust::caller);
      } catch (const InvalidArgument& e) {
        throw InvalidArgument(detail::concat("ReorientingLocalization::relearn_background: view ", i, ": ", e.what()));
      }
      last = now;
    }
    params_.room_awareness = p;
    feature_ = std::move(fresh);
    last_view_.reset();
    gate_evidence_.set_neutral(mcl_.symmetry_group().order());
  }

  /// Where the head should look next (look_direction.hpp): the yaw whose view best separates the two
  /// twins the last cycle's fused evidence finds most likely, for the last cycle's estimate, or "train
  /// here". `current_yaw` and `head_pitch` are the head's now.
  /// Before the first cycle the evidence is neutral and the estimate the origin.
  LookSuggestion<Scalar> suggest_look(Scalar current_yaw, Scalar head_pitch, const LookParams<Scalar>& p = {}) const {
    return reorient::suggest_look(feature_.cylinder(), feature_.model(), mcl_.symmetry_group().order(), out_.fused,
                                  out_.estimate.pose, current_yaw, head_pitch, params_.mount, p);
  }

  /// The localization, e.g. to initialise it or to replace the belief; marks nothing.
  Mcl& localization() { return mcl_; }
  const Mcl& localization() const { return mcl_; }
  const Feature& feature() const { return feature_; }
  const ReorientationController<Scalar>& controller() const { return controller_; }
  const Perception<Scalar>& perception() const { return seen_; }
  const Params& params() const { return params_; }
  const PinholeCamera<Scalar>& camera() const { return camera_; }

 private:
  static const Params& checked(const Params& p, const std::vector<ViewRegion>& regions) {
    p.validate();
    REORIENT_CHECK(!p.gate_injection || p.controller.injection_gate != InjectionGateKind::goal_confidences ||
                       !regions.empty(),
                   "ReorientingLocalization: controller.injection_gate is goal_confidences but no goal regions were "
                   "given (pass the wall regions of the goals to the constructor)");
    return p;
  }

  static CameraMotion<Scalar> motion_to(const std::optional<CameraView<Scalar>>& last, const CameraView<Scalar>& now) {
    return last ? CameraMotion<Scalar>{*last, now} : CameraMotion<Scalar>::stationary(now);
  }

  /// The image cut into `feature`'s tiles (§3.4.1–3.4.2) as seen from `pose` with these head readings.
  void perceive_on(const Feature& feature, const ImageView& image, const Pose& pose, Scalar head_yaw,
                   Scalar head_pitch, const std::vector<ObstacleDisc<Scalar>>& obstacles, Perception<Scalar>& out) const {
    perceive(image, feature.cylinder(), pose, head_extrinsics(params_.mount, head_yaw, head_pitch), camera_,
             params_.perception, obstacles, out);
  }

  void apply(const ReorientationDecision& d) {
    if (d.command == ReorientationCommand::flip) mcl_.flip(d.m);
    if (d.command == ReorientationCommand::purge) mcl_.purge();
    if (d.reset_confidences) feature_.reset_confidences();
    // The evidence was about the estimate before the command: the gate waits for fresh evidence
    // (neutral evidence vetoes every injected hypothesis).
    if (d.command != ReorientationCommand::none) gate_evidence_.set_neutral(mcl_.symmetry_group().order());
  }

  /// Whether the jump guard (jump_guard.hpp) lets this cycle train: no jump of the estimate against the
  /// previous estimate moved by the odometry within the last settle_s. Always true without the guard.
  bool steady_estimate(const LocalizationFrame<Scalar>& in, const Pose& est) {
    if (!params_.controller.jump_guard) return true;
    const JumpGuardParams<Scalar>& g = *params_.controller.jump_guard;
    if (last_estimate_) {
      const Pose d = (*last_estimate_ * in.odometry).inverse() * est;
      if (d.translation().norm() > g.max_shift || std::abs(d.heading()) > g.max_turn) {
        last_jump_ = in.time;
        return false;  // the cycle that jumps never trains, whatever settle_s
      }
    }
    return !last_jump_ || in.time - *last_jump_ >= g.settle_s;
  }

  void localization_reset() {
    last_estimate_.reset();  // a new belief: nothing to compare the next estimate with
    reset_pending_ = true;
    trusted_next_ = false;
    feature_.reset_confidences();
    gate_evidence_.set_neutral(mcl_.symmetry_group().order());
    last_view_.reset();
  }

  Mcl mcl_;
  PinholeCamera<Scalar> camera_;
  Params params_;
  Feature feature_;
  ReorientationController<Scalar> controller_;
  SymmetryEvidence<Scalar> gate_evidence_;
  Pose gate_estimate_{};
  Perception<Scalar> seen_{};
  std::vector<SymmetryEvidence<Scalar>> evidence_;
  std::optional<CameraView<Scalar>> last_view_;
  std::optional<Pose> last_estimate_;  ///< after the last cycle's command, for the jump guard
  std::optional<Scalar> last_jump_;    ///< time of the last jump the guard saw
  LocalizationCycle<Scalar> out_{};
  bool trusted_next_{false};
  bool reset_pending_{false};
};

}  // namespace reorient
