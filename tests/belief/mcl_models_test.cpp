// The MCL's models: odometry motion model statistics, the SPL field landmarks, the percept simulator and
// the SPL sensor model (it prefers the truth and cannot tell a pose from its twin).
#include <rapidcheck/catch.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "reorient/belief/mcl/odometry_motion_model.hpp"
#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/belief/mcl/spl_sensor_model.hpp"
#include "reorient/sim/spl_percept_simulator.hpp"
#include "reorient/world/spl_field.hpp"
#include "support/generators.hpp"
#include "support/spl_sensor_properties.hpp"

using namespace reorient;
using reorient::testing::field_pose;
using reorient::testing::relative_equal;
using reorient::testing::scalar_in;

namespace {

struct Stats {
  double mean{0}, sd{0};
};

Stats stats(const std::vector<double>& v) {
  double s = 0, s2 = 0;
  for (double x : v) s += x;
  const double m = s / double(v.size());
  for (double x : v) s2 += (x - m) * (x - m);
  return {m, std::sqrt(s2 / double(v.size() - 1))};
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Odometry motion model

TEST_CASE("odometry motion model samples have the commanded mean and the documented spread", "[belief][mcl][motion]") {
  const OdometryMotionModel<double> model;  // default noise
  const Pose2d delta(0.1, 0.02, 0.2);
  const auto [st, sr] = model.sigmas(delta);
  const double dt = std::hypot(0.1, 0.02);
  const OdometryNoise<double> n;
  CHECK(st == Approx(std::sqrt(std::pow(n.trans_from_trans * dt, 2) + std::pow(n.trans_from_rot * 0.2, 2) +
                               std::pow(n.trans_floor, 2))));
  CHECK(sr == Approx(std::sqrt(std::pow(n.rot_from_rot * 0.2, 2) + std::pow(n.rot_from_trans * dt, 2) +
                               std::pow(n.rot_floor, 2))));

  // From a pose that is not the identity: P⁻¹·P' is the noisy increment Δ ⊕ ε in the robot frame.
  const Pose2d start(1.0, 2.0, 2.5);
  std::mt19937 rng(7);
  const int count = 20000;
  std::vector<double> xs, ys, ths;
  for (int i = 0; i < count; ++i) {
    const Pose2d local = start.inverse() * model.sample(start, delta, rng);
    xs.push_back(local.x());
    ys.push_back(local.y());
    ths.push_back(local.heading());
  }
  const Stats sx = stats(xs), sy = stats(ys), sth = stats(ths);
  const double se_t = 5 * st / std::sqrt(double(count)), se_r = 5 * sr / std::sqrt(double(count));
  CHECK(std::abs(sx.mean - 0.1) < se_t);
  CHECK(std::abs(sy.mean - 0.02) < se_t);
  CHECK(std::abs(sth.mean - 0.2) < se_r);
  CHECK(sx.sd == Approx(st).epsilon(0.03));
  CHECK(sy.sd == Approx(st).epsilon(0.03));
  CHECK(sth.sd == Approx(sr).epsilon(0.03));
}

TEST_CASE("odometry motion model spreads more for longer steps and turns and never below the floor",
          "[belief][mcl][motion]") {
  const OdometryMotionModel<double> model;
  const auto still = model.sigmas(Pose2d());
  CHECK(still.first == Approx(OdometryNoise<double>().trans_floor));
  CHECK(still.second == Approx(OdometryNoise<double>().rot_floor));
  CHECK(model.sigmas(Pose2d(0.2, 0, 0)).first > model.sigmas(Pose2d(0.1, 0, 0)).first);
  CHECK(model.sigmas(Pose2d(0, 0, 0.4)).second > model.sigmas(Pose2d(0, 0, 0.2)).second);
  CHECK(model.sigmas(Pose2d(0, 0, 0.4)).first > still.first);    // turning blurs the position
  CHECK(model.sigmas(Pose2d(0.2, 0, 0)).second > still.second);  // walking blurs the heading
}

TEST_CASE("odometry motion model without noise composes exactly and works in float", "[belief][mcl][motion]") {
  std::mt19937 rng(1);
  const OdometryMotionModel<double> exact(OdometryNoise<double>::none());
  const Pose2d p(0.5, -1.0, 3.0), d(0.1, 0.05, 0.4);
  CHECK(poses_close(exact.sample(p, d, rng), p * d, 1e-12));

  const OdometryMotionModel<float> f;
  const Pose2f q = f.sample(Pose2f(0.5f, -1.0f, 3.0f), Pose2f(0.1f, 0.0f, 0.1f), rng);
  CHECK(std::abs(q.x() - (Pose2f(0.5f, -1.0f, 3.0f) * Pose2f(0.1f, 0.0f, 0.1f)).x()) < 0.1f);
}

TEST_CASE("odometry noise rejects negative and non-finite parameters naming them", "[belief][mcl][motion]") {
  OdometryNoise<double> n;
  n.trans_from_rot = -0.1;
  CHECK_THROWS_WITH(OdometryMotionModel<double>(n), Catch::Contains("trans_from_rot") && Catch::Contains("-0.1"));
  n = OdometryNoise<double>();
  n.rot_floor = std::nan("");
  CHECK_THROWS_AS(OdometryMotionModel<double>(n), InvalidArgument);
}

// ---------------------------------------------------------------------------------------------------------
// SPL field

TEST_CASE("SPL field landmarks have the figures of the bundled maps", "[belief][mcl][field]") {
  const SplFieldModel<double> old_field(SplFieldDimensions::spl_2012());
  CHECK(old_field.goal_posts().size() == 4);
  for (const auto& p : old_field.goal_posts()) {
    CHECK(std::abs(p.x()) == 3.05);
    CHECK(std::abs(p.y()) == 0.75);
  }
  REQUIRE(old_field.penalty_marks().size() == 2);
  CHECK(std::abs(old_field.penalty_marks()[0].x()) == 1.2);
  CHECK(old_field.center_circle().radius == 0.6);
  CHECK(old_field.lines().size() == 5 + 6);  // boundary, halfway line, two boxes of three lines
  CHECK(old_field.distance_to_nearest_line(Eigen::Vector2d(-2.4, 0.3)) == Approx(0).margin(1e-12));  // box front
  CHECK(old_field.distance_to_nearest_line(Eigen::Vector2d(0.6, 0.0)) == Approx(0).margin(1e-12));   // circle
  CHECK(old_field.distance_to_nearest_line(Eigen::Vector2d(1.2, 0.0)) == Approx(0.6));
  CHECK_FALSE(old_field.has_center_mark());
  CHECK(old_field.carpet_half_extent().x() == Approx(3.7));
  CHECK(old_field.carpet_half_extent().y() == Approx(2.7));

  const SplFieldModel<double> field(SplFieldDimensions::spl_current());
  for (const auto& p : field.goal_posts()) {
    CHECK(std::abs(p.x()) == 4.525);
    CHECK(std::abs(p.y()) == 0.8);
  }
  CHECK(std::abs(field.penalty_marks()[0].x()) == 3.2);
  CHECK(field.center_circle().radius == 0.75);
  CHECK(field.lines().size() == 5 + 12);
  CHECK(field.distance_to_nearest_line(Eigen::Vector2d(2.85, 1.0)) == Approx(0).margin(1e-12));  // penalty area front
  CHECK(field.distance_to_nearest_line(Eigen::Vector2d(3.9, 0.0)) == Approx(0).margin(1e-12));   // goal area front
  CHECK(field.has_center_mark());
  CHECK(field.carpet_half_extent().x() == Approx(5.2));
  CHECK(field.carpet_half_extent().y() == Approx(3.7));
  CHECK(field.symmetry_group().order() == 2);
}

TEST_CASE("SPL field intersections have the expected types and orientations", "[belief][mcl][field]") {
  const auto count = [](const SplFieldModel<double>& f, IntersectionType t) {
    int c = 0;
    for (const auto& x : f.intersections()) c += x.type == t;
    return c;
  };
  const SplFieldModel<double> old_field(SplFieldDimensions::spl_2012()), field(SplFieldDimensions::spl_current());
  CHECK(count(old_field, IntersectionType::l) == 8);  // 4 corners, 4 box corners
  CHECK(count(old_field, IntersectionType::t) == 6);  // 2 on the halfway line, 4 at the boxes
  CHECK(count(old_field, IntersectionType::x) == 2);  // circle on the halfway line
  CHECK(count(field, IntersectionType::l) == 12);
  CHECK(count(field, IntersectionType::t) == 10);
  CHECK(count(field, IntersectionType::x) == 2);

  for (const auto& x : old_field.intersections()) {
    if (x.position == Eigen::Vector2d(3, 2)) {
      CHECK(x.type == IntersectionType::l);
      CHECK(x.orientation == Approx(-3 * pi_v<double> / 4));  // into the field
    }
    if (x.position == Eigen::Vector2d(0, -2)) {
      CHECK(x.type == IntersectionType::t);
      CHECK(x.orientation == Approx(pi_v<double> / 2));  // stem along the halfway line, into the field
    }
    if (x.position == Eigen::Vector2d(-3, 1.1)) {
      CHECK(x.type == IntersectionType::t);
      CHECK(x.orientation == Approx(0));
    }
  }
  CHECK(intersection_orientation_diff(IntersectionType::x, 0.1, pi_v<double> / 2) == Approx(0.1));
  CHECK(intersection_orientation_diff(IntersectionType::l, 0.1, pi_v<double> / 2) == Approx(0.1 - pi_v<double> / 2));
}

TEST_CASE("SPL field is exactly symmetric under the half turn", "[belief][mcl][field]") {
  for (const auto& dims : {SplFieldDimensions::spl_2012(), SplFieldDimensions::spl_current()}) {
    const SplFieldModel<double> f(dims);
    for (const auto& p : f.goal_posts()) {
      bool found = false;
      for (const auto& q : f.goal_posts()) found = found || q == -p;
      CHECK(found);
    }
    for (const auto& x : f.intersections()) {
      bool found = false;
      for (const auto& y : f.intersections())
        found = found || (y.position == -x.position && y.type == x.type &&
                          std::abs(angle_diff(y.orientation, x.orientation + pi_v<double>)) < 1e-15);
      CHECK(found);
    }
    for (const auto& s : f.lines()) {
      bool found = false;
      for (const auto& t : f.lines()) found = found || (t.a == -s.a && t.b == -s.b) || (t.a == -s.b && t.b == -s.a);
      CHECK(found);
    }
  }
}

TEST_CASE("SPL field dimensions are validated naming the dimension", "[belief][mcl][field]") {
  auto d = SplFieldDimensions::spl_2012();
  d.center_circle_radius = -1;
  CHECK_THROWS_WITH(SplFieldModel<double>(d), Catch::Contains("center_circle_radius") && Catch::Contains("-1"));
  d = SplFieldDimensions::spl_current();
  d.goal_area = SplBoxDimensions{2.0, 2.2};
  CHECK_THROWS_WITH(SplFieldModel<double>(d), Catch::Contains("goal_area"));
  d = SplFieldDimensions::spl_2012();
  d.goal_post_y = 2.5;
  CHECK_THROWS_AS(SplFieldModel<float>(d), InvalidArgument);
}

// ---------------------------------------------------------------------------------------------------------
// Percept simulator

TEST_CASE("noiseless simulated percepts are exact and inside the field of view", "[belief][mcl][percepts]") {
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  const auto noise = PerceptNoise<double>::noiseless();
  std::mt19937 rng(3);
  const Pose2d robot(0.5, 0.0, 0.05);  // facing the +x goal from 2.5 m, the penalty mark 0.7 m ahead
  SplPercepts<double> z;
  simulate_percepts(field, robot, noise, rng, z);
  REQUIRE(z.goal_posts.size() == 2);
  for (const auto& gp : z.goal_posts) {
    CHECK(std::abs(gp.bearing) <= noise.fov_half_angle);
    const Eigen::Vector2d w = robot * gp.position();
    CHECK(std::abs(std::abs(w.x()) - 3.05) < 1e-9);
    CHECK(std::abs(std::abs(w.y()) - 0.75) < 1e-9);
  }
  CHECK_FALSE(z.line_points.empty());
  CHECK(z.line_points.size() <= noise.max_line_points);
  for (const auto& lp : z.line_points) {
    CHECK(field.distance_to_nearest_line(robot * lp.position) < 1e-9);
    CHECK(lp.position.norm() <= noise.max_range);
    CHECK(std::abs(std::atan2(lp.position.y(), lp.position.x())) <= noise.fov_half_angle + 1e-12);
  }
  for (const auto& ip : z.intersections) {
    bool matched = false;
    for (const auto& x : field.intersections())
      matched = matched || ((robot * ip.position - x.position).norm() < 1e-9 && x.type == ip.type &&
                            std::abs(angle_diff(robot.heading() + ip.orientation, x.orientation)) < 1e-9);
    CHECK(matched);
  }
  REQUIRE(z.penalty_marks.size() == 1);
  CHECK((robot * z.penalty_marks[0].position - Eigen::Vector2d(1.2, 0)).norm() < 1e-9);
  CHECK_FALSE(z.center_circle);
}

TEST_CASE("the percept simulator looks where the head turns and is deterministic for a seed",
          "[belief][mcl][percepts]") {
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  const Pose2d robot(0.0, -1.0, 0.0);  // the centre circle is to the left
  std::mt19937 a(11), b(11);
  const auto left = simulate_percepts(field, robot, PerceptNoise<double>::noiseless(), a, pi_v<double> / 2);
  CHECK(left.center_circle.has_value());
  const auto ahead = simulate_percepts(field, robot, PerceptNoise<double>::noiseless(), b, 0.0);
  CHECK_FALSE(ahead.center_circle.has_value());

  std::mt19937 r1(5), r2(5);
  const auto z1 = simulate_percepts(field, robot, PerceptNoise<double>(), r1, 0.7);
  const auto z2 = simulate_percepts(field, robot, PerceptNoise<double>(), r2, 0.7);
  REQUIRE(z1.line_points.size() == z2.line_points.size());
  for (std::size_t i = 0; i < z1.line_points.size(); ++i)
    CHECK(z1.line_points[i].position == z2.line_points[i].position);
  CHECK(z1.size() == z2.size());

  PerceptNoise<double> bad;
  bad.miss_probability = 1.5;
  std::mt19937 r3(1);
  CHECK_THROWS_WITH(simulate_percepts(field, robot, bad, r3), Catch::Contains("miss_probability"));
}

// ---------------------------------------------------------------------------------------------------------
// Sensor model

TEST_CASE("SPL sensor model prefers the true pose over displaced ones", "[belief][mcl][sensor]") {
  for (const auto& dims : {SplFieldDimensions::spl_2012(), SplFieldDimensions::spl_current()}) {
    const SplFieldModel<double> field(dims);
    const SplSensorModel<double> model(field);
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> ux(-dims.field_length / 2, dims.field_length / 2),
        uy(-dims.field_width / 2, dims.field_width / 2), uth(-pi_v<double>, pi_v<double>);
    int frames = 0, shifted_worse = 0, turned_worse = 0;
    for (int k = 0; k < 100; ++k) {
      const Pose2d truth(ux(rng), uy(rng), uth(rng));
      const auto z = simulate_percepts(field, truth, PerceptNoise<double>(), rng, uth(rng) / 3);
      if (z.size() < 3) continue;
      ++frames;
      const double a = uth(rng);
      const double ll = model.log_likelihood(truth, z);
      shifted_worse +=
          ll > model.log_likelihood(
                   Pose2d(truth.x() + 0.5 * std::cos(a), truth.y() + 0.5 * std::sin(a), truth.heading()), z);
      turned_worse += ll > model.log_likelihood(truth * Pose2d(0, 0, a > 0 ? 0.3 : -0.3), z);
    }
    CHECK(frames >= 50);
    CHECK(shifted_worse >= frames * 95 / 100);
    CHECK(turned_worse >= frames * 95 / 100);
  }
}

TEST_CASE("SPL sensor model gives a pose and its twin the same likelihood", "[belief][mcl][sensor]") {
  for (const auto& dims : {SplFieldDimensions::spl_2012(), SplFieldDimensions::spl_current()}) {
    const SplFieldModel<double> field(dims);
    const SplSensorModel<double> model(field);
    const auto group = field.symmetry_group();
    rc::prop("log-likelihoods and likelihoods agree to 1e-9 relative for any pose and frame", [&] {
      const Pose2d truth = *field_pose(dims);
      const Pose2d particle = *field_pose(dims);
      std::mt19937 rng(*rc::gen::inRange(0, 1 << 30));
      const auto z = simulate_percepts(field, truth, PerceptNoise<double>(), rng, *scalar_in(-1.5, 1.5));
      const Pose2d twin = group.apply(1, particle);
      // The thesis' eq. 3.15 form of the twin.
      RC_ASSERT(poses_close(twin, Pose2d(-particle.x(), -particle.y(), particle.heading() + pi_v<double>), 1e-12));
      const double a = model.log_likelihood(particle, z), b = model.log_likelihood(twin, z);
      RC_ASSERT(std::isfinite(a));
      RC_ASSERT(relative_equal(a, b, 1e-9));
      RC_ASSERT(relative_equal(model.likelihood(particle, z), model.likelihood(twin, z), 1e-9));
    });
  }
}

TEST_CASE("SPL sensor model bounds the cost of a false positive", "[belief][mcl][sensor]") {
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  const SplSensorModel<double> model(field);
  SplPercepts<double> z;
  z.goal_posts.push_back({0.0, 50.0});  // a post 50 m ahead: no landmark explains it
  CHECK(model.log_likelihood(Pose2d(), z) == Approx(std::log(model.params().outlier_probability)).epsilon(1e-6));
  z.clear();
  CHECK(model.log_likelihood(Pose2d(), z) == 0.0);
  CHECK(model.log_likelihood(Pose2d(10, 0, 0), z) == model.params().off_carpet_log_likelihood);

  SplSensorParams<double> p;
  p.outlier_probability = 0;
  CHECK_THROWS_WITH(SplSensorModel<double>(field, p), Catch::Contains("outlier_probability"));
  p = SplSensorParams<double>();
  p.circle_candidate_headings = 7;
  CHECK_THROWS_WITH(SplSensorModel<double>(field, p),
                    Catch::Contains("circle_candidate_headings") && Catch::Contains("7"));
}

TEST_CASE("candidate poses from percepts contain the true pose and its twin", "[belief][mcl][sensor]") {
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  const SplSensorModel<double> model(field);
  const auto group = field.symmetry_group();
  const auto contains = [](const std::vector<Pose2d>& v, const Pose2d& p) {
    for (const auto& q : v)
      if (poses_close(q, p, 1e-6)) return true;
    return false;
  };
  const auto noise = PerceptNoise<double>::noiseless();
  std::mt19937 rng(2);
  // Goal posts: facing the +x goal.
  {
    const Pose2d robot(1.0, 0.3, -0.05);
    SplPercepts<double> z;
    z.goal_posts = simulate_percepts(field, robot, noise, rng).goal_posts;
    REQUIRE(z.goal_posts.size() == 2);
    std::vector<Pose2d> c;
    model.candidate_poses(z, c);
    CHECK(c.size() == 2);
    CHECK(contains(c, robot));
    CHECK(contains(c, group.apply(1, robot)));
  }
  // An intersection: looking at the corner (3, 2).
  {
    const Pose2d robot(2.0, 1.0, 0.7);
    SplPercepts<double> z;
    for (const auto& ip : simulate_percepts(field, robot, noise, rng).intersections)
      if ((robot * ip.position - Eigen::Vector2d(3, 2)).norm() < 1e-9) z.intersections.push_back(ip);
    REQUIRE(z.intersections.size() == 1);
    std::vector<Pose2d> c;
    model.candidate_poses(z, c);
    CHECK(contains(c, robot));
    CHECK(contains(c, group.apply(1, robot)));
  }
  // The centre circle: candidates at 24 headings, one of which is within 2π/48 of the truth.
  {
    const Pose2d robot(-1.2, 0.1, 0.05);
    SplPercepts<double> z;
    z.center_circle = simulate_percepts(field, robot, noise, rng).center_circle;
    REQUIRE(z.center_circle);
    std::vector<Pose2d> c;
    model.candidate_poses(z, c);
    CHECK(c.size() == 24);
    int near_truth = 0, near_twin = 0;
    for (const auto& q : c) {
      near_truth += poses_close(q, robot, 0.14);
      near_twin += poses_close(q, group.apply(1, robot), 0.14);
    }
    CHECK(near_truth == 1);
    CHECK(near_twin == 1);
  }
}

TEST_CASE("SPL sensor model and simulator compile and agree in float", "[belief][mcl][sensor]") {
  const SplFieldModel<float> field(SplFieldDimensions::spl_current());
  const SplSensorModel<float> model(field);
  std::mt19937 rng(4);
  const Pose2f truth(-2.0f, 1.0f, 2.8f);
  const auto z = simulate_percepts(field, truth, PerceptNoise<float>(), rng, 0.3f);
  REQUIRE(z.size() > 3);
  CHECK(model.log_likelihood(truth, z) > model.log_likelihood(truth * Pose2f(0.5f, 0.0f, 0.0f), z));
  const float a = model.log_likelihood(truth, z), b = model.log_likelihood(field.symmetry_group().apply(1, truth), z);
  CHECK(std::abs(a - b) <= 1e-4f * std::max(1.0f, std::abs(a)));
}
