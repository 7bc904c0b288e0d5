// The conditions of the simulated world: their levels, the per-trial draws, the true camera and the
// percepts it biases, and that realistic trials stay deterministic (trials/conditions.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/error.hpp"
#include "reorient/trials/batch.hpp"
#include "reorient/trials/world.hpp"
#include "reorient/trials/frame_record.hpp"
#include "reorient/sim/conditions.hpp"
#include "reorient/sim/true_camera.hpp"
#include "reorient/trials/scenario_file.hpp"
#include "support/trial_fixtures.hpp"

using namespace reorient;
using namespace reorient::trials;
using namespace reorient::sim;
using Catch::Contains;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180;
}

TEST_CASE("Ideal has none of the realistic world's parts, harsh doubles realistic", "[trials][conditions]") {
  const ConditionLevels ideal = ConditionLevels::of(Conditions::ideal);
  const ConditionLevels real = ConditionLevels::of(Conditions::realistic);
  const ConditionLevels harsh = ConditionLevels::of(Conditions::harsh);
  CHECK_FALSE(ideal.camera);
  CHECK_FALSE(ideal.crowd);
  CHECK(ideal.camera_pitch_deg == 0);
  CHECK(ideal.observe_after_command_s == 10);
  REQUIRE(real.camera);
  REQUIRE(real.crowd);
  CHECK(real.observe_after_command_s == 60);
  CHECK(harsh.camera_pitch_deg == 2 * real.camera_pitch_deg);
  CHECK(harsh.camera_yaw_deg == 2 * real.camera_yaw_deg);
  CHECK(harsh.torso_pitch_deg == 2 * real.torso_pitch_deg);
  CHECK(harsh.percept_pitch_deg == 2 * real.percept_pitch_deg);
  CHECK(harsh.camera->motion_blur->exposure_time_s == 2 * real.camera->motion_blur->exposure_time_s);
  CHECK(harsh.crowd->count_min > real.crowd->count_max);
  // Every kind is a world one can run: its parts pass their own checks.
  for (const Conditions c : {Conditions::realistic, Conditions::harsh}) {
    const ConditionLevels l = ConditionLevels::of(c);
    CHECK_NOTHROW(l.camera->validate());
    CHECK_NOTHROW(l.crowd->validate());
  }
}

TEST_CASE("A harsh trial runs and differs from a realistic one", "[trials][conditions]") {
  Scenario s = testing::shortened_scenario("wrong-side-head", 5.0, 1.0);
  s.training_s = 5.0;
  s.conditions = Conditions::harsh;
  const TrialResult harsh = run_trial(s, 3, 2);
  s.conditions = Conditions::realistic;
  const TrialResult real = run_trial(s, 3, 2);
  CHECK(harsh.frames > 0);
  CHECK(harsh.final_pose_error_m != real.final_pose_error_m);
}

TEST_CASE("Camera offsets are drawn per trial with the levels' spread", "[trials][conditions]") {
  const ConditionLevels real = ConditionLevels::of(Conditions::realistic);
  const CameraOffsets a = draw_camera_offsets(real, 5), b = draw_camera_offsets(real, 5);
  CHECK(a.pitch == b.pitch);
  CHECK(a.neck_height == b.neck_height);
  double sum2 = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) sum2 += std::pow(draw_camera_offsets(real, static_cast<std::uint32_t>(k)).pitch, 2);
  CHECK(std::sqrt(sum2 / n) == Approx(real.camera_pitch_deg * kDeg).epsilon(0.05));
  const CameraOffsets none = draw_camera_offsets(ConditionLevels::of(Conditions::ideal), 5);
  CHECK(none.yaw == 0);
  CHECK(none.pitch == 0);
}

TEST_CASE("The true camera is the nominal one without offsets and sway, and turns with them",
          "[trials][conditions]") {
  const CameraMount<double> mount;
  const CameraExtrinsicsd nominal = head_extrinsics(mount, 0.3, 0.1);
  const CameraExtrinsicsd same = true_extrinsics(mount, CameraOffsets{}, TorsoSway{}, 0.3, 0.1);
  CHECK((same.camera_to_robot().matrix() - nominal.camera_to_robot().matrix()).cwiseAbs().maxCoeff() < 1e-12);
  CameraOffsets o;
  o.pitch = 2 * kDeg;
  o.yaw = 1 * kDeg;
  o.neck_height = 0.004;
  const CameraExtrinsicsd off = true_extrinsics(mount, o, TorsoSway{}, 0.0, 0.0);
  const Eigen::Vector3d axis = off.camera_to_robot().linear().col(2);  // the optical axis, robot frame
  // Yaw and roll turn about the camera's own axes, so the angles couple at O(pitch · yaw).
  CHECK(std::asin(-axis.z()) == Approx(mount.camera_pitch + o.pitch).margin(1e-4));  // looks further down
  CHECK(std::atan2(axis.y(), axis.x()) == Approx(o.yaw).margin(1e-4));               // and left
  CHECK(off.center_in_robot().z() == Approx(head_extrinsics(mount, 0.0, 0.0).center_in_robot().z() + 0.004));
  // Walking sways; standing does not.
  const ConditionLevels real = ConditionLevels::of(Conditions::realistic);
  CHECK(sway_at(real, 0.1, false).pitch == 0);
  double peak = 0;
  for (double t = 0; t < 1; t += 0.005) peak = std::max(peak, std::abs(sway_at(real, t, true).pitch));
  CHECK(peak == Approx(std::sqrt(2.0) * real.torso_pitch_deg * kDeg).epsilon(0.01));
}

TEST_CASE("Percepts seen by a deviating camera are biased as a real vision module's are", "[trials][conditions]") {
  const CameraMount<double> mount;
  const CameraExtrinsicsd believed = head_extrinsics(mount, 0.0, 0.0);
  SplPercepts<double> p;
  p.line_points.push_back(LinePointPercept<double>{Eigen::Vector2d(2.0, 0.0)});
  p.line_points.push_back(LinePointPercept<double>{Eigen::Vector2d(4.0, 0.5)});
  p.goal_posts.push_back(GoalPostPercept<double>{0.1, 3.0});
  SplPercepts<double> same = p;
  reproject(same, believed, believed);
  REQUIRE(same.line_points.size() == 2);
  CHECK((same.line_points[1].position - p.line_points[1].position).norm() < 1e-9);
  CHECK(same.goal_posts[0].distance == Approx(3.0));
  // The true camera looks 1° further down than believed: what it sees lies nearer than reported, so
  // every point is reported farther, by about (d² + h²)/h · δθ.
  TorsoSway down;
  down.pitch = 1 * kDeg;
  SplPercepts<double> far = p;
  reproject(far, true_extrinsics(mount, CameraOffsets{}, down, 0.0, 0.0), believed);
  REQUIRE(far.line_points.size() == 2);
  const double h = believed.center_in_robot().z();
  const double d = far.line_points[0].position.norm();
  CHECK(d > 2.0);
  CHECK(d - 2.0 == Approx((4.0 + h * h) / h * kDeg).epsilon(0.15));
  CHECK(far.line_points[1].position.norm() - std::hypot(4.0, 0.5) > d - 2.0);  // grows with distance
  // A camera pitched far down sees a distant point where the believed one has sky: a real module drops it.
  TorsoSway steep;
  steep.pitch = 20 * kDeg;
  SplPercepts<double> lost = p;
  reproject(lost, true_extrinsics(mount, CameraOffsets{}, steep, 0.0, 0.0), believed);
  CHECK(lost.line_points.empty());
  CHECK(lost.goal_posts.empty());
}

TEST_CASE("Realistic trials depend on their seeds only", "[trials][conditions]") {
  Scenario s = testing::shortened_scenario("wrong-side-walk", 20.0, 2.0);
  s.conditions = Conditions::realistic;
  const BatchStats one = run_trials(s, 3, 40, 5u, 1);
  const BatchStats two = run_trials(s, 3, 40, 5u, 2);
  CHECK(one.same_outcome(two));
  for (std::size_t i = 0; i < one.results.size(); ++i) {
    CHECK(one.results[i].final_pose_error_m == two.results[i].final_pose_error_m);
    CHECK(one.results[i].frames == two.results[i].frames);
  }
  s.conditions = Conditions::ideal;
  const BatchStats ideal = run_trials(s, 3, 40, 5u, 1);
  CHECK(ideal.results[0].final_pose_error_m != one.results[0].final_pose_error_m);
}

TEST_CASE("Scenario files choose the conditions and the light of the trial", "[trials][conditions][scenario]") {
  const Scenario s = parse_scenario("conditions: harsh\ntrial_light: {exposure: 0.75, white_balance: [4, -6]}\n",
                                    "light.yaml");
  CHECK(s.conditions == Conditions::harsh);
  REQUIRE(s.trial_light);
  CHECK(s.trial_light->exposure == 0.75);
  CHECK(s.trial_light->white_balance.d_cb == 4);
  CHECK(s.trial_light->white_balance.d_cr == -6);
  CHECK(parse_scenario("base: correct-start\n", "x.yaml").conditions == Conditions::realistic);
  CHECK(parse_scenario("conditions: ideal\n", "x.yaml").observe_after_s() == 10);
  CHECK(parse_scenario("base: kidnap-twin\n", "x.yaml").observe_after_s() == 60);
  CHECK(parse_scenario("observe_after_command_s: 5\n", "x.yaml").observe_after_s() == 5);
  CHECK_THROWS_WITH(parse_scenario("conditions: cloudy\n", "x.yaml"), Contains("conditions") && Contains("cloudy"));
  CHECK_THROWS_WITH(parse_scenario("trial_light: {exposure: -1}\n", "x.yaml"), Contains("exposure"));
}

TEST_CASE("A world without a part of its conditions has that part as in the ideal world, the rest unchanged",
          "[trials][conditions]") {
  const ConditionLevels ideal = ConditionLevels::of(Conditions::ideal);
  const ConditionLevels real = ConditionLevels::of(Conditions::realistic);
  const ConditionLevels a = real.without(ConditionPart::camera_offsets);
  CHECK(a.camera_yaw_deg == 0);
  CHECK(a.camera_pitch_deg == 0);
  CHECK(a.camera_roll_deg == 0);
  CHECK(a.neck_height_m == 0);
  CHECK(a.torso_pitch_deg == real.torso_pitch_deg);
  CHECK(a.percept_pitch_deg == real.percept_pitch_deg);
  const ConditionLevels b = real.without(ConditionPart::body_motion);
  CHECK(b.torso_pitch_deg == 0);
  CHECK(b.torso_roll_deg == 0);
  CHECK(b.camera_bob_m == 0);
  CHECK(b.camera_pitch_deg == real.camera_pitch_deg);
  const ConditionLevels c = real.without(ConditionPart::camera_response);
  REQUIRE(c.camera);
  CHECK_FALSE(c.camera->auto_exposure);
  CHECK_FALSE(c.camera->auto_white_balance);
  CHECK_FALSE(c.camera->vignetting);
  CHECK_FALSE(c.camera->motion_blur);
  CHECK(c.camera->sensor_noise == real.camera->sensor_noise);
  CHECK(c.camera->lens_distortion == real.camera->lens_distortion);
  const ConditionLevels d = real.without(ConditionPart::lens);
  CHECK_FALSE(d.camera->lens_distortion);
  CHECK(d.camera->auto_exposure == real.camera->auto_exposure);
  CHECK_FALSE(real.without(ConditionPart::crowd).crowd);
  CHECK(real.without(ConditionPart::crowd).field_robots);
  CHECK_FALSE(real.without(ConditionPart::field_robots).field_robots);
  const ConditionLevels e = real.without(ConditionPart::percept_errors);
  CHECK(e.percept_miss == ideal.percept_miss);
  CHECK(e.percept_false_positive == ideal.percept_false_positive);
  CHECK(e.percept_pitch_deg == real.percept_pitch_deg);
  const ConditionLevels f = real.without(ConditionPart::percept_residual);
  CHECK(f.percept_pitch_deg == 0);
  CHECK(f.percept_roll_walking_deg == 0);
  CHECK(f.percept_miss == real.percept_miss);
  const ConditionLevels g = real.without(ConditionPart::light);
  CHECK(g.light_drift == 0);
  CHECK(g.light_gradient == 0);
  const ConditionLevels h = real.without(ConditionPart::head_readings);
  CHECK(h.head_reading_sigma_deg == 0);
  CHECK(h.head_reading_latency_s == 0);
  CHECK(h.observe_after_command_s == real.observe_after_command_s);
  // Every world without a part is still one that runs.
  for (const auto& [name, part] : EnumNames<ConditionPart>::values) {
    const ConditionLevels l = real.without(part);
    if (l.camera) CHECK_NOTHROW(l.camera->validate());
    if (l.crowd) CHECK_NOTHROW(l.crowd->validate());
    if (l.field_robots) CHECK_NOTHROW(l.field_robots->validate());
  }
}

TEST_CASE("Scenario files and the trials turn parts of the conditions off", "[trials][conditions][scenario]") {
  const Scenario s = parse_scenario("conditions_without: [lens, crowd]\n", "x.yaml");
  REQUIRE(s.conditions_without.size() == 2);
  CHECK_FALSE(s.levels().crowd);
  CHECK_FALSE(s.levels().camera->lens_distortion);
  CHECK(s.levels().camera->auto_exposure);
  CHECK(parse_scenario("conditions_without: []\n", "x.yaml").conditions_without.empty());
  CHECK_THROWS_WITH(parse_scenario("conditions_without: [fog]\n", "x.yaml"),
                    Contains("conditions_without[0]") && Contains("fog") && Contains("field_robots"));
  CHECK_THROWS_WITH(parse_scenario("conditions_without: lens\n", "x.yaml"),
                    Contains("conditions_without") && Contains("sequence"));
  // Turned off in a trial, a part is gone from what the robot sees: without people and robots the
  // camera image changes and nothing is passed on as an obstacle, the percepts stay as they were.
  Scenario t = testing::shortened_scenario("wrong-side-head", 2.0, 0.5);
  t.training_s = 2.0;
  t.conditions = Conditions::realistic;
  const TrialWorld world = make_world(t, 1);
  const auto images = [&](const Scenario& sc) {  // every frame's image, side by side
    std::vector<cv::Mat> all;
    TrialObserver obs;
    for (int k = -20; k <= 5; ++k) obs.image_times.push_back(0.1 * k);
    obs.on_frame = [&](const FrameRecord& f) {
      if (!f.image.empty()) all.push_back(f.image.clone());
    };
    run_trial(sc, world, 3, obs);
    cv::Mat out;
    if (!all.empty()) cv::hconcat(all, out);
    return out;
  };
  const cv::Mat with = images(t);
  t.conditions_without = {ConditionPart::crowd, ConditionPart::field_robots};
  const cv::Mat without = images(t);
  REQUIRE_FALSE(with.empty());
  REQUIRE(with.size() == without.size());
  CHECK(cv::norm(with, without, cv::NORM_L1) > 0);
  t.conditions_without = {ConditionPart::light};
  CHECK(cv::norm(images(t), with, cv::NORM_L1) > 0);
}

TEST_CASE("The active head follows the feature's suggestion within the head's speed and range",
          "[trials][head]") {
  CHECK(parse_scenario("head: active\nactive_head_speed: 1.5\n", "x.yaml").head == reorient::trials::HeadMotion::active);
  CHECK(parse_scenario("", "x.yaml").head == reorient::trials::HeadMotion::sweep);
  CHECK_THROWS_WITH(parse_scenario("head: wander\n", "x.yaml"), Contains("head") && Contains("active"));
  CHECK_THROWS_WITH(parse_scenario("active_head_speed: 0\n", "x.yaml"), Contains("active_head_speed"));

  Scenario s = testing::shortened_scenario("wrong-side-head", 6.0, 3.0);
  s.conditions = Conditions::ideal;  // the readings are the joints: the test sees the true head
  const TrialWorld world = make_world(s, 1);
  const auto trial_yaws = [&](const Scenario& sc) {
    std::vector<double> yaws;
    TrialObserver obs;
    obs.on_frame = [&](const FrameRecord& f) {
      if (f.time >= 0) yaws.push_back(f.head_yaw);
    };
    run_trial(sc, world, 4, obs);
    return yaws;
  };
  const std::vector<double> sweep = trial_yaws(s);
  s.head = reorient::trials::HeadMotion::active;
  const std::vector<double> active = trial_yaws(s);
  REQUIRE(active.size() > 10u);
  const double step = s.active_head_speed / s.frame_rate;
  for (std::size_t k = 1; k < active.size(); ++k) {
    CHECK(std::abs(active[k] - active[k - 1]) <= step + 1e-9);
    CHECK(std::abs(active[k]) <= 2.0857 + 1e-9);
  }
  bool differs = false;
  for (std::size_t k = 0; k < std::min(active.size(), sweep.size()); ++k) differs = differs || active[k] != sweep[k];
  CHECK(differs);
}
