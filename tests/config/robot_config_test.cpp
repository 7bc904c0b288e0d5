// RobotConfig files: round trips through to_yaml, the thesis configuration, every kind of bad input, and
// KEY=VALUE settings on top of a configuration (the command line's --set).
#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "reorient/config/robot_config.hpp"
#include "reorient/error.hpp"
#include "reorient/features/room_awareness/established_tiles_only.hpp"
#include "reorient/features/room_awareness/training_guard.hpp"
#include "reorient/features/room_awareness/twin_aware_motion.hpp"
#include "reorient/features/room_awareness/twin_contrast_monitor.hpp"
#include "reorient/features/room_awareness/twin_likelihood.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using reorient::InputError;
using reorient::RobotConfig;
using reorient::TrainingGuardParams;
using reorient::TwinAwareMotionParams;
using reorient::TwinContrastParams;
using reorient::TwinLikelihoodParams;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A double in [lo, hi) with all 53 mantissa bits random, so that the round trip is tested on values
// without a short decimal form.
double in(double lo, double hi) {
  const std::uint64_t bits = *rc::gen::arbitrary<std::uint64_t>();
  return lo + (hi - lo) * (double(bits >> 11) * 0x1p-53);
}

int in(int lo, int hi) { return *rc::gen::inRange(lo, hi); }  // [lo, hi)

template <class E>
E one_of(E a, E b) {
  return *rc::gen::element(a, b);
}

template <class E>
E one_of(E a, E b, E c) {
  return *rc::gen::element(a, b, c);
}

RobotConfig random_valid_config() {
  RobotConfig c;
  auto& ra = c.room_awareness;
  ra.cylinder.radius = in(0.5, 10.0);
  ra.cylinder.rows = in(1, 65);
  ra.cylinder.columns = in(3, 1025);
  ra.cylinder.z_min = in(-1.0, 1.0);
  ra.cylinder.z_max = ra.cylinder.z_min + in(0.1, 2.0);
  ra.cylinder.first_column_angle = in(-kPi, kPi);
  ra.cylinder.center = Eigen::Vector2d(in(-5.0, 5.0), in(-5.0, 5.0));
  ra.cylinder.wall_offset = Eigen::Vector2d(in(-0.3, 0.3), in(-0.3, 0.3));
  ra.model_window = in(1, 1000);
  ra.filter.particles = in(1, 5000);
  ra.filter.distance.kind =
      one_of(reorient::ViewDistanceKind::ssd, reorient::ViewDistanceKind::chi2, reorient::ViewDistanceKind::patch);
  ra.filter.distance.patch_norm = one_of(reorient::HistogramNorm::ssd, reorient::HistogramNorm::chi2);
  ra.filter.distance.unseen =
      one_of(reorient::UnseenTiles::skip, reorient::UnseenTiles::penalty, reorient::UnseenTiles::empty);
  ra.filter.distance.unseen_penalty = in(0.0, 2.0);
  ra.filter.motion.model = one_of(reorient::ViewMotionModel::about_camera, reorient::ViewMotionModel::about_center,
                                  reorient::ViewMotionModel::static_noise);
  ra.filter.motion.alpha = in(0.0, 0.2);
  ra.filter.motion.alpha_per_metre = in(0.0, 0.5);
  ra.filter.resample_rate = in(0.0, 0.5);
  ra.filter.injection = *rc::gen::arbitrary<bool>();
  ra.filter.injection_rate = in(0.0, 0.5);
  ra.filter.temperature = in(1e-4, 1.0);
  ra.filter.initialization = one_of(reorient::ViewInitialization::uniform, reorient::ViewInitialization::given);
  ra.filter.initial_theta = in(-kPi, kPi);
  ra.confidence.window = in(0.01, 1.0);
  ra.confidence.average_cycles = in(1, 100);
  ra.confidence.measure = one_of(reorient::ConfidenceMeasure::weights, reorient::ConfidenceMeasure::counts);
  ra.landmark_fraction = in(0.0, 1.0);
  ra.seed = *rc::gen::arbitrary<std::uint32_t>();
  // Each optional component present or absent, with random parameters when present.
  if (*rc::gen::arbitrary<bool>()) ra.components.set(TwinAwareMotionParams<double>{});
  if (*rc::gen::arbitrary<bool>()) {
    TwinContrastParams<double> tc;
    tc.min_tiles = in(1, 20);
    tc.floor = in(0.0, 1.0);
    if (*rc::gen::arbitrary<bool>()) tc.gate = reorient::TwinContrastGateParams<double>{in(0.01, 1.0)};
    if (*rc::gen::arbitrary<bool>()) tc.evidence = reorient::ContrastEvidenceParams<double>{in(1e-3, 1.0)};
    if (*rc::gen::arbitrary<bool>()) tc.tile_outliers = reorient::TileOutlierParams<double>{in(1e-3, 2.0)};
    ra.components.set(tc);
  }
  if (*rc::gen::arbitrary<bool>())
    ra.components.set(TrainingGuardParams<double>{in(1e-3, 2.0), in(1, 100)});
  if (*rc::gen::arbitrary<bool>()) ra.components.set(reorient::EstablishedTilesOnlyParams<double>{in(1, 100)});
  if (*rc::gen::arbitrary<bool>()) {
    TwinLikelihoodParams<double> tl;
    tl.noise = in(1e-3, 0.5);
    tl.min_count = in(1, 50);
    tl.outlier = in(0.0, 0.99);
    tl.outlier_sigma = in(0.01, 1.0);
    tl.dof = in(0.5, 30.0);
    tl.window_columns = in(0, 10);
    tl.novelty = in(0.01, 0.99);
    tl.confirm = in(0.1, 50.0);
    tl.temperature = in(0.1, 20.0);
    tl.average_cycles = in(1, 100);
    if (*rc::gen::arbitrary<bool>()) tl.gate.emplace();
    if (*rc::gen::arbitrary<bool>()) tl.pause_training = reorient::TwinLikelihoodPauseParams<double>{in(0.0, 10.0)};
    ra.components.set(tl);
  }
  if (*rc::gen::arbitrary<bool>()) c.controller.streaks_through_silence.emplace();
  if (*rc::gen::arbitrary<bool>()) {
    c.controller.ambiguity_pause.emplace();
    if (*rc::gen::arbitrary<bool>())
      c.controller.ambiguity_pause->silence = reorient::SilenceParams<double>{in(0.0, 10.0)};
  }
  if (*rc::gen::arbitrary<bool>())
    c.controller.confidence_calibration = reorient::ConfidenceCalibrationParams<double>{in(0.05, 20.0), in(1e-6, 1.0)};
  if (*rc::gen::arbitrary<bool>())
    c.controller.jump_guard = reorient::JumpGuardParams<double>{in(1e-3, 1.0), in(1e-3, 3.0), in(0.0, 10.0)};

  c.controller.flip_threshold = in(0.01, 1.0);
  c.controller.margin = in(0.0, 0.99);
  c.controller.min_cycles = in(1, 100);
  c.controller.cooldown_s = in(0.0, 10.0);
  c.controller.injection_gate = one_of(reorient::InjectionGateKind::evidence, reorient::InjectionGateKind::goal_confidences);
  c.controller.goal_min_fraction = in(0.01, 1.0);
  c.controller.max_cluster_spread = *rc::gen::element(0.0, kInf) + in(0.0, 2.0);

  c.mcl.particle_count = *rc::gen::inRange<std::size_t>(1, std::numeric_limits<std::size_t>::max());
  c.mcl.injection_fraction = in(0.0, 1.0);
  c.mcl.cluster_heading_radius = in(0.01, kPi);
  c.mcl.metric.lambda = in(0.0, 5.0);

  c.sensor.point_sigma = in(0.01, 1.0);
  c.sensor.outlier_probability = in(0.01, 1.0);
  c.sensor.off_carpet_log_likelihood = *rc::gen::element(0.0, -kInf) - in(0.0, 100.0);
  c.sensor.circle_candidate_headings = 2 * in(0, 50);
  c.sensor.max_candidate_intersections = *rc::gen::arbitrary<std::size_t>();
  if (*rc::gen::arbitrary<bool>()) c.sensor.line_distance_grid = reorient::DistanceGridParams<double>{in(0.001, 1.0), in(0.0, 100.0)};
  if (*rc::gen::arbitrary<bool>())
    c.sensor.camera_deviation =
        reorient::CameraDeviationParams<double>{in(0.001, 0.49), in(0.001, 0.49), in(0.06, 4.9), 2 * in(0, 20) + 1};

  c.perception.projection.max_incidence = in(0.01, kPi);
  c.perception.histogram.thresholds.c1 = in(-128, 0);
  c.perception.histogram.thresholds.c2 = in(0, 128);
  c.perception.histogram.thresholds.c3 = in(0, 10000);
  c.perception.histogram.step = in(1, 8);
  c.perception.histogram.blur = in(0.0, 1.0);
  if (*rc::gen::arbitrary<bool>()) {
    auto& n = c.perception.histogram.normalise.emplace();
    n.spread = in(1.0, 100.0);
    n.min_spread = in(1.0, 50.0);
    n.sample_step = in(1, 9);
    if (*rc::gen::arbitrary<bool>()) {
      auto& f = n.floor.emplace();
      f.near = in(0.5, 2.0);
      f.far = f.near + in(0.1, 3.0);
      f.half_width = in(0.05, 1.0);
      f.y = in(10.0, 250.0);
      f.cb = in(10.0, 250.0);
      f.cr = in(10.0, 250.0);
      f.min_samples = in(1, 500);
      f.max_chroma_offset = in(1.0, 60.0);
    }
  }

  c.combine.floor = in(0.001, 1.0);
  c.team_ball.sigma = in(0.01, 3.0);
  c.team_ball.outlier_floor = in(0.0, 1.0);
  c.mount.neck_height = in(0.2, 0.6);
  c.mount.camera_pitch = in(-0.1, 0.1);
  c.mount.camera_yaw = in(-0.1, 0.1);
  c.mount.camera_roll = in(-0.1, 0.1);
  return c;
}

std::string error_of(const std::string& text) {
  try {
    reorient::parse_robot_config(text, "robot.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("The default configuration round-trips through to_yaml", "[config][robot_config]") {
  const RobotConfig defaults;
  const std::string text = reorient::to_yaml(defaults);
  CHECK(reorient::parse_robot_config(text, "defaults") == defaults);
  // Every section is written, nested structs as nested mappings.
  for (const char* key : {"room_awareness:\n", "\ncontroller:\n", "\nmcl:\n", "\nsensor:\n", "\nperception:\n",
                          "\ncombine:\n", "\nteam_ball:\n", "\n  cylinder:\n", "\n    center: [0, 0]\n",
                          "\n      model: about_camera\n", "\n    thresholds:\n"}) {
    CHECK_THAT(text, Contains(key));
  }
}

TEST_CASE("An empty document gives the defaults", "[config][robot_config]") {
  CHECK(reorient::parse_robot_config("", "empty") == RobotConfig{});
  CHECK(reorient::parse_robot_config("# nothing set\n", "empty") == RobotConfig{});
}

TEST_CASE("Absent keys keep the defaults", "[config][robot_config]") {
  const RobotConfig c = reorient::parse_robot_config(
      "controller:\n  margin: 0.3\nroom_awareness:\n  cylinder:\n    center: [1.5, -2]\n", "partial");
  RobotConfig expected;
  expected.controller.margin = 0.3;
  expected.room_awareness.cylinder.center = Eigen::Vector2d(1.5, -2);
  CHECK(c == expected);
  CHECK(c != RobotConfig{});
}

TEST_CASE("Operator equality sees a change in a deeply nested key", "[config][robot_config]") {
  RobotConfig a, b;
  b.perception.histogram.thresholds.c3 += 1;
  CHECK(a != b);
  b = a;
  b.room_awareness.filter.distance.patch_norm = reorient::HistogramNorm::chi2;
  CHECK(a != b);
  b = a;
  b.room_awareness.cylinder.center.y() = 1e-300;
  CHECK(a != b);
}

TEST_CASE("Infinite values where the domain allows them", "[config][robot_config]") {
  const RobotConfig c = reorient::parse_robot_config(
      "controller:\n  max_cluster_spread: .inf\nsensor:\n  off_carpet_log_likelihood: -.inf\n", "inf");
  CHECK(c.controller.max_cluster_spread == kInf);
  CHECK(c.sensor.off_carpet_log_likelihood == -kInf);
  CHECK_THAT(reorient::to_yaml(c), Contains("max_cluster_spread: .inf\n"));
  CHECK(reorient::parse_robot_config(reorient::to_yaml(c), "inf") == c);
  CHECK_THAT(error_of("controller:\n  max_cluster_spread: .nan\n"),
             Contains("robot.yaml:2:23: controller.max_cluster_spread: expected a finite number, got '.nan'"));
}

TEST_CASE("Random valid configurations round-trip through to_yaml exactly", "[config][robot_config][property]") {
  rc::prop("parse of to_yaml gives the same configuration", [] {
    const RobotConfig c = random_valid_config();
    reorient::validate_robot_config(c, "generated");  // the generator stays inside every domain
    const RobotConfig back = reorient::parse_robot_config(reorient::to_yaml(c), "generated");
    RC_ASSERT(back == c);
    RC_ASSERT(reorient::to_yaml(back) == reorient::to_yaml(c));
  });
}

TEST_CASE("Our configuration file is the library default with seven components and two sensor components on",
          "[config][robot_config]") {
  const RobotConfig ours = reorient::load_robot_config(REORIENT_SOURCE_DIR "/examples/spl_nao/config/ours.yaml");
  const auto* ours_contrast = ours.room_awareness.components.get<TwinContrastParams<double>>();
  REQUIRE(ours_contrast);
  REQUIRE(ours_contrast->gate);
  CHECK(ours_contrast->gate->open_at == 0.2);
  RobotConfig expected;
  expected.room_awareness.components.set(TwinAwareMotionParams<double>{});
  TwinContrastParams<double> contrast;
  contrast.gate = reorient::TwinContrastGateParams<double>{0.2};
  contrast.evidence = reorient::ContrastEvidenceParams<double>{0.05};
  expected.room_awareness.components.set(contrast);
  expected.room_awareness.components.set(TrainingGuardParams<double>{0.15, 10});
  expected.controller.ambiguity_pause.emplace().silence.emplace();
  expected.controller.streaks_through_silence.emplace();
  expected.controller.estimate_twin_injection.emplace();
  expected.sensor.camera_deviation.emplace();
  expected.sensor.line_distance_grid.emplace();
  CHECK(ours == expected);
  // Written out, an empty component is `{}` and an absent one is not there at all.
  const std::string text = reorient::to_yaml(ours);
  CHECK_THAT(text, Contains("  twin_aware_motion: {}\n"));
  CHECK_THAT(reorient::to_yaml(RobotConfig{}), !Contains("twin_aware_motion") && !Contains("training_guard"));
}

TEST_CASE("A component section switches the component on, its absence leaves it off", "[config][robot_config]") {
  const RobotConfig on = reorient::parse_robot_config(
      "room_awareness:\n  training_guard: {}\n  twin_contrast:\n    gate:\n      open_at: 0.3\n"
      "controller:\n  ambiguity_pause:\n",
      "robot.yaml");
  const auto* guard = on.room_awareness.components.get<TrainingGuardParams<double>>();
  REQUIRE(guard);
  CHECK(guard->max_distance == TrainingGuardParams<double>{}.max_distance);
  const auto* contrast = on.room_awareness.components.get<TwinContrastParams<double>>();
  REQUIRE(contrast);
  REQUIRE(contrast->gate);
  CHECK(contrast->gate->open_at == 0.3);
  CHECK_FALSE(contrast->evidence);
  CHECK(on.controller.ambiguity_pause);
  CHECK_FALSE(on.room_awareness.components.get<TwinAwareMotionParams<double>>());
  CHECK_THAT(error_of("room_awareness:\n  training_guard:\n    max_distance: 0\n"),
             Contains("TrainingGuardParams: max_distance must be finite and > 0, got 0"));
  CHECK_THAT(error_of("room_awareness:\n  twin_contrast:\n    gate:\n      opens_at: 0.3\n"),
             Contains("robot.yaml:4:7: room_awareness.twin_contrast.gate.opens_at: unknown key"));
}

TEST_CASE("Every parameter of the schema is documented in docs/configuration.md", "[config][robot_config]") {
  // Each section's table follows its heading "### `section`"; a row names the key below the section.
  const std::string doc = reorient::read_text_file(REORIENT_SOURCE_DIR "/docs/configuration.md", "docs");
  const std::vector<std::string> keys = reorient::parameter_keys();
  CHECK(keys.size() > 80);
  for (const std::string& key : keys) {
    INFO(key);
    const std::string section = key.substr(0, key.find('.'));
    const std::size_t begin = doc.find("### `" + section + "`");
    REQUIRE(begin != std::string::npos);
    const std::size_t end = doc.find("\n### ", begin + 1);
    const std::string table = doc.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    CHECK_THAT(table, Contains("| `" + key.substr(section.size() + 1) + "` |"));
  }
}

TEST_CASE("A section round-trips through its YAML text exactly", "[config][robot_config]") {
  rc::prop("parse_section(section_to_yaml(p)) == p", [] {
    const RobotConfig c = random_valid_config();
    RobotConfig back;
    back.room_awareness =
        reorient::parse_section<reorient::RoomAwarenessParams<double>>(reorient::section_to_yaml(c.room_awareness), "s");
    back.combine = reorient::parse_section<reorient::CombineParams<double>>(reorient::section_to_yaml(c.combine), "s");
    back.mount = reorient::parse_section<reorient::CameraMount<double>>(reorient::section_to_yaml(c.mount), "s");
    // The calibrations' sections: the cylinder inside room_awareness, the confidences inside controller.
    const auto cylinder =
        reorient::parse_section<reorient::CylinderParams<double>>(reorient::section_to_yaml(c.room_awareness.cylinder), "s");
    RC_ASSERT(cylinder.radius == c.room_awareness.cylinder.radius);
    RC_ASSERT(cylinder.wall_offset == c.room_awareness.cylinder.wall_offset);
    RC_ASSERT(cylinder.center == c.room_awareness.cylinder.center);
    RC_ASSERT(cylinder.z_min == c.room_awareness.cylinder.z_min);
    RC_ASSERT(cylinder.z_max == c.room_awareness.cylinder.z_max);
    if (c.controller.confidence_calibration) {
      const auto cc = reorient::parse_section<reorient::ConfidenceCalibrationParams<double>>(
          reorient::section_to_yaml(*c.controller.confidence_calibration), "s");
      RC_ASSERT(cc.temperature == c.controller.confidence_calibration->temperature);
      RC_ASSERT(cc.floor == c.controller.confidence_calibration->floor);
    }
    RobotConfig expected;
    expected.room_awareness = c.room_awareness;
    expected.combine = c.combine;
    expected.mount = c.mount;
    RC_ASSERT(back == expected);
  });
}

TEST_CASE("An unknown key is named with its line and column", "[config][robot_config][errors]") {
  const std::string e = error_of("room_awareness:\n  filter:\n    particels: 10\n");
  CHECK_THAT(e, Contains("robot.yaml:3:5: room_awareness.filter.particels: unknown key"));
  CHECK_THAT(e, Contains("'particles'"));
  CHECK_THAT(error_of("localisation:\n  x: 1\n"), Contains("robot.yaml:1:1: localisation: unknown key"));
}

TEST_CASE("A value of the wrong type is named with the offending text", "[config][robot_config][errors]") {
  CHECK_THAT(error_of("mcl:\n  particle_count: many\n"),
             Contains("robot.yaml:2:19: mcl.particle_count: expected a non-negative integer, got 'many'"));
  CHECK_THAT(error_of("mcl:\n  particle_count: -5\n"),
             Contains("mcl.particle_count: expected a non-negative integer, got '-5'"));
  CHECK_THAT(error_of("room_awareness:\n  filter:\n    injection: 1\n"),
             Contains("robot.yaml:3:16: room_awareness.filter.injection: expected true or false, got '1'"));
  CHECK_THAT(error_of("room_awareness:\n  cylinder:\n    center: [1]\n"),
             Contains("room_awareness.cylinder.center: expected a sequence of 2 items, got 1 items"));
  CHECK_THAT(error_of("team_ball: 0.5\n"), Contains("robot.yaml:1:12: team_ball: expected a mapping, got a scalar '0.5'"));
}

TEST_CASE("An unknown enum value lists the allowed names", "[config][robot_config][errors]") {
  CHECK_THAT(error_of("room_awareness:\n  filter:\n    motion:\n      model: F_R\n"),
             Contains("robot.yaml:4:14: room_awareness.filter.motion.model: unknown value (allowed: about_camera, "
                      "about_center, static_noise), got 'F_R'"));
  CHECK_THAT(error_of("room_awareness:\n  filter:\n    distance:\n      kind: SSD\n"),
             Contains("(allowed: ssd, chi2, patch), got 'SSD'"));
}

TEST_CASE("NaN is rejected", "[config][robot_config][errors]") {
  CHECK_THAT(error_of("team_ball:\n  sigma: .nan\n"),
             Contains("robot.yaml:2:10: team_ball.sigma: expected a finite number, got '.nan'"));
  CHECK_THAT(error_of("room_awareness:\n  filter:\n    motion:\n      alpha: .inf\n"),
             Contains("room_awareness.filter.motion.alpha: expected a finite number, got '.inf'"));
}

TEST_CASE("A value outside its struct's domain gives the validate message", "[config][robot_config][errors]") {
  CHECK_THAT(error_of("room_awareness:\n  filter:\n    particles: 0\n"),
             Contains("robot.yaml: room_awareness: ViewFilterParams: particles must be in [1, 1000000], got 0"));
  CHECK_THAT(error_of("controller:\n  margin: 1\n"),
             Contains("robot.yaml: controller: ReorientationControllerParams: margin must be in [0, 1), got 1"));
  CHECK_THAT(error_of("controller:\n  jump_guard: {max_turn: 0}\n"),
             Contains("robot.yaml: controller: JumpGuardParams: max_turn must be finite and > 0 rad, got 0"));
  CHECK_THAT(error_of("mcl:\n  metric:\n    lambda: -1\n"),
             Contains("robot.yaml: mcl: PoseMetric: lambda must be finite and >= 0, got -1"));
  CHECK_THAT(error_of("sensor:\n  off_carpet_log_likelihood: .inf\n"),
             Contains("robot.yaml: sensor: SplSensorParams: off_carpet_log_likelihood must be <= 0, got inf"));
  CHECK_THAT(error_of("perception:\n  histogram:\n    thresholds: {c1: 50, c2: 40}\n"),
             Contains("robot.yaml: perception: HistogramParams: thresholds need c1 <= c2"));
}

TEST_CASE("Malformed YAML is reported with line and column", "[config][robot_config][errors]") {
  CHECK_THAT(error_of("mcl:\n  particle_count: 10\n  cluster_radius: [1, 2\n"),
             Contains("robot.yaml:4:1: malformed YAML: end of sequence flow not found"));
  CHECK_THAT(error_of("controller:\n  margin: 0.1\n margin: 0.2\n"),
             Contains("robot.yaml:3:2: malformed YAML: end of map not found"));
  CHECK_THAT(error_of("mcl: particle_count: 3\n"), Contains("robot.yaml:1:"));
}

TEST_CASE("A missing file is named in the error", "[config][robot_config][errors]") {
  const std::string path = "/nonexistent/reorient/robot.yaml";
  try {
    reorient::load_robot_config(path);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains(path + ": cannot open robot configuration"));
  }
}

namespace {

/// The InputError message of with_settings(RobotConfig{}, settings) ("no error" when it applies).
std::string settings_error(const std::vector<std::string>& settings) {
  try {
    reorient::with_settings(RobotConfig{}, settings, "--set");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("Settings apply in order, a later one winning, and leave the rest of the configuration",
          "[config][robot_config][settings]") {
  const RobotConfig c = reorient::with_settings(
      RobotConfig{},
      {"room_awareness.filter.motion.alpha=0.24", "controller.margin=0.3", "room_awareness.filter.motion.alpha=0.1",
       "room_awareness.filter.motion.model=static_noise", "mcl.particle_count=123"},
      "--set");
  RobotConfig expected;
  expected.room_awareness.filter.motion.alpha = 0.1;
  expected.room_awareness.filter.motion.model = reorient::ViewMotionModel::static_noise;
  expected.controller.margin = 0.3;
  expected.mcl.particle_count = 123;
  CHECK(c == expected);
  // No settings: the configuration as given, validated.
  CHECK(reorient::with_settings(expected, {}, "--set") == expected);
}

TEST_CASE("A component's key as a setting switches the component on (keeping it as it was when on) or, false, off",
          "[config][robot_config][settings]") {
  const RobotConfig on = reorient::with_settings(RobotConfig{}, {"room_awareness.twin_contrast={}"}, "--set");
  const auto* contrast = on.room_awareness.components.get<TwinContrastParams<double>>();
  REQUIRE(contrast);
  CHECK(contrast->min_tiles == TwinContrastParams<double>{}.min_tiles);
  CHECK_FALSE(contrast->gate);
  // A key inside an absent component switches it on with its defaults around that key.
  const RobotConfig gated =
      reorient::with_settings(RobotConfig{}, {"room_awareness.twin_contrast.gate.open_at=0.3"}, "--set");
  const auto* with_gate = gated.room_awareness.components.get<TwinContrastParams<double>>();
  REQUIRE(with_gate);
  REQUIRE(with_gate->gate);
  CHECK(with_gate->gate->open_at == 0.3);
  CHECK(with_gate->floor == TwinContrastParams<double>{}.floor);
  // `{}` on a component that is on already changes nothing of it.
  CHECK(reorient::with_settings(gated, {"room_awareness.twin_contrast={}"}, "--set") == gated);
  const RobotConfig paused = reorient::with_settings(RobotConfig{}, {"controller.ambiguity_pause={}"}, "--set");
  CHECK(paused.controller.ambiguity_pause);
  CHECK_FALSE(RobotConfig{}.controller.ambiguity_pause);
  // `false` switches a component off, a quoted "false" is not a switch.
  CHECK_FALSE(reorient::with_settings(paused, {"controller.ambiguity_pause=false"}, "--set").controller.ambiguity_pause);
  CHECK(reorient::with_settings(gated, {"room_awareness.twin_contrast=false"}, "--set") == RobotConfig{});
  CHECK_FALSE(reorient::with_settings(RobotConfig{}, {"controller.ambiguity_pause=false"}, "--set").controller.ambiguity_pause);
  CHECK_THROWS_AS(reorient::with_settings(paused, {"controller.ambiguity_pause=\"false\""}, "--set"), reorient::InputError);
  CHECK_THROWS_AS(reorient::with_settings(paused, {"controller.ambiguity_pause=true"}, "--set"), reorient::InputError);
  const RobotConfig gridded = reorient::with_settings(RobotConfig{}, {"sensor.line_distance_grid.resolution=0.01"}, "--set");
  REQUIRE(gridded.sensor.line_distance_grid);
  CHECK(gridded.sensor.line_distance_grid->resolution == 0.01);
  CHECK(gridded.sensor.line_distance_grid->margin == reorient::DistanceGridParams<double>{}.margin);
  const RobotConfig tilted = reorient::with_settings(RobotConfig{}, {"sensor.camera_deviation={pitch_nodes: 5}"}, "--set");
  REQUIRE(tilted.sensor.camera_deviation);
  CHECK(tilted.sensor.camera_deviation->pitch_nodes == 5);
  CHECK(tilted.sensor.camera_deviation->pitch_sigma == reorient::CameraDeviationParams<double>{}.pitch_sigma);
  CHECK_THROWS_WITH(reorient::with_settings(RobotConfig{}, {"sensor.camera_deviation.pitch_nodes=2"}, "--set"),
                    Catch::Contains("pitch_nodes must be odd and in [1, 41], got 2"));
}

TEST_CASE("A malformed setting, an unknown key or a bad value is an InputError naming the setting",
          "[config][robot_config][settings][errors]") {
  for (const std::string bad : {"noequals", "=1", "room_awareness.filter.motion.alpha="}) {
    INFO(bad);
    CHECK_THAT(settings_error({bad}), Contains("--set: expects KEY=VALUE") && Contains("'" + bad + "'"));
  }
  for (const std::string bad : {"a..b=1", ".mcl.particle_count=1", "mcl.=1"}) {
    INFO(bad);
    CHECK_THAT(settings_error({bad}), Contains("an empty part in the key of '" + bad + "'"));
  }
  CHECK_THAT(settings_error({"room_awareness.filter.particels=3"}),
             Contains("room_awareness.filter.particels: unknown key") && Contains("'particles'"));
  CHECK_THAT(settings_error({"localisation=1"}), Contains("localisation: unknown key"));
  CHECK_THAT(settings_error({"room_awareness.filter.motion.alpha=large"}),
             Contains("'room_awareness.filter.motion.alpha=large'") && Contains("got 'large'"));
  CHECK_THAT(settings_error({"room_awareness.filter.particles=many"}),
             Contains("room_awareness.filter.particles") && Contains("got 'many'"));
  // A setting is no file: its message has no line and column.
  CHECK_THAT(settings_error({"room_awareness.filter.particles=many"}),
             StartsWith("--set 'room_awareness.filter.particles=many': room_awareness.filter.particles:"));
  CHECK_THAT(settings_error({"room_awareness.filter.motion.model=F_R"}), Contains("(allowed: about_camera"));
  CHECK_THAT(settings_error({"room_awareness.filter.motion.alpha=[1"}), Contains("is not YAML"));
  CHECK_THAT(settings_error({"room_awareness=5"}), Contains("room_awareness: expected a mapping"));
  // Read, but outside the domain validate() allows.
  CHECK_THAT(settings_error({"room_awareness.filter.motion.alpha=-1"}),
             Contains("--set: room_awareness: ViewMotionParams: alpha must be finite and >= 0 rad, got -1"));
  CHECK_THAT(settings_error({"controller.margin=1"}), Contains("controller: ReorientationControllerParams: margin"));
  // A bad setting after good ones fails the whole call.
  CHECK_THAT(settings_error({"controller.margin=0.3", "mcl.particle_count=-5"}), Contains("mcl.particle_count"));
  CHECK_THROWS_AS(reorient::with_settings(RobotConfig{}, {"x"}, "--set"), InputError);
}

TEST_CASE("Setting one parameter changes exactly that parameter", "[config][robot_config][settings][property]") {
  rc::prop("with_settings(c, {alpha=v}) is c with alpha = v", [] {
    const RobotConfig c = random_valid_config();
    const double alpha = in(0.0, 3.0);
    std::ostringstream setting;
    setting << "room_awareness.filter.motion.alpha=" << std::setprecision(17) << alpha;
    const RobotConfig set = reorient::with_settings(c, {setting.str()}, "--set");
    RC_ASSERT(set.room_awareness.filter.motion.alpha == alpha);
    RobotConfig expected = c;
    expected.room_awareness.filter.motion.alpha = alpha;
    RC_ASSERT(set == expected);
    RobotConfig set_reset = set;
    set_reset.room_awareness.filter.motion.alpha = c.room_awareness.filter.motion.alpha;
    RC_ASSERT(reorient::to_yaml(set_reset) == reorient::to_yaml(c));
  });
}
