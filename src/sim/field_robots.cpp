#include "reorient/sim/field_robots.hpp"

#include <algorithm>
#include <cmath>

#include "reorient/error.hpp"
#include "reorient/sim/random_draws.hpp"

namespace reorient::sim {

void FieldRobotsParams::validate() const {
  using std::isfinite;
  REORIENT_CHECK(count_min >= 0 && count_min <= count_max && count_max <= 100,
                 "FieldRobotsParams: counts must satisfy 0 <= count_min <= count_max <= 100, got ", count_min, " and ",
                 count_max);
  REORIENT_CHECK(isfinite(speed_min) && speed_min >= 0, "FieldRobotsParams: speed_min must be >= 0 m/s, got ",
                 speed_min);
  REORIENT_CHECK(isfinite(speed_max) && speed_max >= speed_min && speed_max <= 2,
                 "FieldRobotsParams: speed_max must be in [speed_min, 2] m/s, got ", speed_max);
  REORIENT_CHECK(isfinite(clearance) && clearance > 0, "FieldRobotsParams: clearance must be > 0 m, got ", clearance);
  REORIENT_CHECK(isfinite(body.radius) && body.radius > 0 && body.radius < clearance,
                 "FieldRobotsParams: body.radius must be in (0, clearance) m, got ", body.radius);
  REORIENT_CHECK(isfinite(body.height) && body.height > 0, "FieldRobotsParams: body.height must be > 0 m, got ",
                 body.height);
}

FieldRobots::FieldRobots(const Eigen::Vector2d& half_extent, const Eigen::Vector2d& center,
                         const FieldRobotsParams& params, std::uint32_t seed, const Eigen::Vector2d& observer)
    : params_(params), rng_(seed) {
  params.validate();
  REORIENT_CHECK(half_extent.allFinite() && center.allFinite() && observer.allFinite(),
                 "FieldRobots: rectangle and observer must be finite");
  const Eigen::Vector2d shrink = half_extent.array() - params.body.radius;
  REORIENT_CHECK(shrink.minCoeff() > params.clearance,
                 "FieldRobots: the rectangle (half extents ", half_extent.x(), " x ", half_extent.y(),
                 " m) must exceed clearance + radius on both axes");
  lo_ = center - shrink;
  hi_ = center + shrink;
  const int n = params.count_min +
                std::min(params.count_max - params.count_min,
                         static_cast<int>(unit(rng_) * double(params.count_max - params.count_min + 1)));
  for (int i = 0; i < n; ++i) {
    // Rejection keeps the start clear of the observer; the rectangle exceeds the clearance on both axes,
    // so some point of it is clear and 1000 draws find one unless the rectangle is nearly all clearance.
    Eigen::Vector2d p = draw_point();
    for (int k = 0; k < 1000 && (p - observer).norm() < params.clearance; ++k) p = draw_point();
    if ((p - observer).norm() < params.clearance) p = clamped(observer + Eigen::Vector2d(2 * params.clearance, 0));
    RobotOccluder r = params.body;
    r.center = p;
    robots_.push_back(r);
    speed_.push_back(params.speed_min + (params.speed_max - params.speed_min) * unit(rng_));
    goal_.push_back(draw_point());
  }
}

Eigen::Vector2d FieldRobots::draw_point() {
  const double u = unit(rng_), v = unit(rng_);
  return {lo_.x() + (hi_.x() - lo_.x()) * u, lo_.y() + (hi_.y() - lo_.y()) * v};
}

Eigen::Vector2d FieldRobots::clamped(const Eigen::Vector2d& p) const { return p.cwiseMax(lo_).cwiseMin(hi_); }

void FieldRobots::step(double dt, const Eigen::Vector2d& observer) {
  REORIENT_CHECK(std::isfinite(dt) && dt >= 0, "FieldRobots::step: dt must be finite and >= 0 s, got ", dt);
  REORIENT_CHECK(observer.allFinite(), "FieldRobots::step: observer must be finite");
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Eigen::Vector2d& p = robots_[i].center;
    const double reach = speed_[i] * dt;
    const Eigen::Vector2d away = p - observer;
    if (away.norm() < params_.clearance) {
      // The observer came up to it: step back, straight away from the observer.
      const double d = away.norm();
      const Eigen::Vector2d dir = d > 1e-9 ? Eigen::Vector2d(away / d) : Eigen::Vector2d(1, 0);
      p = clamped(p + std::max(reach, params_.clearance - d) * dir);
      goal_[i] = draw_point();
      continue;
    }
    const Eigen::Vector2d to_goal = goal_[i] - p;
    const double d = to_goal.norm();
    const Eigen::Vector2d next = d <= reach ? goal_[i] : Eigen::Vector2d(p + reach / d * to_goal);
    if ((next - observer).norm() < params_.clearance) {
      goal_[i] = draw_point();  // would walk into the observer: stop and head elsewhere
      continue;
    }
    p = next;
    if (d <= reach) goal_[i] = draw_point();
  }
}

}  // namespace reorient::sim
