#pragma once
/// @file
/// Scenario: what one closed-loop reorientation trial does (its file format: scenario_file.hpp). The
/// built-in scenarios follow
/// the thesis' head-only experiment (§4.3, Table 4.1): a NAO standing beside the SPL 2012 field sweeps
/// its head between −π/2 and +π/2 (§4.2); its self-localization is first run with the correct pose while
/// the background is trained, and then — for the wrong-side scenarios — replaced by the twin belief.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "reorient/calibration/cylinder_calibration.hpp"
#include "reorient/enum_names.hpp"
#include "reorient/config/robot_config.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/sim/camera_response.hpp"
#include "reorient/sim/conditions.hpp"
#include "reorient/sim/line_pixels.hpp"
#include "reorient/sim/team_ball_world.hpp"
#include "reorient/trials/peer_localization.hpp"

namespace reorient::trials {

using sim::ConditionLevels;
using sim::Conditions;

/// What happens at the start of the trial phase (after training), the perturbation the trial is about.
enum class TrialEvent {
  /// Nothing: the localization is right and must stay right (the false-alarm check).
  none,
  /// The localization's belief is replaced by its m-th twin (§4.3's wrong-side start); the feature
  /// starts afresh with the trained background.
  twin_belief,
  /// The robot is carried to the twin of its pose without being told (a kidnapping; the belief and the
  /// feature carry on).
  kidnap_twin,
  /// The robot falls: it lies for fall_s (no image, no percepts), its true heading turns by a random
  /// angle and its position moves a little; the localization resets its orientation.
  fall,
  /// The robot is penalised: removed for penalty_s (no image, no percepts), then put back at the sideline
  /// on the centre line facing the field, on a side drawn at random; the localization restarts with both
  /// sideline poses, which are each other's twins (thesis Fig. 1.3b).
  penalty,
};

/// How the robot moves during the whole run (training and trial).
enum class TrialMotion {
  stand,  ///< stands still; only the head moves
  /// walks back and forth between two waypoints (the penalty marks on the SPL field), turning on the
  /// spot at each end; the true motion is the commanded one with odometry noise, the localization gets
  /// the commanded motion as odometry.
  walk,
};

/// How the head moves in the trial phase (training always sweeps, to cover the wall).
enum class HeadMotion {
  sweep,   ///< amplitude·sin(2π t / period), the sweep of thesis §4.2
  /// towards the yaw the feature suggests (look_direction.hpp: the view that best separates the two most
  /// likely twins), at most active_head_speed; sweeping while the suggestion is "train here".
  active,
};

}  // namespace reorient::trials

namespace reorient {
template <>
struct EnumNames<trials::HeadMotion> {
  static constexpr std::array<std::pair<const char*, trials::HeadMotion>, 2> values{{
    {"sweep", trials::HeadMotion::sweep},
    {"active", trials::HeadMotion::active},
  }};
};
template <>
struct EnumNames<trials::TrialEvent> {
  static constexpr std::array<std::pair<const char*, trials::TrialEvent>, 5> values{{
    {"none", trials::TrialEvent::none},
    {"twin_belief", trials::TrialEvent::twin_belief},
    {"kidnap_twin", trials::TrialEvent::kidnap_twin},
    {"fall", trials::TrialEvent::fall},
    {"penalty", trials::TrialEvent::penalty},
  }};
};
template <>
struct EnumNames<trials::TrialMotion> {
  static constexpr std::array<std::pair<const char*, trials::TrialMotion>, 2> values{{
    {"stand", trials::TrialMotion::stand},
    {"walk", trials::TrialMotion::walk},
  }};
};
}  // namespace reorient

namespace reorient::trials {

/// A walk back and forth between two points (world frame, m), turning on the spot at each end.
struct WalkPath {
  Eigen::Vector2d from{Eigen::Vector2d::Zero()};
  Eigen::Vector2d to{Eigen::Vector2d::Zero()};
};

/// Everything that defines a trial apart from its seeds. Times in seconds of simulated time.
struct Scenario {
  std::string name;
  /// The world: "spl_2012" (the SPL field of 2012 in a generated hall) or "hexagon_arena" (the bundled
  /// examples/maps/hexagon_arena.geojson, n = 6, in a generated hall).
  std::string world{"spl_2012"};
  /// The robot's true pose at the start of training, world frame. Default: next to the field on the
  /// sideline of the −x half, facing into the field (the start position of §4.3, not on the centre line
  /// so the view is not mirror-ambiguous).
  Pose2d start{-1.5, -2.0, 1.5707963267948966};
  /// How alike the hall looks from the twin poses, in [0, 1] (sim::RoomParams::twin_similarity): 0 is
  /// the generator's asymmetric hall, 1 a hall the half turn maps onto itself. Real halls lie between.
  double room_twin_similarity{0.0};
  /// A photographed hall instead of a generated one: an equirectangular panorama (PNG or JPEG, width =
  /// 2 × height, sim::Panorama), or a directory of them from which each trial draws one. Empty: generated.
  /// In a scenario file a relative path is relative to the file.
  std::string room_image;
  /// rad, the world heading of the panorama's heading 0; absent: each trial draws one from its seed.
  std::optional<double> room_image_yaw;
  TrialEvent event{TrialEvent::twin_belief};
  TrialMotion motion{TrialMotion::stand};
  /// Waypoints of the walk (world frame, m) and its speeds.
  Eigen::Vector2d walk_from{-1.2, 0.0};
  Eigen::Vector2d walk_to{1.2, 0.0};
  double walk_speed{0.15};  ///< m/s, a NAO's careful walk
  double turn_speed{0.6};   ///< rad/s
  /// Odometry noise of the true motion: the true step is the commanded one composed with noise of these
  /// ratios (OdometryNoise fields: translation per metre and heading per radian / per metre).
  double odometry_noise_trans{0.05};
  double odometry_noise_rot{0.05};
  /// Fall: time lying and getting up, and the position jitter of the fall (σ per axis) [m].
  double fall_s{3.0};
  double fall_position_sigma{0.1};
  /// Penalty: time off the field before the re-entry.
  double penalty_s{5.0};
  /// Head-only motion: yaw(t) = amplitude·sin(2π t / period). Amplitude π/2 is the sweep of §4.2; with
  /// the default 8 s period the head turns at most π²/8 ≈ 1.23 rad/s (a slow scan, no motion blur).
  double head_amplitude{1.5707963267948966};
  double head_period_s{8.0};
  /// Head pitch [rad]; 0 keeps the horizon in mid-image, so both the wall and the field are seen.
  double head_pitch{0.0};
  /// The head in the trial phase (HeadMotion).
  HeadMotion head{HeadMotion::sweep};
  /// rad/s, > 0: the active head's speed limit — well below the NAO's HeadYaw joint limit (8.26 rad/s)
  /// and about twice the default sweep's peak, so the images stay as sharp as the sweep's.
  double active_head_speed{2.0};
  /// Length of the training phase with the correct pose that precedes the trial (§4.3).
  double training_s{30.0};
  /// Trained here, tested there: during training the robot walks this path instead of doing what the
  /// trial phase does, and at the trial's start it is put at `start` (its localization told, as at a
  /// kick-off) before the event. Absent: in the ideal world the training does what the trial does; in
  /// the others, on the SPL field, it walks 1 m either way along x from `start` (training_path()).
  std::optional<WalkPath> training_walk;
  /// The trial fails when no correct command arrives within this time (Table 4.1 uses 200 s).
  double timeout_s{200.0};
  /// After the first command the trial goes on this long before the final pose is taken, so that the
  /// localization settles on the side the command chose and a flip that is undone, or a second wrong
  /// command, is counted (then it ends, to keep batches short). Absent: the conditions' default (10 s
  /// ideal, 60 s otherwise; observe_after_s()).
  std::optional<double> observe_after_command_s;
  /// How far the world is from an ideal one (conditions.hpp).
  Conditions conditions{Conditions::realistic};
  /// Parts of those conditions turned off (ConditionLevels::without): to tell which part of the world
  /// causes a result. Empty: all of them.
  std::vector<sim::ConditionPart> conditions_without;
  /// The light of the trial phase is not the light of training: from the trial's start, `exposure`
  /// multiplies the scene's linear light and `white_balance` shifts the delivered image's chroma
  /// (dCb, dCr in 8-bit levels), on top of the conditions' drift. Absent: the same light.
  std::optional<sim::FrameLight> trial_light;
  /// The teammates' ball (sim::TeamBallWorld): a ball on the field that the robot sees and a teammate
  /// reports, fused into the robot's evidence by a TeamBall feature with the robot's `team_ball`
  /// parameters. Absent: no ball, the room-awareness alone.
  std::optional<sim::TeamBallWorldParams> team_ball;
  /// The robot fuses the room-awareness. false: no symmetry-breaking feature at all (team_ball must then
  /// be absent) — the reference MCL alone, which never commands: what a team gets without this library.
  bool room_awareness{true};
  /// The robot's localization is this peer instead of the reference MCL (peer_localization.hpp; SPL field,
  /// no features: room_awareness must be false). Absent: the reference MCL.
  std::optional<Peer> peer;
  /// The robot calibrates its camera at the end of training (calibration::calibrate_camera, docs/
  /// calibration.md) from the line pixels its vision reports during training (these levels) at the poses
  /// its localization then holds, learns the background again from the training's images through the
  /// calibrated mount (ReorientingLocalization::relearn_background), and uses both in the trial. A
  /// refused calibration keeps the nominal mount and its background. Absent: the nominal mount.
  std::optional<sim::LinePixelParams> calibrate;
  /// With `calibrate`: every training frame's body also shifts on the ground under this prior
  /// (calibration::BodyShiftParams: the localization's position error while walking). Absent: the frames'
  /// bodies turn only (BodyTurnParams).
  std::optional<calibration::BodyShiftParams> calibrate_body_shift;
  /// The robot fits its histogram cylinder at the end of a walking training (calibration::
  /// calibrate_cylinder, docs/calibration.md) from every `view_stride`-th training image at the pose its
  /// localization then held, after the camera's calibration when there is one, and learns the
  /// background again on the fitted cylinder from all the training's images
  /// (ReorientingLocalization::relearn_background). A refused fit keeps the configured cylinder and its
  /// background. Absent: the configured cylinder.
  struct CylinderFit {
    int view_stride{3};  ///< >= 1
    calibration::CylinderCalibrationParams params{};
  };
  std::optional<CylinderFit> calibrate_cylinder;
  /// The world's camera offsets for every trial instead of the conditions' per-trial draw: degrees
  /// (yaw left, pitch down, roll clockwise seen from behind) and metres, as sim::CameraOffsets in
  /// those units. Absent: drawn from the trial's seed.
  struct FixedCameraOffsets {
    double yaw_deg{0}, pitch_deg{0}, roll_deg{0}, neck_height_m{0};
  };
  std::optional<FixedCameraOffsets> camera_offsets;
  /// The robot is given the world's true mount (the nominal one with the trial's offsets): the bound a
  /// calibration can reach. Not with calibrate.
  bool known_mount{false};
  /// Goal identity known: the MCL's sensor resetting goes through the controller's injection gate
  /// (§3.6.2, the "known" rows of Table 4.1). Otherwise injection is ungated.
  bool goal_known{false};
  /// Camera resolution of the rendered image (batches use a low one; the perception only needs tiles).
  int width{160};
  int height{120};
  /// Frames per second of the whole loop, in [10, 30].
  double frame_rate{10.0};
  /// The robot's parameters (room-awareness, controller, MCL, sensor model, perception, fusion);
  /// absent: the library defaults with the world's cylinder (TrialWorld::cylinder). The feature's seed
  /// is always the trial's (every random draw of a trial derives from its seed); goal_known decides the
  /// injection gate.
  std::optional<RobotConfig> robot;

  /// The levels of `conditions` without the parts in `conditions_without`.
  ConditionLevels levels() const;
  /// observe_after_command_s, or the conditions' default for it.
  double observe_after_s() const;
  /// training_walk, or the conditions' default for it (none in the ideal world or the arena).
  std::optional<WalkPath> training_path() const;

  /// Whether the belief is on a wrong twin right after the event (so only a flip can be right).
  bool starts_wrong() const { return event == TrialEvent::twin_belief || event == TrialEvent::kidnap_twin; }

  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const;
};

/// The built-in scenario of that name; throws InvalidArgument listing the known names otherwise.
Scenario builtin_scenario(const std::string& name);

/// Names of the built-in scenarios, in a fixed order.
std::vector<std::string> list_scenarios();

}  // namespace reorient::trials
