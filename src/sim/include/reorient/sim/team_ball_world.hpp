#pragma once
/// @file
/// The teammates' ball in the simulated world: one ball lying still on the field at a place drawn per
/// trial, seen by the robot's camera when it is in view and near, and reported in world coordinates by
/// one teammate over the team's radio. What the robot's TeamBall feature (features/team_ball.hpp) gets.
///
/// Levels: the report period is the SPL's message budget (1200 team messages in a 20-minute game, about
/// one a second); the robot's own sighting error grows with distance like the line percepts' (a few cm
/// at 1 m); the teammate's reported ball carries its own sighting error and its localization error
/// together. A ball beyond `range_m` or outside the camera's horizontal field of view is not seen, and one
/// in view is missed with probability `miss` per frame (as the simulated line percepts are).

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "reorient/geometry/pose2.hpp"

namespace reorient::sim {

struct TeamBallWorldParams {
  double report_period_s{1.0};   ///< s, > 0: time between the teammate's reports
  double teammate_sigma_m{0.2};  ///< m, ≥ 0: σ per axis of the reported world ball
  double own_sigma_m{0.03};      ///< m, ≥ 0: σ per axis of the robot's own sighting at 0 m …
  double own_sigma_per_m{0.05};  ///< … growing by this much per metre of distance
  double range_m{4.0};           ///< m, > 0: farther balls are not seen
  double miss{0.1};              ///< probability in [0, 1) that a ball in view is not detected in a frame

  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const;
  bool operator==(const TeamBallWorldParams& o) const {
    return report_period_s == o.report_period_s && teammate_sigma_m == o.teammate_sigma_m &&
           own_sigma_m == o.own_sigma_m && own_sigma_per_m == o.own_sigma_per_m && range_m == o.range_m &&
           miss == o.miss;
  }
};

class TeamBallWorld {
 public:
  /// The ball is drawn uniformly on the rectangle `center` ± `half_extent` (world frame, m). Throws
  /// InvalidArgument for bad params or a non-finite or empty rectangle.
  TeamBallWorld(const TeamBallWorldParams& params, const Eigen::Vector2d& half_extent, const Eigen::Vector2d& center,
                std::uint32_t seed);

  const Eigen::Vector2d& ball() const { return ball_; }

  /// The robot's own sighting this frame, in the robot frame: the camera at `truth` looks along
  /// `camera_yaw` (rad, robot frame) with horizontal half field of view `half_fov` (rad). Empty when not
  /// in view, too far, or missed.
  std::optional<Eigen::Vector2d> seen_by(const Pose2d& truth, double camera_yaw, double half_fov);

  /// The teammate's latest report at run time `t` (s, non-decreasing over calls): a new noisy report
  /// every report_period_s from t = 0, the last one kept in between. Empty before the first.
  const std::vector<Eigen::Vector2d>& teammates(double t);

 private:
  TeamBallWorldParams params_;
  std::mt19937 rng_;
  Eigen::Vector2d ball_;
  std::vector<Eigen::Vector2d> report_;
  double next_report_{0};
};

}  // namespace reorient::sim
