#pragma once
// A simulated walk on an SPL field for the MCL tests: a robot follows waypoints, reports noisy odometry,
// sweeps its head and perceives through simulate_percepts; the filter runs one step per cycle.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "reorient/belief/mcl/monte_carlo_localization.hpp"
#include "reorient/belief/mcl/odometry_motion_model.hpp"
#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/belief/mcl/spl_sensor_model.hpp"
#include "reorient/sim/spl_percept_simulator.hpp"
#include "reorient/world/spl_field.hpp"

namespace reorient::testing {

template <class Scalar>
using SplMcl = MonteCarloLocalization<Scalar, OdometryMotionModel<Scalar>, SplSensorModel<Scalar>>;

template <class Scalar>
SplMcl<Scalar> make_spl_mcl(const SplFieldDimensions& dims, const MclParams<Scalar>& params = {}) {
  const SplFieldModel<Scalar> field(dims);
  return SplMcl<Scalar>(OdometryMotionModel<Scalar>(), SplSensorModel<Scalar>(field), field.symmetry_group(), params);
}

/// The true robot: waypoint follower with a unicycle controller, 10 Hz.
template <class Scalar>
struct WalkingRobot {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  Pose2<Scalar> pose;
  std::vector<Vector2> waypoints;
  std::size_t next{0};
  Scalar dt{Scalar(0.1)};
  Scalar speed{Scalar(0.25)};          // m/s
  Scalar turn_rate{Scalar(0.8)};       // rad/s
  Scalar head_amplitude{Scalar(1.0)};  // rad
  Scalar head_period{Scalar(3.0)};     // s
  Scalar time{0};

  /// Advances one cycle; returns the true increment in the robot frame.
  Pose2<Scalar> move() {
    using std::abs;
    using std::atan2;
    Vector2 r = pose.inverse() * waypoints[next];
    if (r.norm() < Scalar(0.15)) {
      next = (next + 1) % waypoints.size();
      r = pose.inverse() * waypoints[next];
    }
    const Scalar bearing = atan2(r.y(), r.x());
    const Scalar w = std::clamp(Scalar(2) * bearing, -turn_rate, turn_rate);
    const Scalar v = abs(bearing) < Scalar(0.4) ? speed : Scalar(0);
    Pose2<Scalar> delta(v * dt, Scalar(0), w * dt);
    pose = pose * delta;
    time += dt;
    return delta;
  }

  Scalar head_yaw() const {
    using std::sin;
    return head_amplitude * sin(Scalar(2) * pi_v<Scalar> * time / head_period);
  }
};

/// What the odometry reports for a true increment: 5 % scale error per step and a small additive noise.
template <class Scalar, class Rng>
Pose2<Scalar> noisy_odometry(const Pose2<Scalar>& truth, Rng& rng) {
  std::normal_distribution<Scalar> n(Scalar(0), Scalar(1));
  const Scalar dx = truth.x() * (Scalar(1) + Scalar(0.05) * n(rng)) + Scalar(0.002) * n(rng);
  const Scalar dy = truth.y() + Scalar(0.002) * n(rng);
  const Scalar dth = truth.heading() * (Scalar(1) + Scalar(0.05) * n(rng)) + Scalar(0.003) * n(rng);
  return Pose2<Scalar>(dx, dy, dth);
}

/// Corners of a rectangle between the penalty marks: x = ±penalty_mark_x, |y| at most the mark distance
/// and 0.8 m inside the side lines.
template <class Scalar>
std::vector<Eigen::Matrix<Scalar, 2, 1>> square_between_marks(const SplFieldDimensions& d) {
  const Scalar a = Scalar(d.penalty_mark_x);
  const Scalar b = Scalar(std::min(d.penalty_mark_x, d.field_width / 2 - 0.8));
  using V = Eigen::Matrix<Scalar, 2, 1>;
  return {V(a, b), V(-a, b), V(-a, -b), V(a, -b)};
}

}  // namespace reorient::testing
