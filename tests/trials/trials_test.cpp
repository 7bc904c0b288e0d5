// The trials wing: one closed-loop trial per scenario kind, batches independent of the thread count,
// trials without features, and scenario lookup errors (docs/trials.md).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "reorient/error.hpp"
#include "reorient/trials/batch.hpp"
#include "reorient/trials/plots.hpp"
#include "reorient/trials/scenario.hpp"
#include "reorient/trials/scenario_file.hpp"
#include "reorient/trials/trial.hpp"
#include "support/trial_fixtures.hpp"

using namespace reorient;
using namespace reorient::trials;
using Catch::Contains;

namespace {

Scenario quick(const std::string& name) { return testing::shortened_scenario(name, 60.0, 5.0); }

void check_same(const TrialResult& a, const TrialResult& b) {
  CHECK(a.seed == b.seed);
  CHECK(a.first_command == b.first_command);
  CHECK(a.time_to_command_s == b.time_to_command_s);
  CHECK(a.estimate_right_at_command == b.estimate_right_at_command);
  CHECK(a.final_on_true_twin == b.final_on_true_twin);
  CHECK(a.final_pose_error_m == b.final_pose_error_m);
  CHECK(a.correct == b.correct);
  CHECK(a.failed == b.failed);
  CHECK(a.wrong_command == b.wrong_command);
  CHECK(a.false_flip == b.false_flip);
  CHECK(a.frames == b.frames);
}

}  // namespace

TEST_CASE("A wrong-side head-only trial ends with a flip onto the true twin", "[trials]") {
  const Scenario s = quick("wrong-side-head");
  REQUIRE(s.starts_wrong());
  REQUIRE(s.width == 160);
  const TrialResult r = run_trial(s, 7, 3);
  INFO("first command " << to_string(r.first_command) << " at " << r.time_to_command_s.value_or(-1) << " s");
  CHECK(r.first_command == ReorientationCommand::flip);
  REQUIRE(r.time_to_command_s);
  CHECK(*r.time_to_command_s < s.timeout_s);
  CHECK_FALSE(r.estimate_right_at_command);
  CHECK(r.final_on_true_twin);
  CHECK(r.final_pose_error_m < 0.3);
  CHECK(r.correct);
  CHECK_FALSE(r.failed);
  CHECK_FALSE(r.wrong_command);
  CHECK_FALSE(r.false_flip);
}

TEST_CASE("A trial is deterministic for its seeds", "[trials]") {
  const Scenario s = quick("wrong-side-head-goal-known");
  check_same(run_trial(s, 11, 5), run_trial(s, 11, 5));
}

TEST_CASE("A correct-start trial never flips", "[trials]") {
  const Scenario s = quick("correct-start");
  REQUIRE_FALSE(s.starts_wrong());
  for (std::uint64_t seed : {1u, 2u}) {
    const TrialResult r = run_trial(s, seed, 3);
    INFO("seed " << seed << ": first command " << to_string(r.first_command));
    CHECK(r.first_command != ReorientationCommand::flip);
    CHECK_FALSE(r.false_flip);
    CHECK(r.final_on_true_twin);
    CHECK(r.correct);
    CHECK_FALSE(r.failed);
  }
}

TEST_CASE("run_trials gives the same statistics on 2 threads as on 1", "[trials][batch]") {
  const Scenario s = quick("wrong-side-head");
  const BatchStats one = run_trials(s, 4, 100, 9, 1);
  int calls = 0;
  const BatchStats two = run_trials(s, 4, 100, 9, 2, [&](int done, int total) {
    ++calls;
    CHECK(done <= total);
    CHECK(total == 4);
  });
  CHECK(calls == 4);
  CHECK(one.same_outcome(two));
  CHECK(one.trials == 4);
  CHECK(one.flip + one.purge + one.none == 4);
  CHECK(one.scenario == two.scenario);
  CHECK(one.correct == two.correct);
  CHECK(one.flip == two.flip);
  CHECK(one.purge == two.purge);
  CHECK(one.none == two.none);
  CHECK(one.failed == two.failed);
  CHECK(one.wrong_command == two.wrong_command);
  CHECK(one.false_flip == two.false_flip);
  CHECK(one.time_to_command_s == two.time_to_command_s);
  CHECK(one.final_pose_error_m == two.final_pose_error_m);
  REQUIRE(one.results.size() == two.results.size());
  for (std::size_t i = 0; i < one.results.size(); ++i) {
    CHECK(one.results[i].seed == 100 + i);  // trial i uses seed S + i
    check_same(one.results[i], two.results[i]);
  }
}

TEST_CASE("Summary statistics use nearest-rank percentiles", "[trials][batch]") {
  const Summary s = Summary::of({5, 1, 4, 2, 3, 6, 7, 8, 9, 10});
  CHECK(*s.median == Approx(5.5));
  CHECK(*s.p90 == 9);
  CHECK(*s.max == 10);
  const Summary e = Summary::of({});
  CHECK_FALSE(e.median);
  CHECK_FALSE(e.max);
}

TEST_CASE("Unknown scenarios and bad batch arguments are rejected with the value named", "[trials]") {
  CHECK_THROWS_AS(builtin_scenario("nope"), InvalidArgument);
  CHECK_THROWS_WITH(builtin_scenario("nope"), Contains("nope") && Contains("wrong-side-head") &&
                                                  Contains("wrong-side-head-goal-known") && Contains("correct-start"));
  const auto names = list_scenarios();
  REQUIRE(names.size() == 10);
  for (const auto& n : names) CHECK(builtin_scenario(n).name == n);
  const Scenario s = quick("correct-start");
  CHECK_THROWS_WITH(run_trials(s, 0, 1, 1, 1), Contains("trials") && Contains("0"));
  CHECK_THROWS_WITH(run_trials(s, 1, 1, 1, -1), Contains("threads"));
  Halls halls;
  halls.room_seed = 1;
  CHECK_THROWS_WITH(run_trials(s, 4, 1, halls, 1, {}, Shard{4, 4}), Contains("shard 4/4"));
  CHECK_THROWS_WITH(run_trials(s, 2, 1, halls, 1, {}, Shard{2, 3}), Contains("holds none"));
  Scenario bad = s;
  bad.frame_rate = 5;
  CHECK_THROWS_WITH(run_trial(bad, 1, 1), Contains("frame_rate") && Contains("5"));
  bad = s;
  bad.world = "spl_2020";
  CHECK_THROWS_WITH(run_trial(bad, 1, 1), Contains("spl_2020"));
}

TEST_CASE("An observer sees every frame and does not change the trial", "[trials][observer]") {
  const Scenario s = quick("wrong-side-head");
  const TrialWorld world = make_world(s, 3);
  const TrialResult plain = run_trial(s, world, 7);
  const auto [observed, records] = testing::observe_trial(s, world, 7, testing::RecordDetail::whole, {0.0, -1.0});
  check_same(plain, observed);

  const long training = std::lround(s.training_s * s.frame_rate);
  REQUIRE(static_cast<long>(records.size()) == training + observed.frames);
  int images = 0, commands = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const FrameRecord& r = records[i];
    CHECK(r.frame == static_cast<int>(i));
    CHECK(r.phase == (static_cast<long>(i) < training ? TrialPhase::training : TrialPhase::trial));
    CHECK(r.confidence.size() == 2);
    CHECK(r.view_particles.size() == 100);
    CHECK_FALSE(r.mcl_particles.empty());
    if (!r.image.empty()) {
      ++images;
      CHECK(r.image.cols == s.width);
      CHECK_FALSE(r.projection.visible.empty());
    }
    if (r.decision.command != ReorientationCommand::none) {
      ++commands;
      CHECK(r.phase == TrialPhase::trial);
      CHECK(r.time == Approx(*observed.time_to_command_s));
    }
  }
  CHECK(images == 2);
  CHECK(commands >= 1);
  CHECK(records[static_cast<std::size_t>(training)].time == 0.0);
  CHECK(records.front().time == Approx(-s.training_s));
}

TEST_CASE("The plots of a recorded trial are readable PNG files", "[trials][plots]") {
  const Scenario s = quick("wrong-side-head");
  const TrialWorld world = make_world(s, 3);
  const std::vector<FrameRecord> records =
      testing::observe_trial(s, world, 7, testing::RecordDetail::whole, {0.5}).frames;
  const FrameRecord* snap = nullptr;
  for (const auto& r : records)
    if (!r.image.empty()) snap = &r;
  REQUIRE(snap != nullptr);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "reorient_trials_plots_test";
  std::filesystem::create_directories(dir);
  const std::vector<std::pair<std::string, cv::Mat>> plots{
      {"confidence.png", plot_confidence_history(records, "test")},
      {"field.png", plot_field(world.world.field, *snap)},
      {"cylinder.png", plot_cylinder(Cylinder<double>(world.cylinder), *snap)},
      {"camera.png", plot_camera(*snap)}};
  for (const auto& [name, img] : plots) {
    const std::string path = (dir / name).string();
    write_png(path, img);
    const cv::Mat back = cv::imread(path);
    INFO(path);
    CHECK(back.cols > 0);
    CHECK(back.rows > 0);
  }
  CHECK_THROWS_AS(plot_camera(records.front()), InvalidArgument);  // no image on that frame
  CHECK_THROWS_AS(plot_confidence_history({}, "x"), InvalidArgument);
  CHECK_THROWS_WITH(write_png((dir / "no/such/dir/x.png").string(), plots[0].second), Contains("no/such/dir"));
  std::ostringstream csv;
  write_history_csv(records, csv);
  const std::string text = csv.str();
  CHECK(std::count(text.begin(), text.end(), '\n') == static_cast<long>(records.size()) + 1);
  CHECK(text.rfind("frame,time_s,phase,true_x,true_y,true_theta,est_x,est_y,est_theta,c_0,c_1,", 0) == 0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("Without features the reference MCL never commands and stays on the twin it was put on",
          "[trials][no_features]") {
  Scenario s = testing::shortened_scenario("wrong-side-head", 6.0, 1.0);
  s.training_s = 2.0;
  s.room_awareness = false;
  const BatchStats b = run_trials(s, 3, 40, 3, 2);
  CHECK_FALSE(b.room_awareness);
  CHECK(b.localization == "reference");
  CHECK(b.trials == 3);
  CHECK(b.flip == 0);
  CHECK(b.purge == 0);
  CHECK(b.none == 3);
  CHECK(b.wrong_command == 0);
  CHECK(b.false_flip == 0);
  CHECK_FALSE(b.time_to_command_s.median);
  CHECK_FALSE(b.time_to_correct_command_s.median);
  CHECK_FALSE(b.flip_time_mean_s);
  CHECK_FALSE(b.purge_time_mean_s);
  for (const TrialResult& r : b.results) {
    INFO("seed " << r.seed);
    CHECK(r.first_command == ReorientationCommand::none);
    CHECK(r.frames == std::lround(s.timeout_s * s.frame_rate));  // nothing ends a trial early
    // The field is symmetric: nothing moves the belief off the twin, so the trial fails.
    CHECK_FALSE(r.final_on_true_twin);
    CHECK(r.failed);
    CHECK_FALSE(r.correct);
    CHECK(r.final_pose_error_m > 4.0);
  }
  CHECK(b.failed == 3);
  // Every frame, training included, without a decision.
  const auto observed = testing::observe_trial(s, make_world(s, 3), 40, testing::RecordDetail::light);
  check_same(observed.result, b.results[0]);
  const long training = std::lround(s.training_s * s.frame_rate);
  REQUIRE(static_cast<long>(observed.frames.size()) == training + observed.result.frames);
  for (const FrameRecord& f : observed.frames) CHECK(f.decision.command == ReorientationCommand::none);
}

TEST_CASE("A trial without features refuses what needs the room-awareness", "[trials][no_features][scenario]") {
  Scenario s = quick("wrong-side-head");
  s.room_awareness = false;
  CHECK_NOTHROW(s.validate());
  Scenario ball = s;
  ball.team_ball = sim::TeamBallWorldParams{};
  CHECK_THROWS_AS(ball.validate(), InvalidArgument);
  CHECK_THROWS_WITH(ball.validate(), Contains("team_ball needs the room-awareness"));
  Scenario cylinder = quick("wrong-side-walk");
  cylinder.room_awareness = false;
  cylinder.calibrate_cylinder = Scenario::CylinderFit{};
  CHECK_THROWS_WITH(cylinder.validate(), Contains("calibrate_cylinder needs the room-awareness"));
  cylinder.room_awareness = true;
  CHECK_NOTHROW(cylinder.validate());
  Scenario active = s;
  active.head = HeadMotion::active;
  CHECK_THROWS_WITH(active.validate(), Contains("head: active"));
  CHECK_THROWS_AS(run_trial(active, 1, 1), InvalidArgument);
  // A scenario file says the same with `room_awareness: false`.
  const Scenario file = parse_scenario("base: wrong-side-head\nroom_awareness: false\n", "none.yaml");
  CHECK_FALSE(file.room_awareness);
  CHECK(parse_scenario("base: wrong-side-head\n", "room.yaml").room_awareness);
  CHECK_THROWS_AS(parse_scenario("room_awareness: false\nteam_ball: {}\n", "ball.yaml"), InputError);
  CHECK_THROWS_WITH(parse_scenario("room_awareness: false\nteam_ball: {}\n", "ball.yaml"),
                    Contains("ball.yaml") && Contains("team_ball"));
  CHECK_THROWS_WITH(parse_scenario("room_awareness: no_thanks\n", "bad.yaml"), Contains("room_awareness"));
}
