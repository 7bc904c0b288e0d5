// One closed-loop trial: simulated NAO → rendered image → room-awareness, simulated percepts → MCL,
// fused evidence → reorientation controller → commands back into the MCL (thesis §4.3).
#include "reorient/trials/trial.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/belief/mcl/monte_carlo_localization.hpp"
#include "reorient/belief/mcl/odometry_motion_model.hpp"
#include "reorient/belief/mcl/spl_field.hpp"
#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/belief/mcl/spl_sensor_model.hpp"
#include "reorient/belief/reorientation.hpp"
#include "reorient/features/room_awareness/histogram_extraction.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"
#include "reorient/sim/room.hpp"
#include "reorient/vision/opencv_image.hpp"

namespace reorient::trials {

namespace {

using Mcl = MonteCarloLocalization<double, OdometryMotionModel<double>, SplSensorModel<double>>;

/// An independent 32-bit seed per stream (MCL, percepts, room-awareness, frame noise) of one trial, so
/// that the streams do not share a generator and adding draws to one leaves the others unchanged.
std::uint32_t stream_seed(std::uint64_t trial_seed, std::uint32_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(trial_seed), static_cast<std::uint32_t>(trial_seed >> 32), stream};
  std::uint32_t out[1];
  seq.generate(out, out + 1);
  return out[0];
}

/// Everything the robot runs, and the loop of one frame.
class Loop {
 public:
  Loop(const Scenario& s, const sim::World& world, std::uint64_t seed, const TrialObserver* observer)
      : s_(s),
        world_(world),
        group_(world.field.symmetry_group()),
        camera_(PinholeCamerad::nao_v4(s.width, s.height)),
        mcl_(OdometryMotionModel<double>(), SplSensorModel<double>(world.field), group_),
        mcl_rng_(stream_seed(seed, 1)),
        percept_rng_(stream_seed(seed, 2)),
        frame_seed_(stream_seed(seed, 3)),
        controller_(group_.order()),
        feature_(make_feature(stream_seed(seed, 4))),
        hook_evidence_(group_.order()),
        observer_(observer && observer->on_frame ? observer : nullptr),
        training_frames_(static_cast<long>(std::lround(s.training_s * s.frame_rate))) {
    if (observer_)
      for (double t : observer_->image_times)
        image_frames_.push_back(training_frames_ + static_cast<long>(std::lround(t * s.frame_rate)));
    // Sample every pixel at batch resolutions; from 320 px on every 2nd (tiles stay well sampled).
    perception_.histogram.step = s.width >= 320 ? 2 : 1;
  }

  RoomAwarenessd make_feature(std::uint32_t seed) const {
    RoomAwarenessParams<double> p;
    p.seed = seed;
    p.cylinder = trial_cylinder_params();
    return RoomAwarenessd(group_, p);
  }

  double head_yaw(double t) const {
    return s_.head_amplitude * std::sin(2 * pi_v<double> * t / s_.head_period_s);
  }

  /// The training phase (§4.3): the localization starts at the truth and the background is trained
  /// with the pose trusted; the controller is not consulted (nothing is wrong yet).
  void train(const Pose2d& truth) {
    mcl_.initialize_around(truth, 0.05, 0.03, mcl_rng_);
    prev_estimate_ = mcl_.estimate().pose;
    for (long k = 0; k < training_frames_; ++k) frame(truth, /*trusted=*/true, nullptr);
  }

  /// Start of the trial phase: keep the trained background, start everything else afresh — a new
  /// feature (so no view particle or confidence carries knowledge over from training) and a new
  /// controller — and, for a wrong-side start, move the whole belief to its twin.
  void start_trial() {
    RoomAwarenessd fresh = make_feature(stream_seed(frame_seed_, 5));
    fresh.set_model(feature_.model());
    feature_ = std::move(fresh);
    feature_fresh_ = true;
    if (s_.start_on_twin) {
      Mcl::Belief twin = mcl_.particles();
      for (auto& p : twin) p.pose = group_.apply(1, p.pose);
      mcl_.set_particles(std::move(twin));
    }
    prev_estimate_ = mcl_.estimate().pose;
    hook_evidence_.set_neutral(group_.order());
    have_prev_ = false;
    trusted_next_ = false;
  }

  struct Step {
    ReorientationDecision decision;
    bool estimate_right{false};  ///< the estimate was on the true reflection when the decision was taken
  };

  /// One frame at trial time `time`. With `controller_time` null the controller is not run.
  Step frame(const Pose2d& truth, bool trusted, const double* controller_time) {
    const double t = static_cast<double>(frame_) / s_.frame_rate;
    const double yaw = head_yaw(t), pitch = s_.head_pitch;

    // Self-localization: the robot stands, so odometry reports no motion (the motion model's noise
    // floor still diffuses the particles a little, as on a real robot).
    simulate_percepts(world_.field, truth, noise_, percept_rng_, percepts_, yaw);
    if (s_.goal_known)
      mcl_.set_injection_hook(injection_gate(group_, hook_evidence_, hook_estimate_, controller_.params()));
    else
      mcl_.clear_injection_hook();
    mcl_.step(Pose2d(), percepts_, mcl_rng_);
    const ParticleCluster<double> est = mcl_.estimate();

    // Room-awareness: render what the camera really sees, perceive it with the estimate's projection.
    sim::RenderParams rp;
    rp.gain = 1.0 + 0.04 * std::sin(0.7 * frame_);  // slow exposure drift
    const cv::Mat bgr = sim::render(world_, truth, yaw, pitch, camera_, mount_, rp,
                                    frame_seed_ + static_cast<std::uint32_t>(frame_));
    const cv::Mat yuyv = sim::to_yuyv(bgr);
    perceive(view_of(yuyv, PixelFormat::YUYV), feature_.cylinder(), est.pose, sim::head_extrinsics(mount_, yaw, pitch),
             camera_, perception_, seen_);
    const CameraView<double> now = camera_view(est.pose, yaw, pitch, mount_);
    const CameraMotion<double> motion =
        have_prev_ ? CameraMotion<double>{camera_view(prev_estimate_, prev_yaw_, pitch, mount_), now}
                   : CameraMotion<double>::stationary(now);
    const bool train_now = controller_time ? trusted_next_ : trusted;
    std::shared_ptr<const RoomAwarenessd> feature_start;
    if (observer_ && feature_fresh_) feature_start = std::make_shared<const RoomAwarenessd>(feature_);
    feature_fresh_ = false;
    const SymmetryEvidence<double> fused = combine(feature_.update(seen_.tiles, motion, est.pose, train_now));

    Step out;
    out.estimate_right = group_.closest_element(truth, est.pose) == 0;
    hook_evidence_ = fused;
    hook_estimate_ = est.pose;
    if (controller_time) {
      ReorientationInput<double> in;
      in.evidence = fused;
      in.cluster_weight = std::clamp(est.weight, 0.0, 1.0);
      in.cluster_spread = std::sqrt(std::max(0.0, est.covariance(0, 0) + est.covariance(1, 1)));
      const auto w = reflection_weights(mcl_.particles(), split_by_reflection(mcl_.particles(), group_, est.pose),
                                        group_.order());
      in.twin_weight = std::clamp(1.0 - w[0], 0.0, 1.0);
      in.time = *controller_time;
      out.decision = controller_.step(in);
    }
    if (observer_) {
      FrameRecord r;
      r.motion = motion;
      r.feature_start = std::move(feature_start);
      record(std::move(r), truth, yaw, pitch, est.pose, fused, train_now, out.decision, bgr);
    }
    if (controller_time) {
      if (out.decision.command == ReorientationCommand::flip) mcl_.flip(out.decision.m);
      if (out.decision.command == ReorientationCommand::purge) mcl_.purge();
      if (out.decision.reset_confidences) feature_.reset_confidences();
      if (out.decision.command != ReorientationCommand::none) {
        // The evidence was about the estimate before the command: the injection gate waits for fresh
        // evidence (neutral evidence vetoes every hypothesis).
        hook_evidence_.set_neutral(group_.order());
      }
      trusted_next_ = out.decision.train_background;
    }
    prev_estimate_ = out.decision.command == ReorientationCommand::none ? est.pose : mcl_.estimate().pose;
    prev_yaw_ = yaw;
    have_prev_ = true;
    ++frame_;
    return out;
  }

  /// Hands the observer a copy of what this frame did; reads state only, draws no random numbers.
  void record(FrameRecord r, const Pose2d& truth, double yaw, double pitch, const Pose2d& estimate,
              const SymmetryEvidence<double>& fused, bool train_now, const ReorientationDecision& decision,
              const cv::Mat& bgr) {
    r.frame = static_cast<int>(frame_);
    r.phase = frame_ < training_frames_ ? TrialPhase::training : TrialPhase::trial;
    r.time = static_cast<double>(frame_ - training_frames_) / s_.frame_rate;
    r.head_yaw = yaw;
    r.truth = truth;
    r.estimate = estimate;
    r.confidence = fused.confidence;
    r.evidence_available = fused.available;
    r.decision = decision;
    r.decision.train_background = train_now;  // what this frame trained with (always on in training)
    r.view_particles = feature_.filter().particles();
    const Cylinder<double>& cyl = feature_.cylinder();
    if (const auto v = expected_view_point(cyl, camera_view(estimate, yaw, pitch, mount_)))
      for (int m = 0; m < group_.order(); ++m)
        r.expected_views.push_back(WallPoint<double>{wrap_angle(v->theta + group_.angle(m)), v->z});
    r.true_view = expected_view_point(cyl, camera_view(truth, yaw, pitch, mount_));
    r.confidence_window = std::min(feature_.params().confidence.window, pi_v<double> / group_.order());
    for (const auto& t : seen_.tiles) r.perceived_tiles.push_back(t.first);
    r.perceived = seen_.tiles;
    r.true_camera = camera_view(truth, yaw, pitch, mount_);
    r.mcl_particles.assign(mcl_.particles().begin(), mcl_.particles().end());
    if (std::find(image_frames_.begin(), image_frames_.end(), frame_) != image_frames_.end()) {
      r.image = bgr.clone();
      r.projection = seen_.projection;
    }
    observer_->on_frame(r);
  }

  Pose2d estimate() const { return mcl_.estimate().pose; }
  const SymmetryGroupd& group() const { return group_; }

 private:
  const Scenario& s_;
  const sim::World& world_;
  SymmetryGroupd group_;
  PinholeCamerad camera_;
  CameraMount<double> mount_{};
  Mcl mcl_;
  std::mt19937 mcl_rng_, percept_rng_;
  std::uint32_t frame_seed_;
  ReorientationControllerd controller_;
  RoomAwarenessd feature_;
  PerceptNoise<double> noise_{};
  SplPercepts<double> percepts_{};
  PerceptionParams<double> perception_{};
  Perception<double> seen_{};
  SymmetryEvidence<double> hook_evidence_;
  Pose2d hook_estimate_{};
  Pose2d prev_estimate_{};
  double prev_yaw_{0};
  bool have_prev_{false};
  bool trusted_next_{false};
  bool feature_fresh_{true};  ///< the feature has not seen a frame yet (the observer gets a copy of it)
  long frame_{0};
  const TrialObserver* observer_;
  long training_frames_;
  std::vector<long> image_frames_;  ///< global frame indices whose record carries the image
};

}  // namespace

const char* to_string(ReorientationCommand c) {
  switch (c) {
    case ReorientationCommand::flip: return "flip";
    case ReorientationCommand::purge: return "purge";
    default: return "none";
  }
}

sim::World make_world(std::uint32_t room_seed) {
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  return sim::World(field, sim::Room::generate(field, room_seed));
}

TrialResult run_trial(const Scenario& scenario, std::uint64_t trial_seed, std::uint32_t room_seed) {
  scenario.validate();
  const sim::World world = make_world(room_seed);
  return run_trial(scenario, world, trial_seed);
}

CylinderParams<double> trial_cylinder_params() { return RoomAwarenessParams<double>{}.cylinder; }

TrialResult run_trial(const Scenario& scenario, const sim::World& world, std::uint64_t trial_seed) {
  return run_trial(scenario, world, trial_seed, TrialObserver{});
}

TrialResult run_trial(const Scenario& scenario, const sim::World& world, std::uint64_t trial_seed,
                      const TrialObserver& observer) {
  scenario.validate();
  REORIENT_CHECK(world.field.on_carpet(scenario.start.translation()), "run_trial: scenario '", scenario.name,
                 "' starts off the carpet at (", scenario.start.x(), ", ", scenario.start.y(), ")");
  const Pose2d truth = scenario.start;
  Loop loop(scenario, world, trial_seed, &observer);
  loop.train(truth);
  loop.start_trial();

  TrialResult r;
  r.seed = trial_seed;
  const double dt = 1.0 / scenario.frame_rate;
  const int frames = static_cast<int>(std::lround(scenario.timeout_s * scenario.frame_rate));
  std::optional<int> stop_at;
  for (int k = 0; k < frames && (!stop_at || k < *stop_at); ++k) {
    const double time = k * dt;
    const auto step = loop.frame(truth, false, &time);
    ++r.frames;
    const ReorientationCommand c = step.decision.command;
    if (c == ReorientationCommand::flip && step.estimate_right) r.false_flip = true;
    if (c != ReorientationCommand::none && r.first_command == ReorientationCommand::none) {
      r.first_command = c;
      r.time_to_command_s = time;
      r.estimate_right_at_command = step.estimate_right;
      stop_at = k + 1 + static_cast<int>(std::lround(scenario.observe_after_command_s * scenario.frame_rate));
    }
  }
  const Pose2d est = loop.estimate();
  r.final_on_true_reflection = loop.group().closest_element(truth, est) == 0;
  r.final_pose_error_m = (est.translation() - truth.translation()).norm();
  const bool right_first = scenario.start_on_twin ? r.first_command == ReorientationCommand::flip
                                                  : r.first_command != ReorientationCommand::flip;
  r.correct = right_first && r.final_on_true_reflection;
  r.failed = scenario.start_on_twin && r.first_command == ReorientationCommand::none;
  r.wrong_command = r.first_command != ReorientationCommand::none && !right_first;
  return r;
}

}  // namespace reorient::trials
