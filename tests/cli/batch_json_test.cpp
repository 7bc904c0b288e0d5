// The parts of a sharded batch merged back: for any batch and any number of parts, `reorient merge` of
// the parts' JSON (printed and read back as text) gives exactly the JSON of the whole batch.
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
    fit.spread_before = 1.0 / 7;
    fit.spread_after = 1.0 / *rc::gen::inRange(2, 30);
    r.cylinder_fit = fit;
  }
  r.final_pose_error_m = *rc::gen::inRange(0, 100000) / 3e4;
  r.room = "generated " + std::to_string(*rc::gen::inRange(0, 6));
  return r;
}

BatchStats header(int trials, std::uint64_t seed, Shard shard) {
  BatchStats h;
  h.scenario = "wrong-side-walk";
  h.seed = seed;
  h.batch_trials = trials;
  h.shard = shard;
  return h;
}

/// The parts' JSON as `reorient trials --shard K/N --json` would print them.
std::vector<nlohmann::json> parts_of(const std::vector<TrialResult>& all, std::uint64_t seed, int n) {
  std::vector<nlohmann::json> parts;
  for (int k = 0; k < n; ++k) {
    std::vector<TrialResult> mine;
    for (const TrialResult& r : all)
      if (Shard{k, n}.holds(static_cast<int>(r.seed - seed))) mine.push_back(r);
    if (mine.empty()) continue;
    const BatchStats part = reorient::trials::tally(header(static_cast<int>(all.size()), seed, Shard{k, n}), mine);
    parts.push_back(nlohmann::json::parse(reorient::cli::batch_json(part, true).dump()));
  }
  return parts;
}

}  // namespace

TEST_CASE("merging the parts of any sharding gives the whole batch's JSON exactly", "[cli][merge][property]") {
  rc::prop("merge(parts) == whole", [] {
    const int trials = *rc::gen::inRange(1, 40);
    const std::uint64_t seed = *rc::gen::inRange<std::uint64_t>(0, 1000000);
    std::vector<TrialResult> all;
    for (int i = 0; i < trials; ++i) all.push_back(random_trial(seed + static_cast<std::uint64_t>(i)));
    const int n = *rc::gen::inRange(1, trials + 1);
    std::vector<nlohmann::json> parts = parts_of(all, seed, n);
    RC_ASSERT(static_cast<int>(parts.size()) == n);
    // In any order of the files.
    std::reverse(parts.begin(), parts.end());
    const std::vector<std::string> names(parts.size(), "part.json");
    const nlohmann::json merged = reorient::cli::batch_json(reorient::cli::merge_parts(parts, names));
    const nlohmann::json whole = reorient::cli::batch_json(reorient::trials::tally(header(trials, seed, Shard{}), all));
    RC_ASSERT(merged == whole);
    RC_ASSERT(!merged.contains("shard"));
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
