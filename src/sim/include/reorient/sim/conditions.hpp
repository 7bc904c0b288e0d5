#pragma once
/// @file
/// Conditions: how far the simulated world is from an ideal one. `ideal` is the world the library was
/// first measured in (exact camera mount, a standing torso, exact head joint readings, a camera with
/// only a ±4 % exposure flicker and pixel noise, an empty hall, the percept simulator's own noise);
/// `realistic` adds, at levels taken from published NAO and SPL figures (docs/simulator.md, "Conditions",
/// cites each), what a real robot meets in a real hall; `harsh` doubles those levels.
///
/// What the estimator is not told: the per-trial camera calibration errors (the room-awareness keeps the
/// configured, nominal mount), the torso's sway and bob while walking, the joint readings' noise and
/// latency (it gets the readings, the renderer uses the true joints), the lens distortion, and the
/// camera's automatic exposure and white balance.
///
/// The localization's percepts come from a vision module that is calibrated, as every SPL team's is:
/// the calibration errors do not reach them, but the residual error of its camera model does — each
/// frame the true camera deviates from the believed one by a random torso pitch and roll of the size
/// B-Human's self-locator assumes (percept_pitch_deg, percept_roll_deg), and a point on the ground is
/// reported where the believed camera projects the ray on which the deviating camera sees it. The
/// errors grow with distance as a real robot's do (≈ (d² + h²)/h · δθ), and they are shared by all
/// percepts of a frame.

#include <array>
#include <cstdint>
#include <optional>
#include <utility>

#include "reorient/geometry/camera_mount.hpp"
#include "reorient/enum_names.hpp"
#include "reorient/sim/camera_response.hpp"
#include "reorient/sim/field_robots.hpp"
#include "reorient/sim/people.hpp"

namespace reorient::sim {

enum class Conditions { ideal, realistic, harsh };

/// One part of the conditions, to run a world without it (which part of the world does what to a
/// result): ConditionLevels::without. Each names the fields of ConditionLevels it resets to the ideal
/// world's.
enum class ConditionPart {
  camera_offsets,    ///< camera_*_deg, neck_height_m: the camera where the configuration says
  body_motion,       ///< torso_*_deg, camera_bob_m: an upright torso while walking
  head_readings,     ///< head_reading_*: exact, current joint readings
  camera_response,   ///< auto exposure, auto white balance, vignetting, motion blur (noise and lens stay)
  lens,              ///< the lens distortion
  light,             ///< light_drift, light_gradient (a scenario's trial_light stays)
  crowd,             ///< nobody in the hall
  field_robots,      ///< no other robot on the field
  percept_residual,  ///< percept_*_deg: percepts from the true camera
  percept_errors,    ///< percept_miss, percept_false_positive at the ideal world's rates
};

}  // namespace reorient::sim

namespace reorient {
template <>
struct EnumNames<sim::Conditions> {
  static constexpr std::array<std::pair<const char*, sim::Conditions>, 3> values{{
    {"ideal", sim::Conditions::ideal},
    {"realistic", sim::Conditions::realistic},
    {"harsh", sim::Conditions::harsh},
  }};
};
template <>
struct EnumNames<sim::ConditionPart> {
  static constexpr std::array<std::pair<const char*, sim::ConditionPart>, 10> values{{
    {"camera_offsets", sim::ConditionPart::camera_offsets},
    {"body_motion", sim::ConditionPart::body_motion},
    {"head_readings", sim::ConditionPart::head_readings},
    {"camera_response", sim::ConditionPart::camera_response},
    {"lens", sim::ConditionPart::lens},
    {"light", sim::ConditionPart::light},
    {"crowd", sim::ConditionPart::crowd},
    {"field_robots", sim::ConditionPart::field_robots},
    {"percept_residual", sim::ConditionPart::percept_residual},
    {"percept_errors", sim::ConditionPart::percept_errors},
  }};
};
}  // namespace reorient

namespace reorient::sim {

/// The levels of one kind of conditions. Angles in degrees, lengths in metres, times in seconds.
struct ConditionLevels {
  /// Camera calibration errors: σ of the per-trial normal draws of the offsets of the camera's yaw,
  /// pitch and roll in the head and of the neck height from the nominal mount.
  double camera_yaw_deg{0}, camera_pitch_deg{0}, camera_roll_deg{0}, neck_height_m{0};
  /// While walking: RMS of the torso's pitch and roll sway (pitch at the step period, roll at the stride
  /// period, two steps) and amplitude of the camera's vertical bob (at the step period).
  double torso_pitch_deg{0}, torso_roll_deg{0}, camera_bob_m{0};
  double step_period_s{0.25};
  /// Head joint readings the estimator gets: σ of their noise and how old they are.
  double head_reading_sigma_deg{0}, head_reading_latency_s{0};
  /// The camera; absent: the ideal world's fixed gain with its ±4 % flicker and σ = 2 levels of noise.
  std::optional<CameraResponseParams> camera;
  /// The hall's light: a global drift of relative amplitude light_drift over light_drift_period_s, and a
  /// brightness gradient across the hall of amplitude light_gradient whose bright side turns once in
  /// light_gradient_period_s (a lamp out in one corner, the sun moving along the windows).
  double light_drift{0}, light_drift_period_s{600};
  double light_gradient{0}, light_gradient_period_s{3600};
  /// People walking and standing outside the field lines (sim::Crowd); absent: an empty hall.
  std::optional<CrowdParams> crowd;
  /// Other robots walking on the field (sim::FieldRobots); absent: the robot is alone on it.
  std::optional<FieldRobotsParams> field_robots;
  /// People and robots within this distance are the obstacles the perception detects.
  double obstacle_range_m{4.0};
  /// Percepts of the localization: σ of the per-frame residual camera pitch and roll, standing and
  /// walking; miss probability and false positives per kind and frame.
  double percept_pitch_deg{0}, percept_roll_deg{0};
  double percept_pitch_walking_deg{0}, percept_roll_walking_deg{0};
  double percept_miss{0.1}, percept_false_positive{0.05};
  /// How long a trial goes on after its first command, when the scenario does not say.
  double observe_after_command_s{10};

  static ConditionLevels of(Conditions c);

  /// These levels with `part` as in the ideal world (the others unchanged).
  ConditionLevels without(ConditionPart part) const;

  /// The factor light_drift puts on the scene's light at run time t, for a drift of phase `phase` (rad).
  double drift_exposure(double t, double phase) const;
};

/// The camera calibration errors of one trial, drawn from its seed: offsets from the nominal mount.
using CameraOffsets = CameraMountOffsets<double>;

/// The per-trial draws of `levels` from a seed of the trial's own.
CameraOffsets draw_camera_offsets(const ConditionLevels& levels, std::uint32_t seed);

}  // namespace reorient::sim
