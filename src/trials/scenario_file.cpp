// Scenario files: YAML over a built-in scenario (docs/trials.md).
#include "reorient/trials/scenario_file.hpp"

#include <array>
#include <cstring>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "reorient/config/yaml_fields.hpp"
#include "reorient/error.hpp"

namespace reorient::trials {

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
  f.get("room_image", s.room_image);
  if (f.has("room_image_yaw")) {
    double yaw = 0;
    f.get("room_image_yaw", yaw);
    s.room_image_yaw = yaw;
  }
  std::array<double, 3> start{s.start.x(), s.start.y(), s.start.heading()};
  f.get("start", start);
  s.start = Pose2d(start[0], start[1], start[2]);
  f.get_enum("event", s.event, EnumNames<TrialEvent>::values);
  f.get_enum("motion", s.motion, EnumNames<TrialMotion>::values);
  f.get_enum("head", s.head, EnumNames<HeadMotion>::values);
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
      .get("active_head_speed", s.active_head_speed)
      .get("head_pitch", s.head_pitch)
      .get("training_s", s.training_s)
      .get("timeout_s", s.timeout_s)
      .get("goal_known", s.goal_known)
      .get("width", s.width)
      .get("height", s.height)
      .get("frame_rate", s.frame_rate);
  if (f.has("observe_after_command_s")) {
    double v = 0;
    f.get("observe_after_command_s", v);
    s.observe_after_command_s = v;
  }
  f.get_enum("conditions", s.conditions, EnumNames<Conditions>::values);
  f.get_enum_list("conditions_without", s.conditions_without, EnumNames<sim::ConditionPart>::values);
  if (f.has("training_walk")) {
    YamlFields walk = f.sub("training_walk");
    std::array<double, 2> a{0, 0}, b{0, 0};
    walk.get("from", a).get("to", b);
    s.training_walk = WalkPath{Eigen::Vector2d(a[0], a[1]), Eigen::Vector2d(b[0], b[1])};
  }
  if (f.has("trial_light")) {
    YamlFields light = f.sub("trial_light");
    sim::FrameLight l;
    std::array<double, 2> wb{0, 0};
    light.get("exposure", l.exposure).get("white_balance", wb);
    l.white_balance = sim::FrameLight::ChromaShift{wb[0], wb[1]};
    s.trial_light = l;
  }
  if (f.has("camera_offsets")) {
    YamlFields c = f.sub("camera_offsets");
    Scenario::FixedCameraOffsets o;
    c.get("yaw_deg", o.yaw_deg).get("pitch_deg", o.pitch_deg).get("roll_deg", o.roll_deg).get("neck_height_m", o.neck_height_m);
    s.camera_offsets = o;
  }
  f.get("known_mount", s.known_mount);
  if (f.has("calibrate")) {
    YamlFields c = f.sub("calibrate");
    sim::LinePixelParams v;
    c.get("spacing_m", v.spacing_m)
        .get("max_range_m", v.max_range_m)
        .get("noise_px", v.noise_px)
        .get("max_points", v.max_points)
        .get("false_fraction", v.false_fraction);
    s.calibrate = v;
    if (c.has("body_shift")) {
      calibration::BodyShiftParams shift;
      c.sub("body_shift").get("sigma", shift.sigma);
      s.calibrate_body_shift = shift;
    }
  }
  if (f.has("calibrate_cylinder")) {
    YamlFields c = f.sub("calibrate_cylinder");
    Scenario::CylinderFit v;
    c.get("view_stride", v.view_stride)
        .get("radius_min", v.params.radius_min)
        .get("radius_max", v.params.radius_max)
        .get("max_offset", v.params.max_offset)
        .get("fit_band", v.params.fit_band)
        .get("fit_offset", v.params.fit_offset);
    if (c.has("elevation_band")) {
      calibration::CylinderCalibrationParams::ElevationBand band;
      c.sub("elevation_band").get("min", band.min).get("max", band.max);
      v.params.elevation_band = band;
    }
    s.calibrate_cylinder = v;
  }
  f.get("room_awareness", s.room_awareness);
  if (f.has("team_ball")) {
    YamlFields ball = f.sub("team_ball");
    sim::TeamBallWorldParams b;
    ball.get("report_period_s", b.report_period_s)
        .get("teammate_sigma_m", b.teammate_sigma_m)
        .get("own_sigma_m", b.own_sigma_m)
        .get("own_sigma_per_m", b.own_sigma_per_m)
        .get("range_m", b.range_m)
        .get("miss", b.miss);
    s.team_ball = b;
  }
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
  Scenario s = parse_scenario(read_text_file(path, "scenario file"), path);
  const std::filesystem::path image(s.room_image);
  if (!s.room_image.empty() && image.is_relative())
    s.room_image = (std::filesystem::path(path).parent_path() / image).lexically_normal().string();
  return s;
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
