// One closed-loop trial: the simulated robot (motion, falls, penalties, kidnapping) → rendered image and
// simulated percepts → ReorientingLocalization (MCL + room-awareness + controller) → commands back into
// the MCL (thesis §4.3).
#include "reorient/trials/trial.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/behaviour/reorienting_localization.hpp"
#include "reorient/belief/mcl/monte_carlo_localization.hpp"
#include "reorient/belief/mcl/odometry_motion_model.hpp"
#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/belief/mcl/spl_sensor_model.hpp"
#include "reorient/sim/room.hpp"
#include "reorient/world/spl_field.hpp"
#include "site.hpp"
#include "reorient/vision/opencv_image.hpp"

namespace reorient::trials {

namespace {

/// An independent 32-bit seed per stream (MCL, percepts, room-awareness, frame noise, true motion) of one
/// trial, so that the streams do not share a generator and adding draws to one leaves the others unchanged.
std::uint32_t stream_seed(std::uint64_t trial_seed, std::uint32_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(trial_seed), static_cast<std::uint32_t>(trial_seed >> 32), stream};
  std::uint32_t out[1];
  seq.generate(out, out + 1);
  return out[0];
}

bool same_cylinder(const CylinderParams<double>& a, const CylinderParams<double>& b) {
  return a.radius == b.radius && a.rows == b.rows && a.columns == b.columns && a.z_min == b.z_min &&
         a.z_max == b.z_max && a.first_column_angle == b.first_column_angle && a.center == b.center;
}

/// Uniform in [0, 1) from the raw 32-bit output (the std distributions are implementation-defined).
double unit(std::mt19937& rng) { return static_cast<double>(rng()) / 4294967296.0; }
/// Standard normal by Box–Muller from two raw draws, for the same reason.
double normal(std::mt19937& rng) {
  const double u1 = 1.0 - unit(rng), u2 = unit(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * pi_v<double> * u2);
}

/// The simulated robot's body: where it truly is and what its legs report. Scripted by the scenario, not
/// by the robot's belief, so that every trial walks the same path whatever the localization thinks.
class Body {
 public:
  Body(const Scenario& s, std::uint32_t seed)
      : s_(s), truth_(s.start), rng_(seed), target_(s.walk_to) {
    OdometryNoise<double> n = OdometryNoise<double>::none();
    n.trans_from_trans = s.odometry_noise_trans;
    n.rot_from_rot = s.odometry_noise_rot;
    n.rot_from_trans = s.odometry_noise_rot;
    n.trans_from_rot = 0.2 * s.odometry_noise_trans;
    true_motion_ = OdometryMotionModel<double>(n);
  }

  /// One frame of dt seconds: the commanded step (returned: the odometry) and the true step (applied).
  Pose2d step(double dt) {
    if (s_.motion != TrialMotion::walk) return Pose2d();
    const Eigen::Vector2d to = target_ - truth_.translation();
    if (to.norm() < 0.05) {
      target_ = (target_ - s_.walk_to).norm() < 1e-9 ? s_.walk_from : s_.walk_to;
      return Pose2d();
    }
    const double bearing = angle_diff(std::atan2(to.y(), to.x()), truth_.heading());
    const double turn = std::clamp(bearing, -s_.turn_speed * dt, s_.turn_speed * dt);
    // Walk only when roughly facing the target; otherwise turn on the spot.
    const double forward = std::abs(bearing) < 0.3 ? std::min(s_.walk_speed * dt, to.norm()) : 0.0;
    const Pose2d commanded(forward, 0.0, turn);
    truth_ = true_motion_.sample(truth_, commanded, rng_);
    return commanded;
  }

  const Pose2d& truth() const { return truth_; }
  void place(const Pose2d& p) { truth_ = p; }
  std::mt19937& rng() { return rng_; }

 private:
  const Scenario& s_;
  Pose2d truth_;
  std::mt19937 rng_;
  Eigen::Vector2d target_;
  OdometryMotionModel<double> true_motion_;
};

template <class Site>
class Run {
 public:
  using Robot = ReorientingLocalization<typename Site::Mcl>;

  Run(const Scenario& s, const TrialWorld& world, std::uint64_t seed, const TrialObserver* observer)
      : s_(s),
        world_(world),
        site_(world),
        camera_(PinholeCamerad::nao_v4(s.width, s.height)),
        robot_(site_.make_mcl(s.robot), camera_, robot_params(s, world, stream_seed(seed, 4))),
        mcl_rng_(stream_seed(seed, 1)),
        percept_rng_(stream_seed(seed, 2)),
        frame_seed_(stream_seed(seed, 3)),
        body_(s, stream_seed(seed, 6)),
        observer_(observer && observer->on_frame ? observer : nullptr),
        training_frames_(std::lround(s.training_s * s.frame_rate)) {
    if (observer_)
      for (double t : observer_->image_times)
        image_frames_.push_back(training_frames_ + std::lround(t * s.frame_rate));
  }

  static ReorientingLocalizationParams<double> robot_params(const Scenario& s, const TrialWorld& w,
                                                             std::uint32_t feature_seed) {
    ReorientingLocalizationParams<double> p;
    if (s.robot) {
      p = reorienting_localization_params(*s.robot, s.goal_known);
      // A configuration that leaves the cylinder at the library default (the SPL field's) gets the
      // world's: a file written for the field then also runs in the arena, whose 6-fold group needs a
      // multiple of 6 columns about its own centre. An explicit cylinder is used as given.
      if (same_cylinder(p.room_awareness.cylinder, CylinderParams<double>{})) p.room_awareness.cylinder = w.cylinder;
    } else {
      p.room_awareness.cylinder = w.cylinder;
      // Sample every pixel at batch resolutions; from 320 px on every 2nd (tiles stay well sampled).
      p.perception.histogram.step = s.width >= 320 ? 2 : 1;
    }
    p.room_awareness.seed = feature_seed;
    p.gate_injection = s.goal_known;
    return p;
  }

  double head_yaw(double t) const { return s_.head_amplitude * std::sin(2 * pi_v<double> * t / s_.head_period_s); }

  /// The training phase (§4.3): the localization starts at the truth and the background is trained
  /// with the pose trusted; the controller is not consulted (nothing is wrong yet).
  void train() {
    robot_.localization().initialize_around(body_.truth(), 0.05, 0.03, mcl_rng_);
    for (long k = 0; k < training_frames_; ++k) frame(std::nullopt);
  }

  /// The event that starts the trial phase.
  void start_trial() {
    const SymmetryGroupd& g = world_.group;
    switch (s_.event) {
      case TrialEvent::none:
      case TrialEvent::twin_belief: {
        // The game starts: a fresh feature on the trained background (no view particle or confidence
        // carries knowledge over from training) and, for a wrong-side start, the belief on a twin.
        robot_.restart_feature(stream_seed(frame_seed_, 5));
        feature_fresh_ = true;
        if (s_.event == TrialEvent::twin_belief) {
          const int n = g.order();
          start_twin_ = n == 2 ? 1 : 1 + static_cast<int>(body_.rng()() % static_cast<std::uint32_t>(n - 1));
          auto twin = robot_.localization().particles();
          for (auto& p : twin) p.pose = g.apply(start_twin_, p.pose);
          robot_.localization().set_particles(std::move(twin));
        }
        break;
      }
      case TrialEvent::kidnap_twin: body_.place(g.apply(1, body_.truth())); break;
      case TrialEvent::fall: {
        const Pose2d t = body_.truth();
        const double turn = pi_v<double> * (2 * unit(body_.rng()) - 1);
        const double dx = s_.fall_position_sigma * normal(body_.rng());
        const double dy = s_.fall_position_sigma * normal(body_.rng());
        body_.place(Pose2d(t.x() + dx, t.y() + dy, t.heading() + turn));
        robot_.reset_orientation(mcl_rng_);
        unavailable_until_ = s_.fall_s;
        break;
      }
      case TrialEvent::penalty: unavailable_until_ = s_.penalty_s; break;
    }
  }

  struct Step {
    ReorientationDecision decision;
    bool estimate_right{false};        ///< the estimate was on the true reflection when the decision was taken
    bool estimate_right_after{false};  ///< … after the command was applied
  };

  /// One frame; `trial_time` is empty during training (pose trusted, controller not consulted).
  Step frame(std::optional<double> trial_time) {
    const double dt = 1.0 / s_.frame_rate;
    const double t = static_cast<double>(frame_) * dt;
    const double yaw = head_yaw(t), pitch = s_.head_pitch;
    const bool away = trial_time && *trial_time < unavailable_until_;
    const bool fallen = away && s_.event == TrialEvent::fall;
    const bool penalised = away && s_.event == TrialEvent::penalty;
    if (trial_time && unavailable_until_ > 0 && !away) come_back();

    LocalizationFrame<double> in;
    in.odometry = away ? Pose2d() : body_.step(dt);
    in.head_yaw = yaw;
    in.head_pitch = pitch;
    in.fallen = fallen;
    in.penalised = penalised;
    in.time = trial_time.value_or(t - static_cast<double>(training_frames_) * dt);
    in.pose_trusted = !trial_time;
    const Pose2d& truth = body_.truth();
    percepts_.clear();
    if (!away) site_.simulate(truth, yaw, percept_rng_, percepts_);
    cv::Mat bgr, yuyv;
    if (!away) {
      // Room-awareness input: what the camera really sees.
      sim::RenderParams rp;
      rp.gain = 1.0 + 0.04 * std::sin(0.7 * static_cast<double>(frame_));  // slow exposure drift
      bgr = sim::render(world_.world, truth, yaw, pitch, camera_, robot_.params().mount, rp,
                        frame_seed_ + static_cast<std::uint32_t>(frame_));
      yuyv = sim::to_yuyv(bgr);
      in.image = view_of(yuyv, PixelFormat::YUYV);
    }
    std::shared_ptr<const RoomAwarenessd> feature_start;
    if (observer_ && feature_fresh_) feature_start = std::make_shared<const RoomAwarenessd>(robot_.feature());
    feature_fresh_ = false;

    const LocalizationCycle<double>& c = robot_.cycle(in, percepts_, mcl_rng_);
    Step out;
    out.decision = c.decision;
    out.estimate_right = world_.group.closest_element(truth, c.estimate.pose) == 0;
    // Without a command the belief is as the decision saw it; only a command needs a fresh estimate.
    out.estimate_right_after =
        c.decision.command == ReorientationCommand::none
            ? out.estimate_right
            : world_.group.closest_element(truth, robot_.localization().estimate().pose) == 0;
    if (observer_) record(c, in, std::move(feature_start), bgr);
    ++frame_;
    return out;
  }

  /// The end of a fall (standing again where it fell) or a penalty (the re-entry).
  void come_back() {
    unavailable_until_ = 0;
    if (s_.event != TrialEvent::penalty) return;
    // SPL re-entry: on the centre line at a sideline, facing the field; the side is the referee's.
    const double y = site_.sideline_y();
    const Pose2d a(0.0, -y, pi_v<double> / 2);
    const Pose2d b = world_.group.apply(1, a);
    body_.place(body_.rng()() % 2 ? b : a);
    robot_.reinitialize({a, b}, 0.1, 0.05, mcl_rng_);
  }

  /// Hands the observer a copy of what this frame did; reads state only, draws no random numbers.
  void record(const LocalizationCycle<double>& c, const LocalizationFrame<double>& in,
              std::shared_ptr<const RoomAwarenessd> feature_start, const cv::Mat& bgr) {
    FrameRecord r;
    r.frame = static_cast<int>(frame_);
    r.phase = frame_ < training_frames_ ? TrialPhase::training : TrialPhase::trial;
    r.time = in.time;
    r.head_yaw = in.head_yaw;
    r.truth = body_.truth();
    r.estimate = c.estimate.pose;
    r.fallen = in.fallen;
    r.penalised = in.penalised;
    r.confidence = c.fused.confidence;
    r.evidence_available = c.fused.available;
    r.decision = c.decision;
    r.decision.train_background = c.trained;  // what this frame trained with
    const Perception<double>& seen = robot_.perception();
    record_views(r, robot_.feature(), seen, robot_.params().mount, in.head_pitch);
    r.motion = c.motion;
    r.feature_start = std::move(feature_start);
    r.mcl_particles.assign(robot_.localization().particles().begin(), robot_.localization().particles().end());
    if (!bgr.empty() && std::find(image_frames_.begin(), image_frames_.end(), frame_) != image_frames_.end()) {
      r.image = bgr.clone();
      r.projection = seen.projection;
    }
    observer_->on_frame(r);
  }

  Pose2d estimate() const { return robot_.localization().estimate().pose; }
  const Pose2d& truth() const { return body_.truth(); }
  int start_twin() const { return start_twin_; }

 private:
  const Scenario& s_;
  const TrialWorld& world_;
  Site site_;
  PinholeCamerad camera_;
  Robot robot_;
  std::mt19937 mcl_rng_, percept_rng_;
  std::uint32_t frame_seed_;
  Body body_;
  typename Site::Percepts percepts_{};
  const TrialObserver* observer_;
  long training_frames_;
  std::vector<long> image_frames_;  ///< global frame indices whose record carries the image
  long frame_{0};
  bool feature_fresh_{true};  ///< the feature has not seen a frame yet (the observer gets a copy of it)
  double unavailable_until_{0};  ///< trial time until which the robot lies or is off the field
  int start_twin_{0};
};

template <class Site>
TrialResult run_with(const Scenario& scenario, const TrialWorld& world, std::uint64_t trial_seed,
                     const TrialObserver& observer) {
  Run<Site> run(scenario, world, trial_seed, &observer);
  run.train();
  run.start_trial();

  TrialResult r;
  r.seed = trial_seed;
  r.start_twin = run.start_twin();
  const double dt = 1.0 / scenario.frame_rate;
  const long frames = std::lround(scenario.timeout_s * scenario.frame_rate);
  std::optional<long> stop_at;
  for (long k = 0; k < frames && (!stop_at || k < *stop_at); ++k) {
    const double time = static_cast<double>(k) * dt;
    const auto step = run.frame(time);
    ++r.frames;
    const ReorientationCommand c = step.decision.command;
    if (c == ReorientationCommand::flip && step.estimate_right) r.false_flip = true;
    if (c != ReorientationCommand::none && r.first_command == ReorientationCommand::none) {
      r.first_command = c;
      r.time_to_command_s = time;
      r.estimate_right_at_command = step.estimate_right;
      r.estimate_right_after_command = step.estimate_right_after;
      stop_at = k + 1 + std::lround(scenario.observe_after_command_s * scenario.frame_rate);
    }
  }
  const Pose2d est = run.estimate();
  r.final_on_true_reflection = world.group.closest_element(run.truth(), est) == 0;
  r.final_pose_error_m = (est.translation() - run.truth().translation()).norm();
  const bool right_first =
      (r.first_command == ReorientationCommand::flip && !r.estimate_right_at_command &&
       r.estimate_right_after_command) ||
      (r.first_command == ReorientationCommand::purge && r.estimate_right_at_command);
  r.correct = r.final_on_true_reflection && (right_first || r.first_command == ReorientationCommand::none);
  r.failed = r.first_command == ReorientationCommand::none && !r.final_on_true_reflection;
  r.wrong_command = r.first_command != ReorientationCommand::none && !right_first;
  return r;
}

}  // namespace

void record_views(FrameRecord& r, const RoomAwarenessd& feature, const Perception<double>& seen,
                  const CameraMount<double>& mount, double head_pitch) {
  const SymmetryGroupd& g = feature.group();
  const Cylinder<double>& cyl = feature.cylinder();
  r.view_particles = feature.filter().particles();
  r.expected_views.clear();
  if (const auto v = expected_view_point(cyl, camera_view(r.estimate, r.head_yaw, head_pitch, mount)))
    for (int m = 0; m < g.order(); ++m)
      r.expected_views.push_back(WallPoint<double>{wrap_angle(v->theta + g.angle(m)), v->z});
  r.true_camera = camera_view(r.truth, r.head_yaw, head_pitch, mount);
  r.true_view = expected_view_point(cyl, r.true_camera);
  r.confidence_window = std::min(feature.params().confidence.window, pi_v<double> / g.order());
  r.perceived_tiles.clear();
  for (const auto& t : seen.tiles) r.perceived_tiles.push_back(t.first);
  r.perceived = seen.tiles;
}

const char* to_string(ReorientationCommand c) {
  switch (c) {
    case ReorientationCommand::flip: return "flip";
    case ReorientationCommand::purge: return "purge";
    default: return "none";
  }
}

TrialResult run_trial(const Scenario& scenario, std::uint64_t trial_seed, std::uint32_t room_seed) {
  scenario.validate();
  const TrialWorld world = make_world(scenario, room_seed);
  return run_trial(scenario, world, trial_seed);
}

TrialResult run_trial(const Scenario& scenario, const TrialWorld& world, std::uint64_t trial_seed) {
  return run_trial(scenario, world, trial_seed, TrialObserver{});
}

TrialResult run_trial(const Scenario& scenario, const TrialWorld& world, std::uint64_t trial_seed,
                      const TrialObserver& observer) {
  scenario.validate();
  REORIENT_CHECK(scenario.world == world.name, "run_trial: scenario '", scenario.name, "' is set in world '",
                 scenario.world, "', got a world of '", world.name, "'");
  check_start(scenario, world);
  if (world.name == "spl_2012") return run_with<SplSite>(scenario, world, trial_seed, observer);
  return run_with<ArenaSite>(scenario, world, trial_seed, observer);
}

}  // namespace reorient::trials
