#pragma once
/// @file
/// simulate_landmark_percepts(): range–bearing observations (reorient/belief/mcl/landmark_percepts.hpp)
/// of a LandmarkMap's landmarks from a true pose, with LandmarkNoise.
///
/// It mirrors simulate_percepts(): a camera looking along a head yaw with a horizontal half field of
/// view and a range limit, independent misses, false positives, and range noise growing with range. It
/// does not model occlusion (a pillar in front of a corner does not hide it). Header-only on the core
/// (Eigen and std only): the sim wing's reorient::sim_percepts target, which needs no OpenCV.

#include <cmath>
#include <random>

#include <Eigen/Core>

#include "reorient/belief/mcl/landmark_percepts.hpp"
#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/sim/percept_draws.hpp"
#include "reorient/world/landmark_map.hpp"

namespace reorient {

/// Noise of simulate_landmark_percepts(). Defaults: a NAO-class camera detecting pillars and corners.
template <class Scalar>
struct LandmarkNoise {
  /// Nothing nearer than this is seen (below the camera's vertical field of view) [m].
  Scalar min_range{Scalar(0.2)};
  /// Probability that a visible landmark is not reported, in [0, 1].
  Scalar miss_probability{Scalar(0.1)};
  /// Probability per frame of one spurious observation of a random class anywhere in view, in [0, 1].
  Scalar false_positive_rate{Scalar(0.05)};
  /// Range noise σ_r = range_noise_floor + range_noise_ratio · r [m, m/m] (a pixel error on the ground
  /// grows with distance).
  Scalar range_noise_floor{Scalar(0.02)};
  Scalar range_noise_ratio{Scalar(0.05)};
  /// Bearing noise σ [rad].
  Scalar bearing_noise{Scalar(0.02)};

  /// Perfect detection: no noise, misses or false positives.
  static LandmarkNoise noiseless() {
    LandmarkNoise n;
    n.miss_probability = n.false_positive_rate = Scalar(0);
    n.range_noise_floor = n.range_noise_ratio = n.bearing_noise = Scalar(0);
    return n;
  }

  /// Throws InvalidArgument naming the first parameter out of its domain.
  void validate() const {
    non_negative("min_range", min_range);
    probability("miss_probability", miss_probability);
    probability("false_positive_rate", false_positive_rate);
    non_negative("range_noise_floor", range_noise_floor);
    non_negative("range_noise_ratio", range_noise_ratio);
    non_negative("bearing_noise", bearing_noise);
  }

 private:
  static void probability(const char* name, Scalar v) {
    REORIENT_CHECK(v >= Scalar(0) && v <= Scalar(1), "LandmarkNoise: ", name, " must be in [0, 1], got ", v);
  }
  static void non_negative(const char* name, Scalar v) {
    using std::isfinite;
    REORIENT_CHECK(isfinite(v) && v >= Scalar(0), "LandmarkNoise: ", name, " must be finite and >= 0, got ", v);
  }
};

/// Horizontal half field of view of the NAO v4 camera: 60.97° / 2 [rad].
template <class Scalar>
constexpr Scalar nao_v4_half_fov = Scalar(0.532075);

/// Simulates one frame seen from `true_pose` into `out` (cleared first; capacity kept).
///
/// A landmark is visible when its range is in [noise.min_range, max_range] and its bearing within
/// `half_fov` of `head_yaw` (relative to the torso). Per landmark in map order: one uniform draw for the
/// miss (skipped when miss_probability is 0), then two standard normals (range, bearing). Then one
/// uniform draw for a false positive (skipped when its rate is 0) and, if one occurs, a class, bearing and
/// range drawn uniformly in view. Draws use std::uniform_real_distribution / std::normal_distribution
/// on `rng`, as simulate_percepts() does. Noisy ranges are floored at 0.01 m.
///
/// Throws InvalidArgument on bad noise, an empty or invalid map, a non-finite pose or head yaw,
/// half_fov outside (0, π] or max_range not > min_range.
template <class Scalar, class Rng>
void simulate_landmark_percepts(const LandmarkMap<Scalar>& map, const Pose2<Scalar>& true_pose,
                                const LandmarkNoise<Scalar>& noise, Rng& rng, LandmarkPercepts<Scalar>& out,
                                typename detail::NonDeduced<Scalar>::type head_yaw = Scalar(0),
                                typename detail::NonDeduced<Scalar>::type half_fov = nao_v4_half_fov<Scalar>,
                                typename detail::NonDeduced<Scalar>::type max_range = Scalar(6)) {
  using std::abs;
  using std::atan2;
  using std::isfinite;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  noise.validate();
  map.validate();
  REORIENT_CHECK(true_pose.translation().allFinite() && isfinite(true_pose.heading()),
                 "simulate_landmark_percepts: true_pose must be finite");
  REORIENT_CHECK(isfinite(head_yaw), "simulate_landmark_percepts: head_yaw must be finite, got ", head_yaw);
  REORIENT_CHECK(isfinite(half_fov) && half_fov > Scalar(0) && half_fov <= pi_v<Scalar>,
                 "simulate_landmark_percepts: half_fov must be in (0, pi], got ", half_fov);
  REORIENT_CHECK(isfinite(max_range) && max_range > noise.min_range,
                 "simulate_landmark_percepts: max_range must be finite and > min_range (", noise.min_range,
                 " m), got ", max_range);
  out.clear();
  const Pose2<Scalar> inv = true_pose.inverse();
  for (const auto& l : map.landmarks()) {
    const Vector2 r = inv * l.position;
    const Scalar d = r.norm();
    if (!(d >= noise.min_range && d <= max_range)) continue;
    const Scalar b = atan2(r.y(), r.x());
    if (abs(angle_diff(b, head_yaw)) > half_fov) continue;
    if (noise.miss_probability > Scalar(0) && detail::percept_uniform01<Scalar>(rng) < noise.miss_probability) continue;
    const Scalar sd = noise.range_noise_floor + noise.range_noise_ratio * d;
    Scalar dn = d + sd * detail::percept_normal<Scalar>(rng);
    if (dn < Scalar(0.01)) dn = Scalar(0.01);
    const Scalar bn = wrap_angle(b + noise.bearing_noise * detail::percept_normal<Scalar>(rng));
    out.observations.push_back(LandmarkPercept<Scalar>{l.label, dn, bn});
  }
  if (noise.false_positive_rate > Scalar(0) && detail::percept_uniform01<Scalar>(rng) < noise.false_positive_rate) {
    const int label = std::uniform_int_distribution<int>(0, map.class_count() - 1)(rng);
    const Scalar b = wrap_angle(head_yaw + half_fov * (Scalar(2) * detail::percept_uniform01<Scalar>(rng) - Scalar(1)));
    const Scalar d = noise.min_range + (max_range - noise.min_range) * detail::percept_uniform01<Scalar>(rng);
    out.observations.push_back(LandmarkPercept<Scalar>{label, d, b});
  }
}

/// As above, returning a new bundle (allocates; prefer the overload with `out` in a loop).
template <class Scalar, class Rng>
LandmarkPercepts<Scalar> simulate_landmark_percepts(const LandmarkMap<Scalar>& map, const Pose2<Scalar>& true_pose,
                                                    const LandmarkNoise<Scalar>& noise, Rng& rng,
                                                    typename detail::NonDeduced<Scalar>::type head_yaw = Scalar(0),
                                                    typename detail::NonDeduced<Scalar>::type half_fov =
                                                        nao_v4_half_fov<Scalar>,
                                                    typename detail::NonDeduced<Scalar>::type max_range = Scalar(6)) {
  LandmarkPercepts<Scalar> out;
  simulate_landmark_percepts(map, true_pose, noise, rng, out, head_yaw, half_fov, max_range);
  return out;
}

}  // namespace reorient
