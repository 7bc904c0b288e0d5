// The simulated body and the trial events (walking, kidnapping, falls, penalties, the n = 6 arena), and
// scenario files: each built-in scenario does what its name says, seen through the trial observer.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/twin_aware_motion.hpp"
#include "reorient/trials/scenario.hpp"
#include "reorient/trials/scenario_file.hpp"
#include "reorient/trials/trial.hpp"
#include "support/trial_fixtures.hpp"

using namespace reorient;
using namespace reorient::trials;
using Catch::Contains;
using Observed = reorient::testing::ObservedTrial;

namespace {

/// `name`, shorter, with the twin-aware F^R and the ambiguity pause (the configuration these checks of
/// the scenarios' mechanics were written against; the thesis' configuration loses some of these trials
/// in room 3, docs/trials.md).
Scenario shortened(const std::string& name) {
  Scenario s = testing::shortened_scenario(name, 40.0, 3.0);
  RobotConfig robot;
  robot.room_awareness.components.set(TwinAwareMotionParams<double>{});
  robot.controller.ambiguity_pause.emplace();
  s.robot = robot;
  return s;
}

/// The trial's frames as light copies (no particles, no image), in the room of `room_seed`.
Observed observe(const Scenario& s, std::uint64_t seed, std::uint32_t room_seed = 3) {
  return testing::observe_trial(s, make_world(s, room_seed), seed, testing::RecordDetail::light);
}

std::vector<FrameRecord> trial_frames(const Observed& o) {
  std::vector<FrameRecord> out;
  for (const auto& f : o.frames)
    if (f.phase == TrialPhase::trial) out.push_back(f);
  return out;
}

}  // namespace

TEST_CASE("Every built-in scenario validates and names itself", "[trials][scenario]") {
  for (const auto& name : list_scenarios()) {
    const Scenario s = builtin_scenario(name);
    CHECK(s.name == name);
    CHECK_NOTHROW(s.validate());
  }
  CHECK(builtin_scenario("wrong-side-walk").motion == TrialMotion::walk);
  CHECK(builtin_scenario("wrong-side-walk-goal-known").goal_known);
  CHECK(builtin_scenario("hexagon-wrong-twin").world == "hexagon_arena");
  // §4.2's evaluation stream: more than 3000 cycles, walking with the localization right, the head ±π/2.
  const Scenario e = builtin_scenario("evaluation-stream");
  CHECK((e.training_s + e.timeout_s) * e.frame_rate > 3000);
  CHECK(e.motion == TrialMotion::walk);
  CHECK(e.event == TrialEvent::none);
  CHECK(e.head_amplitude == Approx(pi_v<double> / 2));
  CHECK(e.start.y() < -1.9);  // on the sideline, off the walk between the penalty marks
}

TEST_CASE("A walking robot goes back and forth between the penalty marks with noisy odometry", "[trials][scenario]") {
  Scenario s = shortened("wrong-side-walk");
  s.event = TrialEvent::none;  // stay in the training phase's motion, no command expected to end it early
  s.timeout_s = 30.0;
  const Observed o = observe(s, 5);
  double min_x = 1e9, max_x = -1e9, max_off_line = 0;
  for (const auto& f : o.frames) {
    min_x = std::min(min_x, f.truth.x());
    max_x = std::max(max_x, f.truth.x());
    max_off_line = std::max(max_off_line, std::abs(f.truth.y()));
  }
  // 50 s at 0.15 m/s covers the 2.4 m between the marks at least once.
  CHECK(min_x < -1.1);
  CHECK(max_x > 1.1);
  // Odometry noise: the true path leaves the straight line between the marks, but not by much.
  CHECK(max_off_line > 0.005);
  CHECK(max_off_line < 0.5);
  // The localization follows the walk (it gets the commanded motion, not the true one).
  const auto& last = o.frames.back();
  CHECK((last.estimate.translation() - last.truth.translation()).norm() < 0.15);
}

TEST_CASE("The walking wrong-side trial flips onto the true twin", "[trials][scenario]") {
  const Observed o = observe(shortened("wrong-side-walk"), 2);
  CHECK(o.result.first_command == ReorientationCommand::flip);
  CHECK_FALSE(o.result.estimate_right_at_command);
  CHECK(o.result.estimate_right_after_command);
  CHECK(o.result.correct);
}

TEST_CASE("A kidnapped robot is carried to its twin pose and the behaviour flips", "[trials][scenario]") {
  const Scenario s = shortened("kidnap-twin");
  const Observed o = observe(s, 4);
  const auto trial = trial_frames(o);
  REQUIRE_FALSE(trial.empty());
  const SymmetryGroupd g = make_world(s, 3).group;
  const Pose2d twin_of_start = g.apply(1, s.start);
  CHECK((trial.front().truth.translation() - twin_of_start.translation()).norm() < 1e-9);
  // The belief was not told: it is still on the old side in the first trial frame.
  CHECK(g.closest_element(trial.front().truth, trial.front().estimate) == 1);
  CHECK(o.result.first_command == ReorientationCommand::flip);
  CHECK(o.result.correct);
}

TEST_CASE("A penalised robot is off the field for penalty_s and re-enters at a sideline twin pose",
          "[trials][scenario]") {
  const Scenario s = shortened("penalised");
  std::set<int> sides;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Observed o = observe(s, seed);
    const auto trial = trial_frames(o);
    const auto penalised = std::count_if(trial.begin(), trial.end(), [](const FrameRecord& f) { return f.penalised; });
    CHECK(penalised == std::lround(s.penalty_s * s.frame_rate));
    for (const auto& f : trial) {
      if (f.penalised) {
        CHECK(f.perceived.empty());  // no image while off the field
        CHECK_FALSE(f.decision.train_background);
        CHECK(f.decision.command == ReorientationCommand::none);
      }
    }
    const auto back = std::find_if(trial.begin(), trial.end(), [](const FrameRecord& f) { return !f.penalised; });
    REQUIRE(back != trial.end());
    CHECK(std::abs(back->truth.x()) < 0.05);
    CHECK(std::abs(std::abs(back->truth.y()) - 2.0) < 0.05);
    sides.insert(back->truth.y() > 0 ? 1 : -1);
    // Whatever side the referee chose, the first command leaves the estimate on the true twin.
    CHECK(o.result.correct);
  }
  CHECK(sides.size() == 2);  // both re-entry sides occur
}

TEST_CASE("A fall turns the true heading, pauses the robot for fall_s, and the estimate ends right",
          "[trials][scenario]") {
  const Scenario s = shortened("fall-centre");
  const Observed o = observe(s, 3);
  const auto trial = trial_frames(o);
  const auto fallen = std::count_if(trial.begin(), trial.end(), [](const FrameRecord& f) { return f.fallen; });
  CHECK(fallen == std::lround(s.fall_s * s.frame_rate));
  CHECK((trial.front().truth.translation() - s.start.translation()).norm() < 0.5);
  for (const auto& f : trial)
    if (f.fallen) CHECK_FALSE(f.decision.train_background);
  CHECK(o.result.final_on_true_twin);
  CHECK_FALSE(o.result.false_flip);
}

TEST_CASE("The hexagonal arena starts on every wrong twin and flips back", "[trials][scenario]") {
  const Scenario s = shortened("hexagon-wrong-twin");
  const TrialWorld world = make_world(s, 3);
  REQUIRE(world.group.order() == 6);
  CHECK((world.group.center() - Eigen::Vector2d(1.0, 2.0)).norm() < 1e-3);
  std::set<int> twins;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const TrialResult r = run_trial(s, world, seed);
    CHECK(r.start_twin >= 1);
    CHECK(r.start_twin <= 5);
    twins.insert(r.start_twin);
    CHECK(r.first_command == ReorientationCommand::flip);
    CHECK(r.correct);
  }
  CHECK(twins.size() >= 4);
}

TEST_CASE("A scenario file overrides a built-in base and may carry robot parameters", "[trials][scenario]") {
  const Scenario s = parse_scenario(R"(
base: wrong-side-walk
name: slow walk
walk_speed: 0.1
start: [-1.0, 0.5, 0.25]
event: kidnap_twin
training_s: 12
robot:
  controller:
    flip_threshold: 0.8
)",
                                    "slow.yaml");
  CHECK(s.name == "slow walk");
  CHECK(s.motion == TrialMotion::walk);
  CHECK(s.walk_speed == 0.1);
  CHECK(s.start.x() == -1.0);
  CHECK(s.start.heading() == 0.25);
  CHECK(s.event == TrialEvent::kidnap_twin);
  CHECK(s.training_s == 12.0);
  REQUIRE(s.robot);
  CHECK(s.robot->controller.flip_threshold == 0.8);
  CHECK_FALSE(parse_scenario("base: correct-start\n", "c.yaml").robot);
}

TEST_CASE("Bad scenario files are refused with the file, line and key named", "[trials][scenario]") {
  CHECK_THROWS_WITH(parse_scenario("training_s: 10\nwalkspeed: 0.1\n", "a.yaml"),
                    Contains("a.yaml:2") && Contains("walkspeed"));
  CHECK_THROWS_WITH(parse_scenario("event: explode\n", "b.yaml"), Contains("b.yaml") && Contains("explode"));
  CHECK_THROWS_WITH(parse_scenario("base: nope\n", "c.yaml"), Contains("c.yaml") && Contains("nope"));
  CHECK_THROWS_WITH(parse_scenario("timeout_s: -4\n", "d.yaml"), Contains("d.yaml") && Contains("timeout_s"));
  CHECK_THROWS_WITH(parse_scenario("width: .nan\n", "e.yaml"), Contains("e.yaml") && Contains("width"));
  CHECK_THROWS_WITH(parse_scenario("start: [1, 2]\n", "f.yaml"), Contains("f.yaml") && Contains("start"));
  CHECK_THROWS_WITH(parse_scenario("robot:\n  controller:\n    margin: 2\n", "g.yaml"),
                    Contains("g.yaml") && Contains("margin"));
  CHECK_THROWS_WITH(parse_scenario("world: hexagon_arena\nevent: penalty\n", "h.yaml"), Contains("SPL"));
  CHECK_THROWS_WITH(parse_scenario("a: [\n", "i.yaml"), Contains("i.yaml") && Contains("malformed"));
  CHECK_THROWS_AS(load_scenario("/nonexistent/scenario.yaml"), InputError);
  CHECK(resolve_scenario("kidnap-twin").event == TrialEvent::kidnap_twin);
}

TEST_CASE("A robot configuration with the default cylinder runs in the arena on the arena's cylinder",
          "[trials][scenario]") {
  Scenario s = parse_scenario("base: hexagon-wrong-twin\ntraining_s: 20\ntimeout_s: 30\nrobot:\n  room_awareness:\n"
                              "    twin_contrast:\n      gate:\n        open_at: 0.2\n",
                              "arena.yaml");
  const TrialResult r = run_trial(s, 2, 3);
  CHECK(r.first_command == ReorientationCommand::flip);
  CHECK(r.correct);
  // An explicit cylinder that does not follow the 6-fold group is refused with the reason.
  s.robot->room_awareness.cylinder.columns = 26;
  s.robot->room_awareness.cylinder.center = Eigen::Vector2d(1.0, 2.0);
  CHECK_THROWS_WITH(run_trial(s, 2, 3), Contains("multiple of 6"));
}
