#pragma once
/// @file
/// A map of labelled point landmarks with a walkable floor polygon, range–bearing observations of them,
/// and a simulator that produces such observations from a true pose.
///
/// This is the perception model of arenas whose features are discrete objects rather than painted lines:
/// pillars, wall corners, beacons. Landmarks carry a class (an int, 0 … class_count − 1) but no identity
/// within their class: the six pillars of a hexagonal arena all look alike, which is exactly what makes
/// the arena C6-symmetric for a robot.
///
/// Robot frame as in spl_percepts.hpp: origin at the robot's ground point, x forward, y left, metres and
/// radians, bearings counter-clockwise from x.
///
/// simulate_landmark_percepts() mirrors simulate_percepts(): a camera looking along a head yaw with a
/// horizontal half field of view and a range limit, independent misses, false positives, and range noise
/// growing with range. It does not model occlusion (a pillar in front of a corner does not hide it).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pose2.hpp"

namespace reorient {

/// One point landmark of a map, world frame [m], with its class.
template <class Scalar>
struct Landmark {
  Eigen::Matrix<Scalar, 2, 1> position{Eigen::Matrix<Scalar, 2, 1>::Zero()};
  int label{0};
};

/// Point landmarks with class labels, and the walkable region (the floor) as a simple polygon.
///
/// Classes are ints in [0, class_count()); class_names() optionally names them (index = class), e.g.
/// {"pillar", "corner"}. The floor is a simple polygon of ≥ 3 vertices in either orientation (stored
/// counter-clockwise); contains() is true on the floor, boundary included up to rounding.
template <class Scalar>
class LandmarkMap {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;

  LandmarkMap() = default;

  /// Throws InvalidArgument (see validate()) on an empty landmark list, a non-finite coordinate, a
  /// negative class, a floor with fewer than 3 vertices or zero area, or more names than classes allow.
  LandmarkMap(std::vector<Landmark<Scalar>> landmarks, std::vector<Vector2> floor,
              std::vector<std::string> class_names = {})
      : landmarks_(std::move(landmarks)), floor_(std::move(floor)), names_(std::move(class_names)) {
    if (signed_area(floor_) < Scalar(0)) std::reverse(floor_.begin(), floor_.end());
    class_count_ = static_cast<int>(names_.size());
    for (const auto& l : landmarks_)
      if (l.label + 1 > class_count_) class_count_ = l.label + 1;
    validate();
  }

  const std::vector<Landmark<Scalar>>& landmarks() const { return landmarks_; }
  /// The floor polygon, counter-clockwise.
  const std::vector<Vector2>& floor() const { return floor_; }
  const std::vector<std::string>& class_names() const { return names_; }
  /// 1 + the largest class in use, at least the number of names.
  int class_count() const { return class_count_; }
  bool empty() const { return landmarks_.empty(); }

  /// Is `p` on the floor? (Crossing-number test; 0 for a non-finite point.)
  bool contains(const Vector2& p) const {
    if (!p.allFinite()) return false;
    bool inside = false;
    const std::size_t n = floor_.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
      const Vector2& a = floor_[i];
      const Vector2& b = floor_[j];
      if ((a.y() > p.y()) != (b.y() > p.y()) &&
          p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
        inside = !inside;
    }
    return inside;
  }

  /// Throws InvalidArgument naming the first violated invariant.
  void validate() const {
    REORIENT_CHECK(!landmarks_.empty(), "LandmarkMap: landmarks must not be empty");
    for (std::size_t i = 0; i < landmarks_.size(); ++i) {
      REORIENT_CHECK(landmarks_[i].position.allFinite(), "LandmarkMap: landmark ", i, " position must be finite");
      REORIENT_CHECK(landmarks_[i].label >= 0, "LandmarkMap: landmark ", i, " label must be >= 0, got ",
                     landmarks_[i].label);
    }
    REORIENT_CHECK(floor_.size() >= 3, "LandmarkMap: floor must have at least 3 vertices, got ", floor_.size());
    for (std::size_t i = 0; i < floor_.size(); ++i)
      REORIENT_CHECK(floor_[i].allFinite(), "LandmarkMap: floor vertex ", i, " must be finite");
    using std::abs;
    REORIENT_CHECK(abs(signed_area(floor_)) > Scalar(0), "LandmarkMap: floor must have a non-zero area");
  }

  /// Shoelace area, positive for counter-clockwise rings.
  static Scalar signed_area(const std::vector<Vector2>& ring) {
    Scalar a(0);
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vector2& p = ring[i];
      const Vector2& q = ring[(i + 1) % n];
      a += p.x() * q.y() - q.x() * p.y();
    }
    return a / Scalar(2);
  }

 private:
  std::vector<Landmark<Scalar>> landmarks_;
  std::vector<Vector2> floor_;
  std::vector<std::string> names_;
  int class_count_{0};
};

/// One observation: the class of the landmark, its range [m] and bearing [rad] in the robot frame.
template <class Scalar>
struct LandmarkPercept {
  int label{0};
  Scalar range{0};
  Scalar bearing{0};

  Eigen::Matrix<Scalar, 2, 1> position() const {
    using std::cos;
    using std::sin;
    return Eigen::Matrix<Scalar, 2, 1>(range * cos(bearing), range * sin(bearing));
  }
};

/// All observations of one camera frame, in the simulator's deterministic order (map order, then false
/// positives). clear() keeps the capacity.
template <class Scalar>
struct LandmarkPercepts {
  std::vector<LandmarkPercept<Scalar>> observations;

  void clear() { observations.clear(); }
  bool empty() const { return observations.empty(); }
  std::size_t size() const { return observations.size(); }

  /// Throws InvalidArgument naming the observation and field (label < 0, range not finite or < 0,
  /// bearing not finite).
  void validate() const {
    using std::isfinite;
    for (std::size_t i = 0; i < observations.size(); ++i) {
      const auto& o = observations[i];
      REORIENT_CHECK(o.label >= 0, "LandmarkPercepts: observation ", i, " label must be >= 0, got ", o.label);
      REORIENT_CHECK(isfinite(o.range) && o.range >= Scalar(0), "LandmarkPercepts: observation ", i,
                     " range must be finite and >= 0, got ", o.range);
      REORIENT_CHECK(isfinite(o.bearing), "LandmarkPercepts: observation ", i, " bearing must be finite, got ",
                     o.bearing);
    }
  }
};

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
    if (noise.miss_probability > Scalar(0) && detail::uniform01<Scalar>(rng) < noise.miss_probability) continue;
    const Scalar sd = noise.range_noise_floor + noise.range_noise_ratio * d;
    Scalar dn = d + sd * detail::standard_normal<Scalar>(rng);
    if (dn < Scalar(0.01)) dn = Scalar(0.01);
    const Scalar bn = wrap_angle(b + noise.bearing_noise * detail::standard_normal<Scalar>(rng));
    out.observations.push_back(LandmarkPercept<Scalar>{l.label, dn, bn});
  }
  if (noise.false_positive_rate > Scalar(0) && detail::uniform01<Scalar>(rng) < noise.false_positive_rate) {
    const int label = std::uniform_int_distribution<int>(0, map.class_count() - 1)(rng);
    const Scalar b = wrap_angle(head_yaw + half_fov * (Scalar(2) * detail::uniform01<Scalar>(rng) - Scalar(1)));
    const Scalar d = noise.min_range + (max_range - noise.min_range) * detail::uniform01<Scalar>(rng);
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
