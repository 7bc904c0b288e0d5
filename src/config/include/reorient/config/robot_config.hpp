#pragma once
/// @file
/// RobotConfig: every parameter of a robot's reorient stack, read from and written to one YAML file.
///
/// Layout (docs/configuration.md lists every key; parameter_schema.hpp describes them): top-level
/// sections `room_awareness`, `controller`, `mcl`, `sensor`, `perception`, `combine`, `team_ball`, `mount`;
/// inside each, the C++ member names of the parameter struct, nested structs as nested mappings, enums
/// as their enumerator names, the cylinder centre as `[x, y]`. Every key is optional: an absent key
/// keeps the struct's default, so a file states only what differs. An optional component (e.g.
/// `room_awareness.training_guard`) is on when its section is present — `{}` for one without
/// parameters — and off when absent, as it is by default. Unknown keys, wrong types, NaN and values
/// outside a struct's validate() domain are InputErrors naming the source (see yaml_fields.hpp).

#include <string>
#include <vector>

#include "reorient/behaviour/reorientation_controller.hpp"
#include "reorient/behaviour/reorienting_localization.hpp"
#include "reorient/belief/mcl/monte_carlo_localization.hpp"
#include "reorient/belief/mcl/spl_sensor_model.hpp"
#include "reorient/config/yaml_fields.hpp"
#include "reorient/features/room_awareness/histogram_extraction.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"
#include "reorient/features/team_ball.hpp"
#include "reorient/geometry/camera_mount.hpp"

namespace reorient {

/// The parameters of one robot's stack; default-constructed = the library's default configuration: the
/// thesis' final configuration (§4.3) with no optional component (docs/configuration.md says where it
/// still differs from the thesis). Tools read in double; a robot running float converts the structs it
/// needs.
struct RobotConfig {
  RoomAwarenessParams<double> room_awareness{};
  ReorientationControllerParams<double> controller{};
  MclParams<double> mcl{};
  SplSensorParams<double> sensor{};
  PerceptionParams<double> perception{};
  CombineParams<double> combine{};
  TeamBallParams<double> team_ball{};
  /// Where the camera sits on the head: the nominal NAO, or a calibration's result (docs/calibration.md).
  CameraMount<double> mount{};
};

/// Parses a whole configuration document. `source` names it in messages (a path, or e.g. "<string>").
/// Throws InputError on malformed YAML (with line:column), unknown keys, bad values, or when a struct's
/// validate() rejects the result (its message, prefixed with source and section).
RobotConfig parse_robot_config(const std::string& yaml_text, const std::string& source);

/// Reads and parses the file at `path`; InputError naming the path when it cannot be read.
RobotConfig load_robot_config(const std::string& path);

/// Every key of `config`, in member order. Doubles are written in the shortest form that reads back to
/// the same value (±∞ as `.inf` / `-.inf`), so parse_robot_config(to_yaml(c), s) == c exactly.
std::string to_yaml(const RobotConfig& config);

/// The sections of `config` that ReorientingLocalization takes (room-awareness, controller, perception,
/// combine, mount), with the injection gate on when the goal identity is known.
/// The MCL, sensor and team-ball sections go to the localization and the features themselves.
inline ReorientingLocalizationParams<double> reorienting_localization_params(const RobotConfig& config,
                                                                             bool gate_injection) {
  ReorientingLocalizationParams<double> p;
  p.room_awareness = config.room_awareness;
  p.controller = config.controller;
  p.perception = config.perception;
  p.combine = config.combine;
  p.mount = config.mount;
  p.gate_injection = gate_injection;
  return p;
}

/// Reads the eight sections from `fields` into `config` (absent keys untouched), for documents that
/// embed a robot configuration among other keys (e.g. a scenario file). Neither finish() nor validation
/// is done here; call fields.finish() and validate_robot_config() afterwards.
void read_robot_config(YamlFields& fields, RobotConfig& config);

/// Runs every struct's validate() (and PoseMetric's domain check) and rethrows the first failure as
/// InputError "source: section: message".
void validate_robot_config(const RobotConfig& config, const std::string& source);

/// `config` with each setting "KEY=VALUE" applied in order: KEY a dotted key of the file layout
/// (e.g. "room_awareness.filter.motion.alpha"; a component's key switches the component on), VALUE a YAML
/// value ("0.24", "static_noise", "{}"). The command line's `--set`. InputError naming the setting (as
/// `source`) for a malformed setting, an unknown key, a bad value or a configuration validate() rejects.
RobotConfig with_settings(RobotConfig config, const std::vector<std::string>& settings, const std::string& source);

/// The dotted key of every parameter in schema order, the keys inside optional components included
/// (e.g. "room_awareness.training_guard.max_distance"); docs/configuration.md documents each.
std::vector<std::string> parameter_keys();

/// One section of a configuration as YAML text (its keys at the top level), written as to_yaml() writes
/// it; defined for RoomAwarenessParams<double> and CombineParams<double>, the sections a recorded stream
/// stores, and CameraMount<double>, CylinderParams<double> and ConfidenceCalibrationParams<double>, the
/// sections the calibrations write. parse_section<Params>(section_to_yaml(p), s) == p exactly.
/// `indent` spaces before every line nest the section under keys the caller writes.
template <class Params>
std::string section_to_yaml(const Params& params, int indent = 0);

/// Parses the text section_to_yaml() wrote (or any YAML mapping with that section's keys), strictly,
/// and validates it; InputError naming `source` otherwise.
template <class Params>
Params parse_section(const std::string& yaml_text, const std::string& source);

/// Member-wise equality of every parameter (doubles compared with ==).
bool operator==(const RobotConfig& a, const RobotConfig& b);
bool operator!=(const RobotConfig& a, const RobotConfig& b);

}  // namespace reorient
