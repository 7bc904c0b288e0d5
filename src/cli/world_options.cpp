#include "cli/world_options.hpp"

#include "cli/commands.hpp"
#include "reorient/config/robot_config.hpp"
#include "reorient/enum_names.hpp"
#include "reorient/error.hpp"

namespace reorient::cli {

namespace {

/// The enumerator `value` names for `option`; InvalidArgument listing the choices for another.
template <class E>
E enum_option(const char* option, const std::string& value) {
  if (const auto e = enum_from_string<E>(value)) return *e;
  throw InvalidArgument(std::string(option) + " must be one of " + enum_name_list<E>() + ", got '" + value + "'");
}

}  // namespace

void WorldOptions::add_to(CLI::App& cmd) {
  cmd.add_option("--config", config,
                 "Robot configuration YAML (docs/configuration.md) replacing the scenario's robot parameters");
  cmd.add_option("--set", set,
                 "KEY=VALUE: one key of the robot configuration (dotted, docs/configuration.md; e.g. "
                 "room_awareness.filter.motion.alpha=0.24) set on top of --config, or of the scenario's or the "
                 "default configuration; repeatable");
  cmd.add_option("--room-seed", room_seed,
                 "Seed of the generated hall around the field, shared by every trial (default: each trial its own, "
                 "drawn from its seed); with --room-image the photographed halls' geometry");
  cmd.add_option("--room-image", room_image,
                 "Photographed halls: an equirectangular 360-degree panorama (PNG or JPEG, width = 2 x height, "
                 ">= 512 x 256), or a directory of them, taken in turn by trial seed, each with a heading drawn "
                 "from the seed (docs/simulator.md)");
  cmd.add_option("--conditions", conditions,
                 "ideal|realistic|harsh: how far the simulated world is from an ideal one (docs/simulator.md); "
                 "default: the scenario's (realistic unless its file says otherwise)");
  cmd.add_option("--without", without,
                 "Parts of the conditions to turn off, comma-separated (" + enum_name_list<sim::ConditionPart>() +
                     "; docs/simulator.md); added to the scenario's conditions_without")
      ->delimiter(',');
  cmd.add_option("--head", head,
                 "sweep|active: the head in the trial phase sweeps, or looks where the feature says the twins differ "
                 "most (docs/trials.md); default: the scenario's (sweep)");
  cmd.add_flag("--calibrate", calibrate,
               "The robot calibrates its camera on the head at the end of training from its vision's line pixels, "
               "learns the background again through the calibrated mount and uses both (docs/calibration.md); the "
               "scenario's calibrate section, or its defaults");
  cmd.add_flag("--calibrate-cylinder", calibrate_cylinder,
               "The robot fits its histogram cylinder at the end of its walking training and learns the background "
               "again on it (docs/calibration.md); the scenario's calibrate_cylinder section, or its defaults");
  cmd.add_flag("--known-mount", known_mount,
               "The robot is given the world's true camera mount (the nominal one with the trial's offsets): the "
               "bound a calibration can reach (docs/calibration.md)");
  cmd.add_option("--features", features,
                 "The symmetry-breaking features the robot fuses, comma-separated: room (the room-awareness) and "
                 "optionally ball (the teammates' ball: a ball on the field that one teammate reports; the scenario's "
                 "team_ball section, or its defaults), or none (the reference MCL alone, which never commands); "
                 "default: the scenario's")
      ->delimiter(',');
}

void WorldOptions::apply(trials::Scenario& scenario) const {
  if (!config.empty()) scenario.robot = load_robot_config(config);
  if (!set.empty()) scenario.robot = with_settings(scenario.robot.value_or(RobotConfig{}), set, "--set");
  if (!room_image.empty()) scenario.room_image = room_image;
  if (!conditions.empty()) scenario.conditions = enum_option<sim::Conditions>("--conditions", conditions);
  if (!head.empty()) scenario.head = enum_option<trials::HeadMotion>("--head", head);
  if (calibrate && !scenario.calibrate) scenario.calibrate = sim::LinePixelParams{};
  if (calibrate_cylinder && !scenario.calibrate_cylinder) scenario.calibrate_cylinder = trials::Scenario::CylinderFit{};
  if (known_mount) scenario.known_mount = true;
  if (!features.empty()) {
    bool room = false, ball = false, none = false;
    for (const std::string& f : features) {
      if (f == "room") room = true;
      else if (f == "ball") ball = true;
      else if (f == "none") none = true;
      else throw InvalidArgument("--features must be none, or list room and optionally ball, got '" + f + "'");
    }
    if (none && features.size() > 1) throw InvalidArgument("--features none cannot be combined with other features");
    if (!none && !room) throw InvalidArgument("--features must include room: the ball alone is not supported");
    scenario.room_awareness = !none;
    if (!ball) scenario.team_ball.reset();
    else if (!scenario.team_ball) scenario.team_ball = sim::TeamBallWorldParams{};
  }
  for (const std::string& name : without)
    scenario.conditions_without.push_back(enum_option<sim::ConditionPart>("--without", name));
}

}  // namespace reorient::cli
