#include "reorient/sim/true_camera.hpp"

#include <cmath>
#include <optional>

#include <Eigen/Geometry>

#include "reorient/geometry/angle.hpp"
#include "reorient/sim/random_draws.hpp"

namespace reorient::sim {

namespace {

using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;

constexpr double kMaxRange = 12.0;

/// The ground point (robot frame) the believed camera assigns to the ray on which the true camera sees
/// robot-frame ground point p.
std::optional<Vector2> through(const Vector2& p, const CameraExtrinsicsd& truth, const CameraExtrinsicsd& believed) {
  const Vector3 c = truth.robot_to_camera() * Vector3(p.x(), p.y(), 0.0);
  if (c.z() <= 1e-6) return std::nullopt;
  const Vector3 ray = believed.camera_to_robot().linear() * Vector3(c.x() / c.z(), c.y() / c.z(), 1.0);
  const Vector3 o = believed.center_in_robot();
  if (ray.z() >= -1e-9) return std::nullopt;
  const double t = -o.z() / ray.z();
  const Vector2 g(o.x() + t * ray.x(), o.y() + t * ray.y());
  if (!(g.norm() <= kMaxRange)) return std::nullopt;
  return g;
}

template <class V, class Get, class Set>
void reproject_all(V& items, const CameraExtrinsicsd& truth, const CameraExtrinsicsd& believed, Get get, Set set) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < items.size(); ++i)
    if (const auto g = through(get(items[i]), truth, believed)) {
      items[kept] = items[i];
      set(items[kept++], *g);
    }
  items.resize(kept);
}

}  // namespace

TorsoSway sway_at(const ConditionLevels& l, double t, bool walking) {
  if (!walking) return {};
  const double deg = pi_v<double> / 180, w = 2 * pi_v<double> / l.step_period_s;
  // A sinusoid of RMS r has amplitude r·√2.
  TorsoSway s;
  s.pitch = std::sqrt(2.0) * l.torso_pitch_deg * deg * std::sin(w * t);
  s.roll = std::sqrt(2.0) * l.torso_roll_deg * deg * std::sin(0.5 * w * t);
  s.bob = l.camera_bob_m * std::sin(w * t + pi_v<double> / 2);
  return s;
}

TorsoSway vision_residual(const ConditionLevels& l, bool walking, std::mt19937& rng) {
  const double deg = pi_v<double> / 180;
  TorsoSway s;
  s.pitch = (walking ? l.percept_pitch_walking_deg : l.percept_pitch_deg) * deg * normal(rng);
  s.roll = (walking ? l.percept_roll_walking_deg : l.percept_roll_deg) * deg * normal(rng);
  return s;
}

CameraExtrinsicsd true_extrinsics(const CameraMount<double>& mount, const CameraOffsets& o, const TorsoSway& sway,
                                  double head_yaw, double head_pitch) {
  CameraMount<double> off = offset_mount(mount, o);
  off.neck_height += sway.bob;
  const Eigen::Isometry3d t = head_extrinsics(off, head_yaw, head_pitch).camera_to_robot();
  // The torso pitches forward (+y turns x towards −z) and rolls right (about x) about the ground point.
  const Eigen::Matrix3d torso =
      (Eigen::AngleAxisd(sway.pitch, Vector3::UnitY()) * Eigen::AngleAxisd(sway.roll, Vector3::UnitX()))
          .toRotationMatrix();
  Eigen::Isometry3d tilted = Eigen::Isometry3d::Identity();
  tilted.linear() = torso;
  return CameraExtrinsicsd(tilted * t);
}

void reproject(SplPercepts<double>& p, const CameraExtrinsicsd& truth, const CameraExtrinsicsd& believed) {
  reproject_all(
      p.goal_posts, truth, believed, [](const GoalPostPercept<double>& g) { return g.position(); },
      [](GoalPostPercept<double>& g, const Vector2& q) {
        g.bearing = std::atan2(q.y(), q.x());
        g.distance = q.norm();
      });
  const auto get = [](const auto& x) { return x.position; };
  const auto set = [](auto& x, const Vector2& q) { x.position = q; };
  reproject_all(p.line_points, truth, believed, get, set);
  reproject_all(p.intersections, truth, believed, get, set);
  reproject_all(p.penalty_marks, truth, believed, get, set);
  if (p.center_circle) {
    const auto g = through(p.center_circle->center, truth, believed);
    if (g) p.center_circle->center = *g;
    else p.center_circle.reset();
  }
}

void reproject(LandmarkPercepts<double>& p, const CameraExtrinsicsd& truth, const CameraExtrinsicsd& believed) {
  reproject_all(
      p.observations, truth, believed, [](const LandmarkPercept<double>& o) { return o.position(); },
      [](LandmarkPercept<double>& o, const Vector2& q) {
        o.range = q.norm();
        o.bearing = std::atan2(q.y(), q.x());
      });
}

}  // namespace reorient::sim
