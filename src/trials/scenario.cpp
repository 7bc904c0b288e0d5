#include "reorient/trials/scenario.hpp"

#include <cmath>
#include <cstring>
#include <array>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "reorient/config/yaml_fields.hpp"
#include "reorient/error.hpp"

namespace reorient::trials {

const char* to_string(TrialEvent e) {
  switch (e) {
    case TrialEvent::none: return "none";
    case TrialEvent::twin_belief: return "twin_belief";
    case TrialEvent::kidnap_twin: return "kidnap_twin";
    case TrialEvent::fall: return "fall";
    case TrialEvent::penalty: return "penalty";
  }
  return "?";
}

const char* to_string(TrialMotion m) { return m == TrialMotion::walk ? "walk" : "stand"; }

void Scenario::validate() const {
  using std::isfinite;
  REORIENT_CHECK(!name.empty(), "Scenario: name must not be empty");
  REORIENT_CHECK(world == "spl_2012" || world == "hexagon_arena", "Scenario '", name,
                 "': world must be spl_2012 or hexagon_arena, got '", world, "'");
  REORIENT_CHECK(world == "spl_2012" || (event != TrialEvent::penalty && motion == TrialMotion::stand), "Scenario '",
                 name, "': penalties and walking are defined on the SPL field only");
  const auto positive = [&](const char* key, double v) {
    REORIENT_CHECK(isfinite(v) && v > 0, "Scenario '", name, "': ", key, " must be > 0, got ", v);
  };
  const auto non_negative = [&](const char* key, double v) {
    REORIENT_CHECK(isfinite(v) && v >= 0, "Scenario '", name, "': ", key, " must be >= 0, got ", v);
  };
  REORIENT_CHECK(isfinite(head_amplitude) && head_amplitude >= 0 && head_amplitude <= 2.09,
                 "Scenario '", name, "': head_amplitude must be in [0, 2.09] rad, got ", head_amplitude);
  positive("head_period_s", head_period_s);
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
  non_negative("observe_after_command_s", observe_after_command_s);
  REORIENT_CHECK(width >= 16 && width <= 1280 && height >= 12 && height <= 960 && width % 2 == 0, "Scenario '", name,
                 "': resolution must be within 16x12 and 1280x960 with an even width, got ", width, "x", height);
  REORIENT_CHECK(isfinite(frame_rate) && frame_rate >= 10 && frame_rate <= 30, "Scenario '", name,
                 "': frame_rate must be in [10, 30] Hz, got ", frame_rate);
}

std::vector<std::string> list_scenarios() {
  return {"wrong-side-head", "wrong-side-head-goal-known", "wrong-side-walk", "wrong-side-walk-goal-known",
          "correct-start",   "penalised",                  "fall-centre",     "kidnap-twin",
          "hexagon-wrong-twin"};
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

Scenario parse_scenario(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = parse_yaml_document(yaml_text, source);
  YamlFields f(root, source);
  std::string base = "wrong-side-head";
  f.get("base", base);
  Scenario s;
  try {
    s = builtin_scenario(base);
  } catch (const InvalidArgument& e) {
    throw InputError(source + ": base: " + e.what());
  }
  s.name = source;
  f.get("name", s.name).get("world", s.world).get("room_twin_similarity", s.room_twin_similarity);
  std::array<double, 3> start{s.start.x(), s.start.y(), s.start.heading()};
  f.get("start", start);
  s.start = Pose2d(start[0], start[1], start[2]);
  f.get_enum("event", s.event,
             {{"none", TrialEvent::none},
              {"twin_belief", TrialEvent::twin_belief},
              {"kidnap_twin", TrialEvent::kidnap_twin},
              {"fall", TrialEvent::fall},
              {"penalty", TrialEvent::penalty}});
  f.get_enum("motion", s.motion, {{"stand", TrialMotion::stand}, {"walk", TrialMotion::walk}});
  std::array<double, 2> from{s.walk_from.x(), s.walk_from.y()}, to{s.walk_to.x(), s.walk_to.y()};
  f.get("walk_from", from).get("walk_to", to);
  s.walk_from = Eigen::Vector2d(from[0], from[1]);
  s.walk_to = Eigen::Vector2d(to[0], to[1]);
  f.get("walk_speed", s.walk_speed)
      .get("turn_speed", s.turn_speed)
      .get("odometry_noise_trans", s.odometry_noise_trans)
      .get("odometry_noise_rot", s.odometry_noise_rot)
      .get("fall_s", s.fall_s)
      .get("fall_position_sigma", s.fall_position_sigma)
      .get("penalty_s", s.penalty_s)
      .get("head_amplitude", s.head_amplitude)
      .get("head_period_s", s.head_period_s)
      .get("head_pitch", s.head_pitch)
      .get("training_s", s.training_s)
      .get("timeout_s", s.timeout_s)
      .get("observe_after_command_s", s.observe_after_command_s)
      .get("goal_known", s.goal_known)
      .get("width", s.width)
      .get("height", s.height)
      .get("frame_rate", s.frame_rate);
  if (f.has("robot")) {
    RobotConfig robot;
    YamlFields r = f.sub("robot");
    read_robot_config(r, robot);
    s.robot = robot;
  }
  f.finish();
  if (s.robot) validate_robot_config(*s.robot, source + ": robot");
  try {
    s.validate();
  } catch (const InvalidArgument& e) {
    throw InputError(source + ": " + e.what());
  }
  return s;
}

Scenario load_scenario(const std::string& path) {
  return parse_scenario(read_text_file(path, "scenario file"), path);
}

Scenario resolve_scenario(const std::string& name_or_file) {
  const auto ends_with = [&](const char* suffix) {
    const std::size_t n = std::strlen(suffix);
    return name_or_file.size() >= n && name_or_file.compare(name_or_file.size() - n, n, suffix) == 0;
  };
  if (ends_with(".yaml") || ends_with(".yml")) return load_scenario(name_or_file);
  return builtin_scenario(name_or_file);
}

}  // namespace reorient::trials
