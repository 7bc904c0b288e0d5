#include "reorient/trials/scenario.hpp"

#include <cmath>
#include <sstream>

#include "reorient/error.hpp"

namespace reorient::trials {



void Scenario::validate() const {
  using std::isfinite;
  REORIENT_CHECK(!name.empty(), "Scenario: name must not be empty");
  REORIENT_CHECK(world == "spl_2012" || world == "hexagon_arena", "Scenario '", name,
                 "': world must be spl_2012 or hexagon_arena, got '", world, "'");
  REORIENT_CHECK(world == "spl_2012" || (event != TrialEvent::penalty && motion == TrialMotion::stand), "Scenario '",
                 name, "': penalties and walking are defined on the SPL field only");
  REORIENT_CHECK(!training_walk || (world == "spl_2012" && training_walk->from.allFinite() &&
                                    training_walk->to.allFinite() &&
                                    (training_walk->to - training_walk->from).norm() > 0.1),
                 "Scenario '", name, "': training_walk must be on the SPL field with two finite points > 0.1 m apart");
  const auto positive = [&](const char* key, double v) {
    REORIENT_CHECK(isfinite(v) && v > 0, "Scenario '", name, "': ", key, " must be > 0, got ", v);
  };
  const auto non_negative = [&](const char* key, double v) {
    REORIENT_CHECK(isfinite(v) && v >= 0, "Scenario '", name, "': ", key, " must be >= 0, got ", v);
  };
  REORIENT_CHECK(!room_image_yaw || isfinite(*room_image_yaw), "Scenario '", name,
                 "': room_image_yaw must be finite, got ", room_image_yaw.value_or(0));
  REORIENT_CHECK(isfinite(head_amplitude) && head_amplitude >= 0 && head_amplitude <= 2.09,
                 "Scenario '", name, "': head_amplitude must be in [0, 2.09] rad, got ", head_amplitude);
  positive("head_period_s", head_period_s);
  positive("active_head_speed", active_head_speed);
  REORIENT_CHECK(isfinite(head_pitch) && std::abs(head_pitch) < 0.7, "Scenario '", name,
                 "': head_pitch must be in (-0.7, 0.7) rad, got ", head_pitch);
  REORIENT_CHECK(walk_from.allFinite() && walk_to.allFinite() && (walk_to - walk_from).norm() >= 0.2, "Scenario '",
                 name, "': walk_from and walk_to must be finite and at least 0.2 m apart");
  REORIENT_CHECK(isfinite(walk_speed) && walk_speed > 0 && walk_speed <= 0.5, "Scenario '", name,
                 "': walk_speed must be in (0, 0.5] m/s, got ", walk_speed);
  REORIENT_CHECK(isfinite(turn_speed) && turn_speed > 0 && turn_speed <= 3, "Scenario '", name,
                 "': turn_speed must be in (0, 3] rad/s, got ", turn_speed);
  REORIENT_CHECK(isfinite(odometry_noise_trans) && odometry_noise_trans >= 0 && odometry_noise_trans <= 1, "Scenario '",
                 name, "': odometry_noise_trans must be in [0, 1], got ", odometry_noise_trans);
  REORIENT_CHECK(isfinite(odometry_noise_rot) && odometry_noise_rot >= 0 && odometry_noise_rot <= 1, "Scenario '",
                 name, "': odometry_noise_rot must be in [0, 1], got ", odometry_noise_rot);
  REORIENT_CHECK(isfinite(room_twin_similarity) && room_twin_similarity >= 0 && room_twin_similarity <= 1,
                 "Scenario '", name, "': room_twin_similarity must be in [0, 1], got ", room_twin_similarity);
  positive("fall_s", fall_s);
  REORIENT_CHECK(isfinite(fall_position_sigma) && fall_position_sigma >= 0 && fall_position_sigma <= 1, "Scenario '",
                 name, "': fall_position_sigma must be in [0, 1] m, got ", fall_position_sigma);
  positive("penalty_s", penalty_s);
  non_negative("training_s", training_s);
  positive("timeout_s", timeout_s);
  REORIENT_CHECK(timeout_s <= 3600, "Scenario '", name, "': timeout_s must be <= 3600 s, got ", timeout_s);
  REORIENT_CHECK(training_s <= 3600, "Scenario '", name, "': training_s must be <= 3600 s, got ", training_s);
  if (observe_after_command_s) non_negative("observe_after_command_s", *observe_after_command_s);
  if (trial_light) {
    try {
      trial_light->validate();
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("Scenario '" + name + "': trial_light: " + e.what());
    }
  }
  REORIENT_CHECK(!(calibrate && known_mount), "Scenario '", name,
                 "': calibrate and known_mount exclude each other (the robot either calibrates or is told)");
  if (camera_offsets) {
    const auto& o = *camera_offsets;
    REORIENT_CHECK(std::isfinite(o.yaw_deg) && std::isfinite(o.pitch_deg) && std::isfinite(o.roll_deg) &&
                       std::abs(o.yaw_deg) <= 30 && std::abs(o.pitch_deg) <= 30 && std::abs(o.roll_deg) <= 30,
                   "Scenario '", name, "': camera_offsets angles must be finite and within ±30°, got ", o.yaw_deg, ", ",
                   o.pitch_deg, ", ", o.roll_deg);
    REORIENT_CHECK(std::isfinite(o.neck_height_m) && std::abs(o.neck_height_m) <= 0.2, "Scenario '", name,
                   "': camera_offsets.neck_height_m must be within ±0.2 m, got ", o.neck_height_m);
  }
  if (calibrate) {
    REORIENT_CHECK(world == "spl_2012", "Scenario '", name, "': calibrate needs the SPL field's lines, got world '",
                   world, "'");
    try {
      calibrate->validate();
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("Scenario '" + name + "': calibrate: " + e.what());
    }
  }
  if (calibrate_body_shift) {
    REORIENT_CHECK(calibrate, "Scenario '", name, "': calibrate.body_shift needs calibrate");
    REORIENT_CHECK(std::isfinite(calibrate_body_shift->sigma) && calibrate_body_shift->sigma > 0, "Scenario '", name,
                   "': calibrate.body_shift.sigma must be > 0 m, got ", calibrate_body_shift->sigma);
  }
  if (calibrate_cylinder) {
    REORIENT_CHECK(calibrate_cylinder->view_stride >= 1, "Scenario '", name,
                   "': calibrate_cylinder.view_stride must be >= 1, got ", calibrate_cylinder->view_stride);
    // From one place every radius shows the same tiles: the fit needs a training that moves.
    REORIENT_CHECK(training_path() || motion == TrialMotion::walk, "Scenario '", name,
                   "': calibrate_cylinder needs a training that walks (training_walk, motion: walk, or the "
                   "realistic conditions' default walk on the SPL field)");
    try {
      calibrate_cylinder->params.validate();
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("Scenario '" + name + "': calibrate_cylinder: " + e.what());
    }
  }
  if (peer) {
    REORIENT_CHECK(!room_awareness, "Scenario '", name, "': the peer localization '", peer->name,
                   "' has no features (room_awareness must be false)");
    REORIENT_CHECK(world == "spl_2012", "Scenario '", name, "': the peer localization '", peer->name,
                   "' runs on the SPL field only, not on '", world, "'");
    REORIENT_CHECK(static_cast<bool>(peer->make), "Scenario '", name, "': the peer '", peer->name, "' cannot be made");
  }
  if (!room_awareness) {
    REORIENT_CHECK(!team_ball, "Scenario '", name, "': team_ball needs the room-awareness (room_awareness: false has no features)");
    REORIENT_CHECK(!calibrate_cylinder, "Scenario '", name, "': calibrate_cylinder needs the room-awareness, which is off");
    REORIENT_CHECK(head != HeadMotion::active, "Scenario '", name,
                   "': head: active follows the room-awareness' suggestion, which is off");
  }
  if (team_ball) {
    try {
      team_ball->validate();
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("Scenario '" + name + "': team_ball: " + e.what());
    }
  }
  REORIENT_CHECK(width >= 16 && width <= 1280 && height >= 12 && height <= 960 && width % 2 == 0, "Scenario '", name,
                 "': resolution must be within 16x12 and 1280x960 with an even width, got ", width, "x", height);
  REORIENT_CHECK(isfinite(frame_rate) && frame_rate >= 10 && frame_rate <= 30, "Scenario '", name,
                 "': frame_rate must be in [10, 30] Hz, got ", frame_rate);
}

std::optional<WalkPath> Scenario::training_path() const {
  if (training_walk) return training_walk;
  if (conditions == Conditions::ideal || world != "spl_2012") return std::nullopt;
  return WalkPath{start.translation() - Eigen::Vector2d(1.0, 0.0), start.translation() + Eigen::Vector2d(1.0, 0.0)};
}

ConditionLevels Scenario::levels() const {
  ConditionLevels l = ConditionLevels::of(conditions);
  for (const sim::ConditionPart part : conditions_without) l = l.without(part);
  return l;
}

double Scenario::observe_after_s() const {
  return observe_after_command_s.value_or(levels().observe_after_command_s);
}

std::vector<std::string> list_scenarios() {
  return {"wrong-side-head", "wrong-side-head-goal-known", "wrong-side-walk", "wrong-side-walk-goal-known",
          "correct-start",   "penalised",                  "fall-centre",     "kidnap-twin",
          "hexagon-wrong-twin", "evaluation-stream"};
}

Scenario builtin_scenario(const std::string& name) {
  Scenario s;
  s.name = name;
  const auto walking = [&s] {
    // Table 4.1's walking rows: back and forth between the penalty marks, starting on the −x one.
    s.motion = TrialMotion::walk;
    s.start = Pose2d(s.walk_from.x(), s.walk_from.y(), 0.0);
  };
  if (name == "wrong-side-head") return s;  // Table 4.1, head only, goal unknown
  if (name == "wrong-side-head-goal-known") {
    s.goal_known = true;  // Table 4.1, head only, goal known: injection gated (§3.6.2)
    return s;
  }
  if (name == "wrong-side-walk") {
    walking();
    return s;
  }
  if (name == "wrong-side-walk-goal-known") {
    walking();
    s.goal_known = true;
    return s;
  }
  if (name == "correct-start") {
    // The false-alarm check: the localization is right all along, so a flip is always wrong.
    s.event = TrialEvent::none;
    return s;
  }
  if (name == "penalised") {
    s.event = TrialEvent::penalty;
    s.goal_known = true;
    return s;
  }
  if (name == "fall-centre") {
    // Near the centre a twin is only a heading away: (x, y, θ) and (−x, −y, θ + π) are 0.7 m apart here.
    s.event = TrialEvent::fall;
    s.start = Pose2d(0.3, 0.2, 0.4);
    s.goal_known = true;
    return s;
  }
  if (name == "evaluation-stream") {
    // §4.2's recording (Fig. 4.4), for `reorient simulate` to record and `reorient replay` to rerun: the
    // robot starts on the sideline, walks onto the field to a penalty mark and then between the marks,
    // the head sweeping ±π/2; its localization is right all along. 30 s of training and 300 s of walk at
    // 10 Hz: 3300 cycles, more than the thesis' 3000.
    s.event = TrialEvent::none;
    s.motion = TrialMotion::walk;
    s.timeout_s = 300.0;
    s.observe_after_command_s = 300.0;  // a false flip does not cut the stream short
    return s;
  }
  if (name == "kidnap-twin") {
    s.event = TrialEvent::kidnap_twin;
    return s;
  }
  if (name == "hexagon-wrong-twin") {
    // The n = 6 arena (centre (1, 2)); the belief starts on a twin m ∈ {1, …, 5} drawn per trial.
    s.world = "hexagon_arena";
    s.start = Pose2d(2.6, 1.2, 2.2);
    return s;
  }
  std::ostringstream known;
  for (const auto& n : list_scenarios()) known << (known.tellp() > 0 ? ", " : "") << n;
  throw InvalidArgument("unknown scenario '" + name + "'; known scenarios: " + known.str());
}

}  // namespace reorient::trials
