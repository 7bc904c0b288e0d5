#pragma once
/// @file
/// simulate_percepts(): the percepts (reorient/belief/mcl/spl_percepts.hpp) an SPL robot's vision would
/// report from a true pose on an SplFieldModel, with PerceptNoise and the SimulatedCamera behind them.
///
/// A pinhole camera with a horizontal field of view around a head yaw, a range limit, independent
/// misses, false positives, and noise that grows with distance (the ground projection of a pixel error
/// grows with range). It drives the trials, the SPL/NAO demo and the tests; it is deliberately simple —
/// no occlusion, no image-space model. Header-only on the core (Eigen and std only): the sim wing's
/// reorient::sim_percepts target, which needs no OpenCV.

#include <cmath>
#include <cstddef>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/sim/percept_draws.hpp"
#include "reorient/world/spl_field.hpp"

namespace reorient {

/// Parameters of simulate_percepts(). Defaults: a NAO's lower-resolution camera on a walking robot.
template <class Scalar>
struct PerceptNoise {
  /// Horizontal half field of view of the camera [rad] (NAO: about 30°).
  Scalar fov_half_angle{Scalar(0.5236)};
  /// Nothing nearer than this is seen (below the camera's vertical field of view) [m].
  Scalar min_range{Scalar(0.2)};
  /// Nothing farther than this is detected [m].
  Scalar max_range{Scalar(4.5)};
  /// Probability that a visible landmark (each post, each line point, ...) is not reported [0, 1].
  Scalar miss_probability{Scalar(0.1)};
  /// Probability per frame and percept kind of one spurious percept anywhere in view [0, 1].
  Scalar false_positive_rate{Scalar(0.05)};
  /// Distance noise: σ_d = distance_noise_floor + distance_noise_ratio · d [m, m/m].
  Scalar distance_noise_floor{Scalar(0.02)};
  Scalar distance_noise_ratio{Scalar(0.05)};
  /// Bearing noise σ [rad].
  Scalar bearing_noise{Scalar(0.02)};
  /// Intersection orientation noise σ [rad].
  Scalar orientation_noise{Scalar(0.05)};
  /// Spacing of the points sampled along lines and the circle, before misses [m].
  Scalar line_point_spacing{Scalar(0.3)};
  /// At most this many line points per frame (a random subset of the visible ones).
  std::size_t max_line_points{24};
  /// The centre circle is reported when at least this fraction of its sample points is in view.
  Scalar circle_min_visible_fraction{Scalar(0.25)};

  /// Perfect perception inside the same field of view: no noise, misses or false positives.
  static PerceptNoise noiseless() {
    PerceptNoise n;
    n.miss_probability = n.false_positive_rate = Scalar(0);
    n.distance_noise_floor = n.distance_noise_ratio = n.bearing_noise = n.orientation_noise = Scalar(0);
    return n;
  }

  /// Throws InvalidArgument naming the first parameter out of its domain.
  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(fov_half_angle) && fov_half_angle > Scalar(0) && fov_half_angle <= pi_v<Scalar>,
                   "PerceptNoise: fov_half_angle must be in (0, pi], got ", fov_half_angle);
    REORIENT_CHECK(isfinite(min_range) && min_range >= Scalar(0),
                   "PerceptNoise: min_range must be finite and >= 0, got ", min_range);
    REORIENT_CHECK(isfinite(max_range) && max_range > min_range,
                   "PerceptNoise: max_range must be finite and > min_range, got ", max_range);
    probability("miss_probability", miss_probability);
    probability("false_positive_rate", false_positive_rate);
    probability("circle_min_visible_fraction", circle_min_visible_fraction);
    non_negative("distance_noise_floor", distance_noise_floor);
    non_negative("distance_noise_ratio", distance_noise_ratio);
    non_negative("bearing_noise", bearing_noise);
    non_negative("orientation_noise", orientation_noise);
    REORIENT_CHECK(isfinite(line_point_spacing) && line_point_spacing > Scalar(0),
                   "PerceptNoise: line_point_spacing must be finite and > 0, got ", line_point_spacing);
  }

 private:
  static void probability(const char* name, Scalar v) {
    REORIENT_CHECK(v >= Scalar(0) && v <= Scalar(1), "PerceptNoise: ", name, " must be in [0, 1], got ", v);
  }
  static void non_negative(const char* name, Scalar v) {
    using std::isfinite;
    REORIENT_CHECK(isfinite(v) && v >= Scalar(0), "PerceptNoise: ", name, " must be finite and >= 0, got ", v);
  }
};

namespace detail {

/// The camera of simulate_percepts: which robot-frame points it sees, and their noisy measurement.
template <class Scalar>
struct SimulatedCamera {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  const PerceptNoise<Scalar>& noise;
  Pose2<Scalar> world_to_robot;
  Scalar head_yaw;

  bool visible(const Vector2& r) const {
    using std::abs;
    using std::atan2;
    const Scalar d = r.norm();
    if (!(d >= noise.min_range && d <= noise.max_range)) return false;
    return abs(angle_diff(atan2(r.y(), r.x()), head_yaw)) <= noise.fov_half_angle;
  }

  /// Noisy polar measurement (bearing, distance) of a robot-frame point.
  template <class Rng>
  std::pair<Scalar, Scalar> measure(const Vector2& r, Rng& rng) const {
    using std::atan2;
    const Scalar d = r.norm();
    const Scalar sd = noise.distance_noise_floor + noise.distance_noise_ratio * d;
    Scalar dn = d + sd * percept_normal<Scalar>(rng);
    if (dn < Scalar(0.01)) dn = Scalar(0.01);
    const Scalar b = wrap_angle(atan2(r.y(), r.x()) + noise.bearing_noise * percept_normal<Scalar>(rng));
    return {b, dn};
  }

  template <class Rng>
  Vector2 measure_point(const Vector2& r, Rng& rng) const {
    using std::cos;
    using std::sin;
    const auto [b, d] = measure(r, rng);
    return Vector2(d * cos(b), d * sin(b));
  }

  template <class Rng>
  bool detected(Rng& rng) const {
    return noise.miss_probability <= Scalar(0) || percept_uniform01<Scalar>(rng) >= noise.miss_probability;
  }

  /// A uniformly random point in the visible wedge (for false positives).
  template <class Rng>
  Vector2 random_visible_point(Rng& rng) const {
    using std::cos;
    using std::sin;
    const Scalar b = head_yaw + noise.fov_half_angle * (Scalar(2) * percept_uniform01<Scalar>(rng) - Scalar(1));
    const Scalar d = noise.min_range + (noise.max_range - noise.min_range) * percept_uniform01<Scalar>(rng);
    return Vector2(d * cos(b), d * sin(b));
  }

  template <class Rng>
  bool false_positive(Rng& rng) const {
    return noise.false_positive_rate > Scalar(0) && percept_uniform01<Scalar>(rng) < noise.false_positive_rate;
  }
};

}  // namespace detail

/// Simulates one camera frame seen from `true_pose` into `out` (cleared first; capacity is kept).
///
/// The camera looks along `head_yaw` [rad] relative to the torso; percepts are reported in the torso
/// (robot) frame, as a real robot's vision does after compensating the head joints. Throws
/// InvalidArgument on invalid noise parameters or a non-finite head yaw.
template <class Scalar, class Rng>
void simulate_percepts(const SplFieldModel<Scalar>& field, const Pose2<Scalar>& true_pose,
                       const PerceptNoise<Scalar>& noise, Rng& rng, SplPercepts<Scalar>& out,
                       typename detail::NonDeduced<Scalar>::type head_yaw = Scalar(0)) {
  using std::ceil;
  using std::cos;
  using std::isfinite;
  using std::sin;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  noise.validate();
  REORIENT_CHECK(isfinite(head_yaw), "simulate_percepts: head_yaw must be finite, got ", head_yaw);
  out.clear();
  const detail::SimulatedCamera<Scalar> cam{noise, true_pose.inverse(), head_yaw};

  for (const Vector2& post : field.goal_posts()) {
    const Vector2 r = cam.world_to_robot * post;
    if (!cam.visible(r) || !cam.detected(rng)) continue;
    const auto [b, d] = cam.measure(r, rng);
    out.goal_posts.push_back(GoalPostPercept<Scalar>{b, d});
  }
  if (cam.false_positive(rng)) {
    const Vector2 p = cam.random_visible_point(rng);
    out.goal_posts.push_back(GoalPostPercept<Scalar>{std::atan2(p.y(), p.x()), p.norm()});
  }

  // Line points: sample every line at the spacing with a random phase (so frames do not always report
  // the same points), keep a uniform random subset of at most max_line_points (reservoir sampling).
  std::size_t seen = 0;
  const auto offer_line_point = [&](const Vector2& world) {
    const Vector2 r = cam.world_to_robot * world;
    if (!cam.visible(r) || !cam.detected(rng)) return;
    ++seen;
    const Vector2 m = cam.measure_point(r, rng);
    if (out.line_points.size() < noise.max_line_points) {
      out.line_points.push_back(LinePointPercept<Scalar>{m});
    } else if (noise.max_line_points > 0) {
      const std::size_t j = std::uniform_int_distribution<std::size_t>(0, seen - 1)(rng);
      if (j < noise.max_line_points) out.line_points[j].position = m;
    }
  };
  for (const auto& s : field.lines()) {
    const Scalar len = (s.b - s.a).norm();
    const Scalar phase = noise.line_point_spacing * detail::percept_uniform01<Scalar>(rng);
    for (Scalar u = phase; u < len; u += noise.line_point_spacing) offer_line_point(s.a + (s.b - s.a) * (u / len));
  }
  const Circle<Scalar>& circle = field.center_circle();
  const Scalar circumference = Scalar(2) * pi_v<Scalar> * circle.radius;
  const int circle_samples = static_cast<int>(ceil(circumference / noise.line_point_spacing));
  const Scalar phase = Scalar(2) * pi_v<Scalar> * detail::percept_uniform01<Scalar>(rng);
  int circle_visible = 0;
  for (int k = 0; k < circle_samples; ++k) {
    const Scalar a = phase + Scalar(2) * pi_v<Scalar> * Scalar(k) / Scalar(circle_samples);
    const Vector2 world = circle.center + circle.radius * Vector2(cos(a), sin(a));
    if (cam.visible(cam.world_to_robot * world)) ++circle_visible;
    offer_line_point(world);
  }
  if (cam.false_positive(rng)) {
    const Vector2 p = cam.random_visible_point(rng);
    if (out.line_points.size() < noise.max_line_points) out.line_points.push_back(LinePointPercept<Scalar>{p});
  }

  for (const auto& x : field.intersections()) {
    const Vector2 r = cam.world_to_robot * x.position;
    if (!cam.visible(r) || !cam.detected(rng)) continue;
    const Vector2 m = cam.measure_point(r, rng);
    const Scalar o = wrap_angle(x.orientation - true_pose.heading() +
                                noise.orientation_noise * detail::percept_normal<Scalar>(rng));
    out.intersections.push_back(IntersectionPercept<Scalar>{m, x.type, o});
  }
  if (cam.false_positive(rng)) {
    const Vector2 p = cam.random_visible_point(rng);
    const int t = std::uniform_int_distribution<int>(0, 2)(rng);
    const Scalar o = pi_v<Scalar> * (Scalar(2) * detail::percept_uniform01<Scalar>(rng) - Scalar(1));
    out.intersections.push_back(IntersectionPercept<Scalar>{p, static_cast<IntersectionType>(t), o});
  }

  if (circle_samples > 0 && Scalar(circle_visible) >= noise.circle_min_visible_fraction * Scalar(circle_samples) &&
      cam.detected(rng)) {
    // The detector fits a circle to the visible arc; its centre error behaves like a point measurement
    // at the centre's range.
    out.center_circle = CenterCirclePercept<Scalar>{cam.measure_point(cam.world_to_robot * circle.center, rng)};
  } else if (cam.false_positive(rng)) {
    out.center_circle = CenterCirclePercept<Scalar>{cam.random_visible_point(rng)};
  }

  for (const Vector2& mark : field.penalty_marks()) {
    const Vector2 r = cam.world_to_robot * mark;
    if (!cam.visible(r) || !cam.detected(rng)) continue;
    out.penalty_marks.push_back(PenaltyMarkPercept<Scalar>{cam.measure_point(r, rng)});
  }
  if (cam.false_positive(rng)) out.penalty_marks.push_back(PenaltyMarkPercept<Scalar>{cam.random_visible_point(rng)});
}

/// As above, returning a new bundle (allocates; prefer the overload with `out` in a loop).
template <class Scalar, class Rng>
SplPercepts<Scalar> simulate_percepts(const SplFieldModel<Scalar>& field, const Pose2<Scalar>& true_pose,
                                      const PerceptNoise<Scalar>& noise, Rng& rng,
                                      typename detail::NonDeduced<Scalar>::type head_yaw = Scalar(0)) {
  SplPercepts<Scalar> out;
  simulate_percepts(field, true_pose, noise, rng, out, head_yaw);
  return out;
}

}  // namespace reorient
