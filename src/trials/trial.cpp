// One closed-loop trial: the simulated body (body.hpp) → rendered image and simulated percepts →
// ReorientingLocalization (MCL + room-awareness + controller) → commands back into the MCL (thesis §4.3).
#include "reorient/trials/trial.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <type_traits>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/behaviour/reorienting_localization.hpp"
#include "reorient/features/team_ball.hpp"
#include "reorient/plots/frame.hpp"
#include "reorient/trials/body.hpp"
#include "reorient/sim/camera_response.hpp"
#include "reorient/sim/line_pixels.hpp"
#include "reorient/sim/field_robots.hpp"
#include "reorient/vision/opencv_image.hpp"
#include "draws.hpp"
#include "site.hpp"
#include "reorient/sim/true_camera.hpp"

namespace reorient::trials {

namespace {

using sim::CameraOffsets;
using sim::TorsoSway;
using sim::reproject;

bool same_cylinder(const CylinderParams<double>& a, const CylinderParams<double>& b) {
  return a.radius == b.radius && a.rows == b.rows && a.columns == b.columns && a.z_min == b.z_min &&
         a.z_max == b.z_max && a.first_column_angle == b.first_column_angle && a.center == b.center;
}

template <class Site>
class Run {
 public:
  using Robot = ReorientingLocalization<typename Site::Mcl>;

  Run(const Scenario& s, const TrialWorld& world, std::uint64_t seed, const TrialObserver* observer)
      : s_(s),
        world_(world),
        levels_(s.levels()),
        site_(world, levels_),
        camera_(PinholeCamerad::nao_v4(s.width, s.height)),
        robot_(make_robot(site_, camera_, s, world, stream_seed(seed, 4))),
        mcl_rng_(stream_seed(seed, 1)),
        percept_rng_(stream_seed(seed, 2)),
        frame_seed_(stream_seed(seed, 3)),
        body_(s, stream_seed(seed, 6)),
        observer_(observer && observer->on_frame ? observer : nullptr),
        training_frames_(std::lround(s.training_s * s.frame_rate)),
        offsets_(trial_offsets(s, levels_, stream_seed(seed, 7))),
        reading_rng_(stream_seed(seed, 8)),
        line_rng_(stream_seed(seed, 14)) {
    if (levels_.camera) response_.emplace(*levels_.camera, stream_seed(seed, 9));
    if (s.peer) {
      if constexpr (std::is_same_v<typename Site::Percepts, SplPercepts<double>>)
        peer_ = s.peer->make(world.world.field, stream_seed(seed, 15));
      REORIENT_CHECK(peer_, "Scenario '", s.name, "': the peer localization '", s.peer->name,
                     "' runs on the SPL field only");
    }
    std::mt19937 phases(stream_seed(seed, 10));
    light_phase_ = 2 * pi_v<double> * unit(phases);
    gradient_phase_ = 2 * pi_v<double> * unit(phases);
    if (levels_.crowd) {
      const sim::World& w = world.world;
      // People keep out of the field lines (SPL) or the arena's bounding box.
      const Eigen::Vector2d half = w.arena_geometry ? w.arena_geometry->half_extent()
                                                    : Eigen::Vector2d(w.field.half_length(), w.field.half_width());
      const Eigen::Vector2d center = w.arena_geometry ? w.arena_geometry->center() : Eigen::Vector2d::Zero();
      crowd_.emplace(w.room, half, center, *levels_.crowd, stream_seed(seed, 11));
    }
    if (s.calibrate || records_lines()) lines_ = calibration::field_line_segments(world.world.field);
    if (s.known_mount && !ideal()) robot_.set_mount(offset_mount(CameraMount<double>{}, offsets_));
    if (s.team_ball) {
      const sim::World& w = world.world;
      const Eigen::Vector2d half = w.arena_geometry ? w.arena_geometry->half_extent()
                                                    : Eigen::Vector2d(w.field.half_length(), w.field.half_width());
      const Eigen::Vector2d center = w.arena_geometry ? w.arena_geometry->center() : Eigen::Vector2d::Zero();
      ball_world_.emplace(*s.team_ball, half, center, stream_seed(seed, 13));
      ball_.emplace(s.robot ? s.robot->team_ball : TeamBallParams<double>{});
    }
    // Robots walk on the SPL field's rectangle; an arena's floor is a polygon with pillars, which
    // FieldRobots does not keep to, so the arena stays free of them.
    if (levels_.field_robots && !world.world.arena_geometry) {
      const sim::World& w = world.world;
      field_robots_.emplace(Eigen::Vector2d(w.field.half_length(), w.field.half_width()), Eigen::Vector2d::Zero(),
                            *levels_.field_robots, stream_seed(seed, 12), body_.truth().translation());
      // The hall's own robots first, the field robots after them: each frame rewrites only the latter.
      scene_.emplace(w);
      scene_->robots.insert(scene_->robots.end(), field_robots_->robots().begin(), field_robots_->robots().end());
    }
    if (observer_)
      for (double t : observer_->image_times)
        image_frames_.push_back(training_frames_ + std::lround(t * s.frame_rate));
  }

  /// The scenario's fixed offsets, or the conditions' draw for this trial; none in the ideal world, whose
  /// camera is the robot's.
  static CameraOffsets trial_offsets(const Scenario& s, const ConditionLevels& levels, std::uint32_t seed) {
    CameraOffsets o = draw_camera_offsets(levels, seed);
    if (s.conditions == Conditions::ideal) return CameraOffsets{};
    if (s.camera_offsets) {
      const double deg = pi_v<double> / 180;
      o = CameraOffsets{s.camera_offsets->yaw_deg * deg, s.camera_offsets->pitch_deg * deg,
                        s.camera_offsets->roll_deg * deg, s.camera_offsets->neck_height_m};
    }
    return o;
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

  static Robot make_robot(const Site& site, const PinholeCamerad& camera, const Scenario& s, const TrialWorld& w,
                          std::uint32_t feature_seed) {
    const ReorientingLocalizationParams<double> p = robot_params(s, w, feature_seed);
    return Robot(site.make_mcl(s.robot), camera, p, goal_regions(w, p.room_awareness.cylinder));
  }

  /// The wall regions behind the SPL field's two goals (§3.6.2, Fig. 3.22), as seen from the symmetry
  /// centre: the columns within the angle the goal posts subtend plus half a column. None in the arena.
  static std::vector<ViewRegion> goal_regions(const TrialWorld& w, const CylinderParams<double>& cylinder_params) {
    if (w.world.arena_geometry) return {};
    const Cylinder<double> cylinder(cylinder_params);
    const SplFieldDimensions& d = w.world.field.dimensions();
    const double half = std::atan2(d.goal_post_y, d.goal_post_x) + 0.5 * cylinder.column_width();
    return {view_region_about(cylinder, "goal +x", 0.0, half), view_region_about(cylinder, "goal -x", pi_v<double>, half)};
  }

  /// The active head (HeadMotion::active): from the last frame's yaw towards the feature's suggestion,
  /// or towards the sweep while it says "train here", at most active_head_speed.
  double active_head_yaw(double t, double dt) const {
    const double target = look_target_ ? *look_target_ : body_.head_yaw(t);
    const double reach = s_.active_head_speed * dt;
    return last_true_yaw_ + std::clamp(target - last_true_yaw_, -reach, reach);
  }

  /// The training phase (§4.3): the localization starts at the truth and the background is trained
  /// with the pose trusted; the controller is not consulted (nothing is wrong yet).
  void train() {
    initialize_around({body_.truth()}, 0.05, 0.03);
    for (long k = 0; k < training_frames_; ++k) frame(std::nullopt);
  }

  /// The event that starts the trial phase.
  void start_trial() {
    if (s_.calibrate) calibrate();
    if (s_.calibrate_cylinder) fit_cylinder();
    relearn_after_calibration();
    const SymmetryGroupd& g = world_.group;
    // After a training walk the robot is put at the start, its localization told (a kick-off placement).
    if (body_.end_training()) initialize_around({body_.truth()}, 0.05, 0.03);
    switch (s_.event) {
      case TrialEvent::none:
      case TrialEvent::twin_belief: {
        // The game starts: a fresh feature on the trained background (no view particle or confidence
        // carries knowledge over from training) and, for a wrong-side start, the belief on a twin.
        robot_.restart_feature(stream_seed(frame_seed_, 5));
        feature_fresh_ = true;
        if (s_.event == TrialEvent::twin_belief) {
          start_twin_ = body_.draw_twin(g.order());
          if (peer_) {
            peer_->map_particles([&](const Pose2d& p) { return g.apply(start_twin_, p); });
          } else {
            auto twin = robot_.localization().particles();
            for (auto& p : twin) p.pose = g.apply(start_twin_, p.pose);
            robot_.localization().set_particles(std::move(twin));
          }
        }
        break;
      }
      case TrialEvent::kidnap_twin: body_.kidnap(g); break;
      case TrialEvent::fall:
        body_.fall();
        if (peer_) peer_->reset_orientation();
        else robot_.reset_orientation(mcl_rng_);
        break;
      case TrialEvent::penalty: body_.penalise(); break;
    }
  }

  struct Step {
    ReorientationDecision decision;
    bool estimate_right{false};        ///< the estimate was on the true twin when the decision was taken
    bool estimate_right_after{false};  ///< … after the command was applied
  };

  /// One frame; `trial_time` is empty during training (pose trusted, controller not consulted).
  Step frame(std::optional<double> trial_time) {
    const double dt = 1.0 / s_.frame_rate;
    const double t = static_cast<double>(frame_) * dt;
    // The true head joints move the rendered camera; the estimator gets their readings (conditions.hpp).
    const bool active = s_.head == HeadMotion::active && trial_time.has_value();
    const double true_yaw = active ? active_head_yaw(t, dt) : body_.head_yaw(t), true_pitch = s_.head_pitch;
    const double deg = pi_v<double> / 180;
    // The reading lags the joint by the latency: exact on the scripted sweep, interpolated between the
    // last two frames for the active head.
    const double lagging = active ? true_yaw - (true_yaw - last_true_yaw_) * std::min(1.0, levels_.head_reading_latency_s / dt)
                                  : body_.head_yaw(t - levels_.head_reading_latency_s);
    const double yaw = ideal() ? true_yaw : lagging + levels_.head_reading_sigma_deg * deg * normal(reading_rng_);
    const double pitch = ideal() ? true_pitch : true_pitch + levels_.head_reading_sigma_deg * deg * normal(reading_rng_);
    const bool away = body_.away(trial_time);
    const bool fallen = away && s_.event == TrialEvent::fall;
    const bool penalised = away && s_.event == TrialEvent::penalty;
    // The end of a fall (standing again where it fell) or a penalty (the referee's re-entry, with the
    // localization restarted on both sideline poses).
    if (body_.comes_back(trial_time) && s_.event == TrialEvent::penalty) {
      if (peer_) peer_->initialize_around(body_.reenter(site_.sideline_y(), world_.group), 0.1, 0.05);
      else robot_.reinitialize(body_.reenter(site_.sideline_y(), world_.group), 0.1, 0.05, mcl_rng_);
    }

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
    cv::Mat bgr, yuyv;
    if (!away && ideal()) bgr = see_ideal(truth, yaw, pitch);
    else if (!away) bgr = see_real(truth, t, true_yaw, true_pitch, trial_time.has_value(), in);
    last_true_yaw_ = true_yaw;
    if (crowd_) crowd_->step(dt);
    if (field_robots_) field_robots_->step(dt, body_.truth().translation());
    if (!bgr.empty()) {
      yuyv = sim::to_yuyv(bgr);
      in.image = view_of(yuyv, PixelFormat::yuyv);
    }
    std::shared_ptr<const RoomAwarenessd> feature_start;
    if (observer_ && feature_fresh_) feature_start = std::make_shared<const RoomAwarenessd>(robot_.feature());
    feature_fresh_ = false;

    const bool keeps_view = (s_.calibrate_cylinder || s_.calibrate) && !trial_time && !yuyv.empty();
    if (keeps_view) {
      training_images_.push_back(yuyv);
      training_views_.push_back(TrainingView<double>{*in.image, Pose2d(), yaw, pitch, in.obstacles});
    }
    const bool lines_seen = (s_.calibrate || records_lines()) && !trial_time && !away;
    if (lines_seen) observe_lines(truth, t, yaw, pitch, true_yaw, true_pitch);
    const LocalizationCycle<double>& c = see_ball(truth, true_yaw, t, away, in);
    // The pose the localization holds for this frame, once it has seen it. A training frame the cycle did
    // not train on (the jump guard saw the estimate jump) is not one whose pose the robot trusts: the
    // calibrations and the relearnt background leave it out as the online training did.
    if (lines_seen) line_frames_.back().pose = c.estimate.pose;
    if (keeps_view) training_views_.back().pose = c.estimate.pose;
    const bool kept = trial_time || c.trained || !s_.room_awareness;  // without the feature nothing trains
    if (!kept) {
      if (lines_seen) line_frames_.pop_back();
      if (keeps_view) {
        training_views_.pop_back();
        training_images_.pop_back();
      }
    }
    if (active) {
      const LookSuggestion<double> look = robot_.suggest_look(yaw, pitch);
      look_target_ = look.train_here ? std::nullopt : std::optional<double>(look.head_yaw);
    }
    Step out;
    out.decision = c.decision;
    out.estimate_right = world_.group.closest_element(truth, c.estimate.pose) == 0;
    // Without a command the belief is as the decision saw it; only a command needs a fresh estimate.
    out.estimate_right_after =
        c.decision.command == ReorientationCommand::none
            ? out.estimate_right
            : world_.group.closest_element(truth, estimate()) == 0;
    if (observer_) {
      FrameRecord r;
      if (lines_seen && kept && records_lines()) r.lines = line_frames_.back();
      if (!trial_time && kept && !yuyv.empty() && observer_->view_stride && frame_ % *observer_->view_stride == 0)
        r.view = view_frame(c.estimate.pose, yaw, pitch, yuyv);
      if (frame_ == 0 && (records_lines() || observer_->view_stride))
        r.camera = std::make_shared<const RecordedCamera>(RecordedCamera{camera_, robot_.params().mount, lines_});
      record(std::move(r), c, in, std::move(feature_start), bgr);
    }
    ++frame_;
    return out;
  }

  /// Hands the observer a copy of what this frame did; reads state only, draws no random numbers.
  void record(FrameRecord r, const LocalizationCycle<double>& c, const LocalizationFrame<double>& in,
              std::shared_ptr<const RoomAwarenessd> feature_start, const cv::Mat& bgr) {
    r.frame = static_cast<int>(frame_);
    r.phase = frame_ < training_frames_ ? TrialPhase::training : TrialPhase::trial;
    r.time = in.time;
    r.head_yaw = in.head_yaw;
    r.truth = body_.truth();
    plots::record_cycle(r, c);
    r.fallen = in.fallen;
    r.penalised = in.penalised;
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

  bool ideal() const { return s_.conditions == Conditions::ideal; }

  /// The observer asks for the training's line pixels and the world has the field's lines.
  bool records_lines() const { return observer_ && observer_->record_lines && !world_.world.arena_geometry; }

  /// A training frame's image as the cylinder's calibration takes it: the pose the localization holds,
  /// the head readings, the YUYV bytes the vision got.
  static calibration::ViewFrame view_frame(const Pose2d& pose, double yaw, double pitch, const cv::Mat& yuyv) {
    const cv::Mat bytes = yuyv.isContinuous() ? yuyv : yuyv.clone();
    return calibration::view_frame(pose, yaw, pitch, bytes.cols, bytes.rows, bytes.data);
  }

  /// The training frame's line pixels, seen by the true camera, with the head readings (what a robot's
  /// calibration gets); frame() sets the pose the localization holds for the frame after its cycle.
  void observe_lines(const Pose2d& truth, double t, double yaw, double pitch, double true_yaw, double true_pitch) {
    const CameraExtrinsicsd camera =
        ideal() ? head_extrinsics(robot_.params().mount, true_yaw, true_pitch) : world_camera(t, true_yaw, true_pitch);
    calibration::LineObservationFrame f;
    f.head_yaw = yaw;
    f.head_pitch = pitch;
    f.pixels = sim::line_pixels(lines_, truth, camera, camera_, s_.calibrate.value_or(sim::LinePixelParams{}), line_rng_);
    line_frames_.push_back(std::move(f));
  }

  /// The end of training: the mount from the training's line pixels, or the nominal one when the data
  /// are refused.
  void calibrate() {
    const CameraMount<double> nominal = robot_.params().mount;
    try {
      // The training walks: each frame's body may be turned by the sway and the localization's error.
      calibration::CameraCalibrationParams p;
      p.body_turn.emplace();
      p.body_shift = s_.calibrate_body_shift;
      const calibration::CameraCalibration c = calibration::calibrate_camera(line_frames_, lines_, nominal, camera_, p);
      robot_.set_mount(c.mount);
      // Against the world's camera: the nominal NAO with this trial's offsets.
      const CameraMount<double> world = offset_mount(CameraMount<double>{}, offsets_);
      calibration_error_ = calibration::MountOffsets{c.mount.camera_yaw - world.camera_yaw,
                                                     c.mount.camera_pitch - world.camera_pitch,
                                                     c.mount.camera_roll - world.camera_roll,
                                                     c.mount.neck_height - world.neck_height};
    } catch (const calibration::CalibrationError&) {
      calibration_failed_ = true;
    }
  }

  /// After the calibrations: when either changed the projection (the mount, the cylinder), the
  /// background learned again from every training image through the mount and on the cylinder now in
  /// use, so that the trial's perception and the model it is compared with project alike (a model learnt
  /// through the old projection would sit shifted by the correction). The images are dropped.
  void relearn_after_calibration() {
    if (calibration_error_ || cylinder_fit_)
      robot_.relearn_background(cylinder_fit_ ? cylinder_fit_->cylinder : robot_.params().room_awareness.cylinder,
                                training_views_);
    training_views_.clear();
    training_images_.clear();
  }

  /// The end of a walking training: the cylinder fitted to every view_stride-th training image, with
  /// the mount the robot now uses (relearn_after_calibration() then learns the background on it); the
  /// configured cylinder when the views are refused.
  void fit_cylinder() {
    const Scenario::CylinderFit& fit = *s_.calibrate_cylinder;
    std::vector<calibration::ViewFrame> frames;
    for (std::size_t i = 0; i < training_views_.size(); i += static_cast<std::size_t>(fit.view_stride)) {
      const TrainingView<double>& v = training_views_[i];
      frames.push_back(view_frame(v.pose, v.head_yaw, v.head_pitch, training_images_[i]));
    }
    try {
      const calibration::CylinderCalibration c = calibration::calibrate_cylinder(
          frames, camera_, robot_.params().mount, robot_.params().room_awareness.cylinder, fit.params);
      cylinder_fit_ = TrialResult::CylinderFit{c.cylinder, c.before.mean, c.after.mean};
    } catch (const calibration::CalibrationError&) {
      cylinder_fit_failed_ = true;
    }
  }

  /// The cycle, with the teammates' ball fused in when the scenario has one: the robot's own sighting
  /// (none while it is away) and the teammate's latest report.
  const LocalizationCycle<double>& see_ball(const Pose2d& truth, double true_yaw, double t, bool away,
                                            const LocalizationFrame<double>& in) {
    if (!s_.room_awareness) return localize_only(in);
    if (!ball_world_) return robot_.cycle(in, percepts_, mcl_rng_);
    const std::optional<Eigen::Vector2d> own =
        away ? std::nullopt : ball_world_->seen_by(truth, true_yaw, std::atan(camera_.ox() / camera_.fx()));
    ball_->update(own, ball_world_->teammates(t));
    return robot_.cycle(in, percepts_, mcl_rng_, [this](const Pose2d& estimate) {
      ball_->evidence(world_.group, estimate, ball_evidence_);
      return ball_evidence_.available ? std::optional<SymmetryEvidence<double>>(ball_evidence_) : std::nullopt;
    });
  }

  /// The reference MCL alone, without a symmetry-breaking feature: the belief the localization would hold
  /// without this library (the `--features none` rows). It never commands.
  const LocalizationCycle<double>& localize_only(const LocalizationFrame<double>& in) {
    // Only the estimate changes: the decision and the evidence stay the empty ones bare_ was made with.
    if (peer_) {
      if constexpr (std::is_same_v<typename Site::Percepts, SplPercepts<double>>) peer_->step(in.odometry, percepts_);
      bare_.estimate = {};
      bare_.estimate.pose = peer_->estimate();
      bare_.estimate.weight = 1;
      return bare_;
    }
    robot_.localization().step(in.odometry, percepts_, mcl_rng_);
    bare_.estimate = robot_.localization().estimate();
    return bare_;
  }

  /// The localization's belief about `poses` (the reference MCL's, or the peer's).
  void initialize_around(const std::vector<Pose2d>& poses, double sigma_xy, double sigma_theta) {
    if (peer_) peer_->initialize_around(poses, sigma_xy, sigma_theta);
    else robot_.localization().initialize_around(poses, sigma_xy, sigma_theta, mcl_rng_);
  }

  /// The ideal world's frame: percepts from the truth, the image from the configured mount.
  cv::Mat see_ideal(const Pose2d& truth, double yaw, double pitch) {
    site_.simulate(truth, yaw, percept_rng_, percepts_);
    if (!s_.room_awareness) return {};  // nobody looks at the image (it has a random stream of its own)
    sim::RenderParams rp;
    rp.gain = 1.0 + 0.04 * std::sin(0.7 * static_cast<double>(frame_));  // slow exposure drift
    return sim::render(world_.world, truth, yaw, pitch, camera_, robot_.params().mount, rp,
                       frame_seed_ + static_cast<std::uint32_t>(frame_));
  }

  /// A frame of the other worlds (conditions.hpp): the image of the true camera among the people, through
  /// the camera response, in the hall's light; the percepts of the localization's calibrated vision
  /// through its residual deviation; the obstacles it detects into `in` (whose head readings it uses).
  cv::Mat see_real(const Pose2d& truth, double t, double true_yaw, double true_pitch, bool trial_phase,
                   LocalizationFrame<double>& in) {
    const double dt = 1.0 / s_.frame_rate;
    // The world's camera is the nominal mount with this trial's offsets, whatever the robot believes.
    const CameraMount<double> mount{};
    site_.simulate(truth, true_yaw, percept_rng_, percepts_);
    const TorsoSway residual = vision_residual(levels_, walking(), reading_rng_);
    reproject(percepts_, true_extrinsics(mount, CameraOffsets{}, residual, in.head_yaw, in.head_pitch),
              head_extrinsics(mount, in.head_yaw, in.head_pitch));
    if (!s_.room_awareness) return {};  // nobody looks at the image (it has a random stream of its own)
    sim::RenderParams rp;
    rp.noise_sigma = 0;  // the camera response adds the sensor's noise
    if (levels_.light_gradient > 0) {
      sim::LightField f;
      f.amplitude = levels_.light_gradient;
      f.azimuth = gradient_phase_ + 2 * pi_v<double> * t / levels_.light_gradient_period_s;
      f.center = world_.world.room.center();
      rp.light = f;
    }
    static const std::vector<sim::Person> nobody;
    const std::vector<sim::Person>& people = crowd_ ? crowd_->people() : nobody;
    const CameraExtrinsicsd seen = world_camera(t, true_yaw, true_pitch);
    if (field_robots_) {
      const auto& others = field_robots_->robots();
      std::copy(others.begin(), others.end(), scene_->robots.end() - static_cast<std::ptrdiff_t>(others.size()));
    }
    const sim::World& scene = scene_ ? *scene_ : world_.world;
    cv::Mat bgr = sim::render(scene, truth, camera_, seen, rp, frame_seed_ + static_cast<std::uint32_t>(frame_), people);
    in.obstacles = sim::detected_obstacles(people, truth, levels_.obstacle_range_m);
    if (scene_) sim::detect_obstacles(scene.robots, truth, levels_.obstacle_range_m, in.obstacles);
    response_->apply(bgr, light(t, trial_phase), std::abs(true_yaw - last_true_yaw_) / dt, dt);
    return bgr;
  }


  bool walking() const { return body_.walking(); }

  /// The camera that takes the images outside the ideal world: the nominal mount with the trial's
  /// offsets, the torso's sway at run time t, the true head joints.
  CameraExtrinsicsd world_camera(double t, double true_yaw, double true_pitch) const {
    return true_extrinsics(CameraMount<double>{}, offsets_, sway_at(levels_, t, walking()), true_yaw, true_pitch);
  }

  /// The hall's light at run time t: the conditions' slow drift, and from the trial's start the
  /// scenario's trial light.
  sim::FrameLight light(double t, bool trial_phase) const {
    sim::FrameLight l;
    l.exposure = levels_.drift_exposure(t, light_phase_);
    if (trial_phase && s_.trial_light) {
      l.exposure *= s_.trial_light->exposure;
      l.white_balance = s_.trial_light->white_balance;
    }
    return l;
  }

  Pose2d estimate() const { return peer_ ? peer_->estimate() : robot_.localization().estimate().pose; }
  const Pose2d& truth() const { return body_.truth(); }
  int start_twin() const { return start_twin_; }
  const std::optional<calibration::MountOffsets>& calibration_error() const { return calibration_error_; }
  bool calibration_failed() const { return calibration_failed_; }
  const std::optional<TrialResult::CylinderFit>& cylinder_fit() const { return cylinder_fit_; }
  bool cylinder_fit_failed() const { return cylinder_fit_failed_; }
  /// The world's camera offsets (none in the ideal world, whose camera is the robot's).
  const CameraOffsets& camera_offsets() const { return offsets_; }

 private:
  const Scenario& s_;
  const TrialWorld& world_;
  ConditionLevels levels_;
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
  int start_twin_{0};
  CameraOffsets offsets_;
  std::mt19937 reading_rng_;
  std::optional<sim::CameraResponse> response_;  ///< absent in the ideal world
  double light_phase_{0}, gradient_phase_{0};
  double last_true_yaw_{0};
  std::optional<double> look_target_;  ///< the active head's target (empty: follow the sweep)
  std::optional<sim::Crowd> crowd_;  ///< absent in an empty hall
  std::optional<sim::FieldRobots> field_robots_;  ///< absent when the robot is alone on the field
  std::vector<LineSegment<double>> lines_;                  ///< the field lines, with calibrate
  std::vector<calibration::LineObservationFrame> line_frames_;
  std::mt19937 line_rng_;
  std::optional<calibration::MountOffsets> calibration_error_;
  bool calibration_failed_{false};
  /// With either calibration: the training's YUYV images and what each was perceived with, until the
  /// background is learnt again on the calibrated projection.
  std::vector<cv::Mat> training_images_;
  std::vector<TrainingView<double>> training_views_;
  std::optional<TrialResult::CylinderFit> cylinder_fit_;
  bool cylinder_fit_failed_{false};
  std::optional<sim::TeamBallWorld> ball_world_;  ///< absent without the teammates' ball
  std::optional<TeamBalld> ball_;                 ///< the robot's feature for it
  SymmetryEvidence<double> ball_evidence_;
  LocalizationCycle<double> bare_;  ///< the cycle of a robot without features (localize_only)
  std::unique_ptr<PeerLocalization> peer_;  ///< the scenario's peer localization, if any
  /// The hall with its own robots and the field robots where they are now; present with field_robots_.
  std::optional<sim::World> scene_;
};

/// A command is right when it is a flip that moved a wrong estimate onto the true twin, or a purge of a
/// right one.
bool right_command(ReorientationCommand c, bool right_before, bool right_after) {
  return (c == ReorientationCommand::flip && !right_before && right_after) ||
         (c == ReorientationCommand::purge && right_before);
}

template <class Site>
TrialResult run_with(const Scenario& scenario, const TrialWorld& world, std::uint64_t trial_seed,
                     const TrialObserver& observer) {
  Run<Site> run(scenario, world, trial_seed, &observer);
  run.train();
  run.start_trial();

  TrialResult r;
  r.seed = trial_seed;
  r.room = world.room;
  r.start_twin = run.start_twin();
  r.calibration_error = run.calibration_error();
  r.calibration_failed = run.calibration_failed();
  r.cylinder_fit = run.cylinder_fit();
  r.cylinder_fit_failed = run.cylinder_fit_failed();
  r.camera_offsets = run.camera_offsets();
  const double dt = 1.0 / scenario.frame_rate;
  const long frames = std::lround(scenario.timeout_s * scenario.frame_rate);
  std::optional<long> stop_at;
  for (long k = 0; k < frames && (!stop_at || k < *stop_at); ++k) {
    const double time = static_cast<double>(k) * dt;
    const auto step = run.frame(time);
    ++r.frames;
    const ReorientationCommand c = step.decision.command;
    if (c == ReorientationCommand::flip && step.estimate_right) r.false_flip = true;
    if (c != ReorientationCommand::none && r.first_command != ReorientationCommand::none &&
        !right_command(c, step.estimate_right, step.estimate_right_after))
      r.later_wrong_command = true;
    if (c != ReorientationCommand::none && r.first_command == ReorientationCommand::none) {
      r.first_command = c;
      r.time_to_command_s = time;
      r.estimate_right_at_command = step.estimate_right;
      r.estimate_right_after_command = step.estimate_right_after;
      stop_at = k + 1 + std::lround(scenario.observe_after_s() * scenario.frame_rate);
    }
  }
  const Pose2d est = run.estimate();
  r.final_on_true_twin = world.group.closest_element(run.truth(), est) == 0;
  r.final_pose_error_m = (est.translation() - run.truth().translation()).norm();
  const bool right_first =
      right_command(r.first_command, r.estimate_right_at_command, r.estimate_right_after_command);
  r.correct = r.final_on_true_twin && (right_first || r.first_command == ReorientationCommand::none);
  r.failed = r.first_command == ReorientationCommand::none && !r.final_on_true_twin;
  r.wrong_command = r.first_command != ReorientationCommand::none && !right_first;
  return r;
}

}  // namespace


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
  REORIENT_CHECK(!observer.view_stride || *observer.view_stride >= 1,
                 "run_trial: the observer's view_stride must be >= 1, got ", observer.view_stride.value_or(0));
  if (world.name == "spl_2012") return run_with<SplSite>(scenario, world, trial_seed, observer);
  return run_with<ArenaSite>(scenario, world, trial_seed, observer);
}

}  // namespace reorient::trials
