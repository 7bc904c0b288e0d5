// The teammates' ball in the trials: scenario files and --features turn it on, and in a hall that looks
// the same from both twins (the room-awareness cannot tell them apart) the ball decides.
#include <catch2/catch.hpp>

#include "reorient/error.hpp"
#include "reorient/trials/batch.hpp"
#include "reorient/trials/scenario_file.hpp"
#include "reorient/trials/world.hpp"
#include "reorient/trials/frame_record.hpp"
#include "support/trial_fixtures.hpp"

using namespace reorient;
using namespace reorient::trials;
using Catch::Contains;

TEST_CASE("Scenario files fuse the teammates' ball with its world's levels", "[trials][team_ball][scenario]") {
  CHECK_FALSE(parse_scenario("base: wrong-side-head\n", "x.yaml").team_ball);
  const Scenario on = parse_scenario("team_ball: {}\n", "x.yaml");
  REQUIRE(on.team_ball);
  CHECK(*on.team_ball == sim::TeamBallWorldParams{});
  const Scenario s = parse_scenario("team_ball: {report_period_s: 2, teammate_sigma_m: 0.4, miss: 0.2}\n", "x.yaml");
  REQUIRE(s.team_ball);
  CHECK(s.team_ball->report_period_s == 2);
  CHECK(s.team_ball->teammate_sigma_m == 0.4);
  CHECK(s.team_ball->miss == 0.2);
  CHECK(s.team_ball->range_m == sim::TeamBallWorldParams{}.range_m);
  CHECK_THROWS_WITH(parse_scenario("team_ball: {miss: 1.5}\n", "x.yaml"), Contains("team_ball") && Contains("miss"));
  CHECK_THROWS_WITH(parse_scenario("team_ball: {period: 1}\n", "x.yaml"), Contains("period"));
}

TEST_CASE("The teammates' ball moves the fused evidence towards the true twin", "[trials][team_ball]") {
  // Untrained at the wrong-side start, the room-awareness has little to say for a while; with the ball
  // fused, the fused confidence of the true twin is higher on average over the frames before the first
  // command, and the run is the same for the same seed.
  Scenario s = testing::shortened_scenario("wrong-side-head", 30.0, 1.0);
  s.training_s = 0;
  const TrialWorld world = make_world(s, 3u);
  const auto mean_true_confidence = [&](const Scenario& sc, std::uint64_t seed) {
    const testing::ObservedTrial o = testing::observe_trial(sc, world, seed, testing::RecordDetail::light);
    double sum = 0;
    int n = 0;
    for (const FrameRecord& r : o.frames) {
      if (r.phase != TrialPhase::trial || r.confidence.empty()) continue;
      if (r.decision.command != ReorientationCommand::none) break;
      sum += r.confidence.at(static_cast<std::size_t>(world.group.closest_element(r.truth, r.estimate)));
      ++n;
    }
    REQUIRE(n > 20);
    return sum / n;
  };
  Scenario with = s;
  with.team_ball = sim::TeamBallWorldParams{};
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    INFO("seed " << seed);
    const double a = mean_true_confidence(s, seed), b = mean_true_confidence(with, seed);
    CHECK(b > a);
    CHECK(mean_true_confidence(with, seed) == b);
  }
  CHECK(run_trials(with, 2, 11, 3u, 1).team_ball);
  CHECK_FALSE(run_trials(s, 2, 11, 3u, 1).team_ball);
}
