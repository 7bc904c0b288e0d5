#include "reorient/sim/team_ball_world.hpp"

#include <cmath>

#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/sim/random_draws.hpp"

namespace reorient::sim {

void TeamBallWorldParams::validate() const {
  using std::isfinite;
  REORIENT_CHECK(isfinite(report_period_s) && report_period_s > 0,
                 "TeamBallWorldParams: report_period_s must be > 0 s, got ", report_period_s);
  REORIENT_CHECK(isfinite(teammate_sigma_m) && teammate_sigma_m >= 0,
                 "TeamBallWorldParams: teammate_sigma_m must be >= 0 m, got ", teammate_sigma_m);
  REORIENT_CHECK(isfinite(own_sigma_m) && own_sigma_m >= 0, "TeamBallWorldParams: own_sigma_m must be >= 0 m, got ",
                 own_sigma_m);
  REORIENT_CHECK(isfinite(own_sigma_per_m) && own_sigma_per_m >= 0,
                 "TeamBallWorldParams: own_sigma_per_m must be >= 0, got ", own_sigma_per_m);
  REORIENT_CHECK(isfinite(range_m) && range_m > 0, "TeamBallWorldParams: range_m must be > 0 m, got ", range_m);
  REORIENT_CHECK(isfinite(miss) && miss >= 0 && miss < 1, "TeamBallWorldParams: miss must be in [0, 1), got ", miss);
}

TeamBallWorld::TeamBallWorld(const TeamBallWorldParams& params, const Eigen::Vector2d& half_extent,
                             const Eigen::Vector2d& center, std::uint32_t seed)
    : params_(params), rng_(seed) {
  params.validate();
  REORIENT_CHECK(half_extent.allFinite() && center.allFinite() && half_extent.minCoeff() > 0,
                 "TeamBallWorld: the field rectangle must be finite with positive half extents, got ", half_extent.x(),
                 " x ", half_extent.y(), " m");
  const double u = unit(rng_), v = unit(rng_);
  ball_ = center + Eigen::Vector2d((2 * u - 1) * half_extent.x(), (2 * v - 1) * half_extent.y());
}

std::optional<Eigen::Vector2d> TeamBallWorld::seen_by(const Pose2d& truth, double camera_yaw, double half_fov) {
  REORIENT_CHECK(std::isfinite(camera_yaw) && std::isfinite(half_fov) && half_fov > 0,
                 "TeamBallWorld::seen_by: camera yaw and half field of view must be finite (and > 0), got ",
                 camera_yaw, " and ", half_fov);
  const Eigen::Vector2d local = truth.inverse() * ball_;
  const double d = local.norm();
  if (d > params_.range_m || std::abs(angle_diff(std::atan2(local.y(), local.x()), camera_yaw)) > half_fov)
    return std::nullopt;
  // Draw the detection and the noise every frame the ball is in view, so a miss does not shift the stream.
  const bool missed = unit(rng_) < params_.miss;
  const double sigma = params_.own_sigma_m + params_.own_sigma_per_m * d;
  const Eigen::Vector2d seen = local + sigma * Eigen::Vector2d(normal(rng_), normal(rng_));
  if (missed) return std::nullopt;
  return seen;
}

const std::vector<Eigen::Vector2d>& TeamBallWorld::teammates(double t) {
  REORIENT_CHECK(std::isfinite(t), "TeamBallWorld::teammates: time must be finite, got ", t);
  while (t >= next_report_) {
    const Eigen::Vector2d noise = params_.teammate_sigma_m * Eigen::Vector2d(normal(rng_), normal(rng_));
    report_.assign(1, ball_ + noise);
    next_report_ += params_.report_period_s;
  }
  return report_;
}

}  // namespace reorient::sim
