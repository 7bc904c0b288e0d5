// The trials' calibrations: scenario files and --calibrate / --calibrate-cylinder turn them on, the robot
// calibrates its camera and fits its cylinder at the end of training, and what it found is reported.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "reorient/error.hpp"
#include "reorient/trials/batch.hpp"
#include "reorient/trials/scenario_file.hpp"
#include "support/trial_fixtures.hpp"

using namespace reorient;
using namespace reorient::trials;
using Catch::Contains;

namespace {

/// A short trial of `name` in the realistic hall with its camera offsets, but without what moves the
/// camera or the pose per frame (sway, head readings' errors, percepts' errors, people, robots).
Scenario realistic_without_per_frame_geometry(const std::string& name) {
  Scenario s = testing::shortened_scenario(name, 5.0, 1.0);
  s.conditions = Conditions::realistic;
  s.conditions_without = {sim::ConditionPart::body_motion, sim::ConditionPart::head_readings,
                          sim::ConditionPart::percept_residual, sim::ConditionPart::percept_errors,
                          sim::ConditionPart::crowd, sim::ConditionPart::field_robots};
  return s;
}

}  // namespace

TEST_CASE("Scenario files turn the camera calibration on with their vision's levels", "[trials][calibration][scenario]") {
  CHECK_FALSE(parse_scenario("base: wrong-side-head\n", "x.yaml").calibrate);
  const Scenario s = parse_scenario("calibrate: {noise_px: 2, max_points: 40}\n", "x.yaml");
  REQUIRE(s.calibrate);
  CHECK(s.calibrate->noise_px == 2);
  CHECK(s.calibrate->max_points == 40);
  CHECK_THROWS_WITH(parse_scenario("calibrate: {false_fraction: 1}\n", "x.yaml"),
                    Contains("calibrate") && Contains("false_fraction"));
  CHECK_THROWS_WITH(parse_scenario("world: hexagon_arena\ncalibrate: {}\n", "x.yaml"), Contains("calibrate"));
  const Scenario fixed =
      parse_scenario("camera_offsets: {yaw_deg: 1, pitch_deg: -2, roll_deg: 0.5, neck_height_m: 0.01}\nknown_mount: true\n",
                     "x.yaml");
  REQUIRE(fixed.camera_offsets);
  CHECK(fixed.camera_offsets->pitch_deg == -2);
  CHECK(fixed.known_mount);
  CHECK_THROWS_WITH(parse_scenario("camera_offsets: {pitch_deg: 45}\n", "x.yaml"), Contains("camera_offsets"));
  CHECK_THROWS_WITH(parse_scenario("calibrate: {}\nknown_mount: true\n", "x.yaml"), Contains("known_mount"));
  CHECK_FALSE(s.calibrate_body_shift);
  const Scenario shifted = parse_scenario("calibrate: {body_shift: {sigma: 0.03}}\n", "x.yaml");
  REQUIRE(shifted.calibrate_body_shift);
  CHECK(shifted.calibrate_body_shift->sigma == 0.03);
  CHECK(parse_scenario("calibrate: {body_shift: {}}\n", "x.yaml").calibrate_body_shift->sigma ==
        calibration::BodyShiftParams{}.sigma);
  CHECK_THROWS_WITH(parse_scenario("calibrate: {body_shift: {sigma: 0}}\n", "x.yaml"),
                    Contains("calibrate.body_shift.sigma"));
  CHECK_THROWS_WITH(parse_scenario("calibrate: {body_shift: {sigm: 0.1}}\n", "x.yaml"), Contains("sigm"));
}

TEST_CASE("A trial that calibrates finds the world's camera", "[trials][calibration]") {
  // The realistic world's camera offsets, without the parts that move the camera per frame or the pose:
  // the calibration must find the trial's offsets.
  Scenario s = realistic_without_per_frame_geometry("wrong-side-head");
  s.calibrate = sim::LinePixelParams{};
  const BatchStats b = run_trials(s, 2, 3, 4u, 1);
  CHECK(b.calibrated == 2);
  CHECK(b.calibration_failed == 0);
  REQUIRE(b.calibration_rms_error);
  const double deg = 3.14159265358979323846 / 180;
  CHECK(b.calibration_rms_error->pitch < 0.2 * deg);
  CHECK(b.calibration_rms_error->yaw < 0.2 * deg);
  CHECK(b.calibration_rms_error->roll < 0.2 * deg);
  CHECK(b.calibration_rms_error->neck_height < 0.005);
  for (const TrialResult& r : b.results) REQUIRE(r.calibration_error);
  // Fixed offsets are the ones the calibration finds.
  s.camera_offsets = Scenario::FixedCameraOffsets{1.5, -2.0, 0.5, 0.008};
  const BatchStats fixed = run_trials(s, 1, 3, 4u, 1);
  REQUIRE(fixed.results.at(0).calibration_error);
  CHECK(std::abs(fixed.results[0].calibration_error->pitch) < 0.2 * deg);
  s.calibrate.reset();
  const BatchStats none = run_trials(s, 1, 3, 4u, 1);
  CHECK(none.calibrated == 0);
  CHECK_FALSE(none.calibration_rms_error);
}

TEST_CASE("A trial calibrates on the training frames its robot trained on", "[trials][calibration]") {
  // A jump guard that takes every cycle's scatter for a jump lets no training frame train after the
  // first: the calibration must then have too few frames and refuse, keeping the nominal mount.
  Scenario s = realistic_without_per_frame_geometry("wrong-side-head");
  s.calibrate = sim::LinePixelParams{};
  const BatchStats trained = run_trials(s, 1, 3, 4u, 1);
  REQUIRE(trained.calibrated == 1);
  RobotConfig robot;
  robot.controller.jump_guard = JumpGuardParams<double>{1e-9, 1e-9, 1000.0};
  s.robot = robot;
  const BatchStats guarded = run_trials(s, 1, 3, 4u, 1);
  CHECK(guarded.calibrated == 0);
  CHECK(guarded.calibration_failed == 1);
}

TEST_CASE("Scenario files turn the cylinder fit on, and only for a training that walks", "[trials][calibration][scenario]") {
  CHECK_FALSE(parse_scenario("base: wrong-side-walk\n", "x.yaml").calibrate_cylinder);
  const Scenario s = parse_scenario("base: wrong-side-walk\ncalibrate_cylinder: {view_stride: 2, radius_max: 9}\n", "x.yaml");
  REQUIRE(s.calibrate_cylinder);
  CHECK(s.calibrate_cylinder->view_stride == 2);
  CHECK(s.calibrate_cylinder->params.radius_max == 9);
  CHECK_FALSE(s.calibrate_cylinder->params.elevation_band);
  const Scenario banded =
      parse_scenario("base: wrong-side-walk\ncalibrate_cylinder: {elevation_band: {max: 0.2}}\n", "x.yaml");
  REQUIRE(banded.calibrate_cylinder);
  REQUIRE(banded.calibrate_cylinder->params.elevation_band);
  CHECK(banded.calibrate_cylinder->params.elevation_band->min == 0.0);
  CHECK(banded.calibrate_cylinder->params.elevation_band->max == 0.2);
  CHECK_THROWS_WITH(
      parse_scenario("base: wrong-side-walk\ncalibrate_cylinder: {elevation_band: {min: 0.3, max: 0.2}}\n", "x.yaml"),
      Contains("calibrate_cylinder") && Contains("elevation_band"));
  CHECK_THROWS_WITH(parse_scenario("calibrate_cylinder: {view_stride: 0}\n", "x.yaml"),
                    Contains("calibrate_cylinder") && Contains("view_stride"));
  CHECK_THROWS_WITH(parse_scenario("calibrate_cylinder: {radius_min: 5, radius_max: 4}\n", "x.yaml"),
                    Contains("calibrate_cylinder") && Contains("radius"));
  // The ideal world's standing training sees the hall from one place only.
  CHECK_THROWS_WITH(parse_scenario("conditions: ideal\ncalibrate_cylinder: {}\n", "x.yaml"),
                    Contains("calibrate_cylinder") && Contains("walks"));
}

TEST_CASE("A trial that fits its cylinder relearns its background on it", "[trials][calibration]") {
  // The realistic hall and camera with the poses the training holds near the truth (no per-frame
  // geometry): the fitted cylinder must make a tile look more alike from the training's places.
  Scenario s = realistic_without_per_frame_geometry("wrong-side-walk");
  s.known_mount = true;
  s.calibrate_cylinder = Scenario::CylinderFit{};
  const BatchStats b = run_trials(s, 2, 3, 4u, 1);
  CHECK(b.cylinders_fitted + b.cylinder_fit_failed == 2);
  REQUIRE(b.cylinders_fitted == 2);
  REQUIRE(b.spread_before);
  REQUIRE(b.spread_after);
  CHECK(*b.spread_after < *b.spread_before);
  const CylinderParams<double> configured;
  for (const TrialResult& r : b.results) {
    REQUIRE(r.cylinder_fit);
    const CylinderParams<double>& c = r.cylinder_fit->cylinder;
    CHECK(c.radius >= s.calibrate_cylinder->params.radius_min);
    CHECK(c.radius <= s.calibrate_cylinder->params.radius_max);
    CHECK(c.rows == configured.rows);
    CHECK(c.columns == configured.columns);
    CHECK(c.radius != configured.radius);
  }
  // The same seed fits the same cylinder; without the fit nothing is reported.
  const BatchStats again = run_trials(s, 1, 3, 4u, 1);
  REQUIRE(again.results.at(0).cylinder_fit);
  CHECK(again.results[0].cylinder_fit->cylinder.radius == b.results[0].cylinder_fit->cylinder.radius);
  s.calibrate_cylinder.reset();
  const BatchStats none = run_trials(s, 1, 3, 4u, 1);
  CHECK(none.cylinders_fitted == 0);
  CHECK(none.cylinder_fit_failed == 0);
  CHECK_FALSE(none.spread_before);
}
