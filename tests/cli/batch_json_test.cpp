// The parts of a sharded batch merged back: for any batch and any number of parts, `reorient merge` of
// the parts' JSON (printed and read back as text) gives exactly the JSON of the whole batch; what a
// batch's JSON says about the robot's features and localization.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/batch_json.hpp"
#include "reorient/error.hpp"

namespace {

using reorient::trials::BatchStats;
using reorient::trials::Shard;
using reorient::trials::TrialResult;

TrialResult random_trial(std::uint64_t seed) {
  TrialResult r;
  r.seed = seed;
  r.first_command = *rc::gen::element(reorient::ReorientationCommand::none, reorient::ReorientationCommand::flip,
                                      reorient::ReorientationCommand::purge);
  if (r.first_command != reorient::ReorientationCommand::none)
    r.time_to_command_s = *rc::gen::map(rc::gen::inRange(0, 1000000), [](int v) { return v * 3.7e-5; });
  r.correct = *rc::gen::arbitrary<bool>();
  r.failed = *rc::gen::arbitrary<bool>();
  r.wrong_command = *rc::gen::arbitrary<bool>();
  r.false_flip = *rc::gen::arbitrary<bool>();
  r.later_wrong_command = *rc::gen::arbitrary<bool>();
  if (*rc::gen::arbitrary<bool>())
    r.calibration_error = reorient::calibration::MountOffsets{0.001 * *rc::gen::inRange(-50, 50), 1e-4 / 3,
                                                              -0.002, 0.0101 * *rc::gen::inRange(-5, 5)};
  else r.calibration_failed = *rc::gen::arbitrary<bool>();
  if (*rc::gen::arbitrary<bool>()) {
    TrialResult::CylinderFit fit;
    fit.cylinder.radius = 2.5 + 0.1 * *rc::gen::inRange(0, 90);
    fit.cylinder.z_min = 0.1 + 0.01 * *rc::gen::inRange(0, 100);
    fit.cylinder.z_max = fit.cylinder.z_min + 0.8 + 0.01 * *rc::gen::inRange(0, 70);
    fit.cylinder.wall_offset = Eigen::Vector2d(0.625 * *rc::gen::inRange(-2, 3), 1.0 / *rc::gen::inRange(1, 9));
    fit.spread_before = 1.0 / 7;
    fit.spread_after = 1.0 / *rc::gen::inRange(2, 30);
    r.cylinder_fit = fit;
  }
  r.final_pose_error_m = *rc::gen::inRange(0, 100000) / 3e4;
  r.room = "generated " + std::to_string(*rc::gen::inRange(0, 6));
  return r;
}

/// A batch's `trials` results, the i-th of seed `seed` + i.
std::vector<TrialResult> random_trials(int trials, std::uint64_t seed) {
  std::vector<TrialResult> all;
  for (int i = 0; i < trials; ++i) all.push_back(random_trial(seed + static_cast<std::uint64_t>(i)));
  return all;
}

/// What the robot fused and which localization it ran, as a batch's header holds them.
struct Robot {
  bool room_awareness{true};
  bool team_ball{false};
  std::string localization{"reference"};
};

/// One of the robots `reorient trials` runs: the room-awareness with or without the ball, the reference
/// MCL alone, or a peer (without features).
Robot random_robot() {
  switch (*rc::gen::inRange(0, 4)) {
    case 0: return Robot{true, false, "reference"};
    case 1: return Robot{true, true, "reference"};
    case 2: return Robot{false, false, "reference"};
    default: return Robot{false, false, "mrpt"};
  }
}

BatchStats header(int trials, std::uint64_t seed, Shard shard, const Robot& robot = {}) {
  BatchStats h;
  h.scenario = "wrong-side-walk";
  h.seed = seed;
  h.batch_trials = trials;
  h.shard = shard;
  h.room_awareness = robot.room_awareness;
  h.team_ball = robot.team_ball;
  h.localization = robot.localization;
  return h;
}

/// The parts' JSON as `reorient trials --shard K/N --json` would print them.
std::vector<nlohmann::json> parts_of(const std::vector<TrialResult>& all, std::uint64_t seed, int n,
                                     const Robot& robot = {}) {
  std::vector<nlohmann::json> parts;
  for (int k = 0; k < n; ++k) {
    std::vector<TrialResult> mine;
    for (const TrialResult& r : all)
      if (Shard{k, n}.holds(static_cast<int>(r.seed - seed))) mine.push_back(r);
    if (mine.empty()) continue;
    const BatchStats part =
        reorient::trials::tally(header(static_cast<int>(all.size()), seed, Shard{k, n}, robot), mine);
    parts.push_back(nlohmann::json::parse(reorient::cli::batch_json(part, true).dump()));
  }
  return parts;
}

}  // namespace

TEST_CASE("merging the parts of any sharding gives the whole batch's JSON exactly", "[cli][merge][property]") {
  rc::prop("merge(parts) == whole", [] {
    const int trials = *rc::gen::inRange(1, 40);
    const std::uint64_t seed = *rc::gen::inRange<std::uint64_t>(0, 1000000);
    const std::vector<TrialResult> all = random_trials(trials, seed);
    const int n = *rc::gen::inRange(1, trials + 1);
    const Robot robot = random_robot();
    std::vector<nlohmann::json> parts = parts_of(all, seed, n, robot);
    RC_ASSERT(static_cast<int>(parts.size()) == n);
    // In any order of the files.
    std::reverse(parts.begin(), parts.end());
    const std::vector<std::string> names(parts.size(), "part.json");
    const nlohmann::json merged = reorient::cli::batch_json(reorient::cli::merge_parts(parts, names));
    const nlohmann::json whole =
        reorient::cli::batch_json(reorient::trials::tally(header(trials, seed, Shard{}, robot), all));
    RC_ASSERT(merged == whole);
    RC_ASSERT(!merged.contains("shard"));
    // The comparison covers the statistics of the commands' times and what the robot ran.
    for (const char* key : {"time_to_correct_command_s", "flip_time_mean_s", "purge_time_mean_s", "features",
                            "localization"})
      RC_ASSERT(merged.contains(key));
    RC_ASSERT(merged.at("localization") == robot.localization);
  });
}

TEST_CASE("a part's trials read back as they were written, the fitted cylinder whole", "[cli][merge][property]") {
  rc::prop("trial_results survive a merge of one part", [] {
    const int trials = *rc::gen::inRange(1, 20);
    const std::uint64_t seed = *rc::gen::inRange<std::uint64_t>(0, 1000000);
    const std::vector<TrialResult> all = random_trials(trials, seed);
    const std::vector<nlohmann::json> parts = parts_of(all, seed, 1, random_robot());
    const reorient::trials::BatchStats merged = reorient::cli::merge_parts(parts, {"part.json"});
    RC_ASSERT(static_cast<int>(merged.results.size()) == trials);
    for (int i = 0; i < trials; ++i) {
      const auto& a = all[static_cast<std::size_t>(i)].cylinder_fit;
      const auto& b = merged.results[static_cast<std::size_t>(i)].cylinder_fit;
      RC_ASSERT(a.has_value() == b.has_value());
      if (!a) continue;
      RC_ASSERT(a->cylinder.radius == b->cylinder.radius);
      RC_ASSERT(a->cylinder.z_min == b->cylinder.z_min);
      RC_ASSERT(a->cylinder.z_max == b->cylinder.z_max);
      RC_ASSERT(a->cylinder.wall_offset == b->cylinder.wall_offset);
    }
  });
}

TEST_CASE("merge refuses parts that do not make up one batch", "[cli][merge]") {
  std::vector<TrialResult> all;
  for (int i = 0; i < 6; ++i) {
    TrialResult r;
    r.seed = 10 + static_cast<std::uint64_t>(i);
    r.room = "generated 1";
    all.push_back(r);
  }
  const std::vector<nlohmann::json> parts = parts_of(all, 10, 3);
  const auto merge = [](const std::vector<nlohmann::json>& p) {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < p.size(); ++i) names.push_back("part" + std::to_string(i) + ".json");
    return reorient::cli::merge_parts(p, names);
  };
  CHECK(merge(parts).trials == 6);
  CHECK_THROWS_WITH(merge({parts[0], parts[1]}), Catch::Contains("parts missing: 2/3"));
  CHECK_THROWS_WITH(merge({parts[0], parts[1], parts[1]}), Catch::Contains("part2.json") && Catch::Contains("given twice"));
  nlohmann::json other = parts[2];
  other["scenario"] = "kidnap-twin";
  CHECK_THROWS_WITH(merge({parts[0], parts[1], other}), Catch::Contains("part2.json") && Catch::Contains("another batch"));
  nlohmann::json broken = parts[1];
  broken["trial_results"][0].erase("final_pose_error_m");
  CHECK_THROWS_WITH(merge({parts[0], broken, parts[2]}),
                    Catch::Contains("part1.json: trial_results[0]: missing 'final_pose_error_m'"));
  nlohmann::json short_part = parts[0];
  short_part["trial_results"].erase(0);
  CHECK_THROWS_WITH(merge({short_part, parts[1], parts[2]}), Catch::Contains("1 trials, but part 0/3 of 6 holds 2"));
  CHECK_THROWS_AS(merge({}), reorient::InputError);
}

TEST_CASE("A batch's JSON lists the features fused and names the localization", "[cli][batch_json]") {
  TrialResult flip, purge, none;
  flip.seed = 0;
  flip.first_command = reorient::ReorientationCommand::flip;
  flip.time_to_command_s = 2.0;
  purge.seed = 1;
  purge.first_command = reorient::ReorientationCommand::purge;
  purge.time_to_command_s = 5.0;
  purge.wrong_command = true;
  none.seed = 2;
  const auto json_of = [&](const Robot& robot, const std::vector<TrialResult>& results) {
    return reorient::cli::batch_json(reorient::trials::tally(header(3, 0, Shard{}, robot), results));
  };
  const nlohmann::json room = json_of(Robot{true, false, "reference"}, {flip, purge, none});
  CHECK(room.at("features") == nlohmann::json::array({"room"}));
  CHECK(room.at("localization") == "reference");
  CHECK(room.at("flip_time_mean_s") == 2.0);
  CHECK(room.at("purge_time_mean_s") == 5.0);
  // Only the flip was right.
  CHECK(room.at("time_to_correct_command_s").at("median") == 2.0);
  CHECK(room.at("time_to_correct_command_s").at("max") == 2.0);
  CHECK(room.at("time_to_command_s").at("max") == 5.0);
  CHECK(json_of(Robot{true, true, "reference"}, {none}).at("features") == nlohmann::json::array({"room", "ball"}));
  const nlohmann::json bare = json_of(Robot{false, false, "reference"}, {none});
  CHECK(bare.at("features") == nlohmann::json::array());
  CHECK(bare.at("flip_time_mean_s").is_null());
  CHECK(bare.at("purge_time_mean_s").is_null());
  CHECK(bare.at("time_to_correct_command_s").at("median").is_null());
  CHECK(json_of(Robot{false, false, "mrpt"}, {none}).at("localization") == "mrpt");
}

TEST_CASE("merge refuses parts of batches run by different robots", "[cli][merge]") {
  std::vector<TrialResult> all(4);
  for (std::size_t i = 0; i < all.size(); ++i) {
    all[i].seed = 10 + i;
    all[i].room = "generated 1";
  }
  const std::vector<nlohmann::json> peer = parts_of(all, 10, 2, Robot{false, false, "mrpt"});
  const std::vector<nlohmann::json> bare = parts_of(all, 10, 2, Robot{false, false, "reference"});
  const std::vector<nlohmann::json> room = parts_of(all, 10, 2);
  const std::vector<std::string> names{"part0.json", "part1.json"};
  CHECK(reorient::cli::merge_parts({peer[0], peer[1]}, names).localization == "mrpt");
  CHECK_FALSE(reorient::cli::merge_parts({bare[0], bare[1]}, names).room_awareness);
  CHECK_THROWS_WITH(reorient::cli::merge_parts({peer[0], bare[1]}, names),
                    Catch::Contains("part1.json") && Catch::Contains("another batch"));
  CHECK_THROWS_WITH(reorient::cli::merge_parts({room[0], bare[1]}, names), Catch::Contains("another batch"));
  std::vector<nlohmann::json> broken = bare;
  for (nlohmann::json& part : broken) part["features"] = "room";
  CHECK_THROWS_WITH(reorient::cli::merge_parts(broken, names),
                    Catch::Contains("part0.json") && Catch::Contains("features") &&
                        Catch::Contains("must be an array"));
}
