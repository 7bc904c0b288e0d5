// Peer localizations in the trials (peer_localization.hpp): a peer gets the calls the reference MCL would
// get — the start of training, the belief moved onto a twin, an orientation reset, a re-entry on both
// sideline poses, one step per frame — never commands, and names the batch's localization. A fake peer
// that dead-reckons a single pose records what it was told.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "reorient/error.hpp"
#include "reorient/trials/batch.hpp"
#include "reorient/trials/peer_localization.hpp"
#include "reorient/trials/scenario.hpp"
#include "reorient/trials/trial.hpp"
#include "support/trial_fixtures.hpp"

using namespace reorient;
using namespace reorient::trials;
using Catch::Contains;

namespace {

/// Poses on which each map_particles function is tried, to compare it with the twin map.
const std::vector<Pose2d> kProbes{Pose2d(-1.5, -2.0, 1.5707963267948966), Pose2d(0.3, 0.2, 0.4),
                                  Pose2d(2.7, -1.1, -2.9), Pose2d(0.0, 0.0, 0.0)};

/// Everything a fake peer was told, in order of the frames (step counts) it was told it at.
struct PeerLog {
  struct Init {
    std::vector<Pose2d> poses;
    double sigma_xy{0}, sigma_theta{0};
    long at_step{0};
  };
  struct Map {
    std::vector<Pose2d> probes;  ///< f(kProbes[i])
    Pose2d before, after;        ///< the peer's pose before and after f
    long at_step{0};
  };
  int made{0};
  std::vector<std::uint32_t> seeds;
  double field_half_length{0};
  std::vector<Init> inits;
  std::vector<Map> maps;
  std::vector<long> resets;
  long steps{0};
  long steps_without_percepts{0};
};

/// One pose, moved by the odometry only: what it holds is what it was told.
class FakePeer : public PeerLocalization {
 public:
  explicit FakePeer(std::shared_ptr<PeerLog> log) : log_(std::move(log)) {}

  void initialize_around(const std::vector<Pose2d>& poses, double sigma_xy, double sigma_theta) override {
    log_->inits.push_back(PeerLog::Init{poses, sigma_xy, sigma_theta, log_->steps});
    pose_ = poses.front();
  }
  void map_particles(const std::function<Pose2d(const Pose2d&)>& f) override {
    PeerLog::Map m;
    for (const Pose2d& p : kProbes) m.probes.push_back(f(p));
    m.before = pose_;
    pose_ = f(pose_);
    m.after = pose_;
    m.at_step = log_->steps;
    log_->maps.push_back(m);
  }
  void reset_orientation() override { log_->resets.push_back(log_->steps); }
  void step(const Pose2d& odometry, const SplPercepts<double>& percepts) override {
    ++log_->steps;
    if (percepts.goal_posts.empty() && percepts.line_points.empty() && percepts.intersections.empty() &&
        !percepts.center_circle && percepts.penalty_marks.empty())
      ++log_->steps_without_percepts;
    pose_ = pose_ * odometry;
  }
  Pose2d estimate() const override { return pose_; }

 private:
  std::shared_ptr<PeerLog> log_;
  Pose2d pose_;
};

Peer fake_peer(const std::shared_ptr<PeerLog>& log) {
  return Peer{"fake", [log](const SplFieldModel<double>& field, std::uint32_t seed) {
                ++log->made;
                log->seeds.push_back(seed);
                log->field_half_length = field.half_length();
                return std::make_unique<FakePeer>(log);
              }};
}

/// `name`, shortened, run by the fake peer without features.
Scenario with_peer(const std::string& name, const std::shared_ptr<PeerLog>& log, double timeout_s = 6.0) {
  Scenario s = testing::shortened_scenario(name, timeout_s, 1.0);
  s.training_s = 2.0;
  s.room_awareness = false;
  s.peer = fake_peer(log);
  return s;
}

long training_frames(const Scenario& s) { return std::lround(s.training_s * s.frame_rate); }

bool same_pose(const Pose2d& a, const Pose2d& b) {
  return (a.translation() - b.translation()).norm() < 1e-12 && std::abs(angle_diff(a.heading(), b.heading())) < 1e-12;
}

}  // namespace

TEST_CASE("A wrong-side start moves the peer's belief onto the twin once, at the start of the trial",
          "[trials][peer]") {
  const auto log = std::make_shared<PeerLog>();
  const Scenario s = with_peer("wrong-side-head", log);
  const TrialWorld world = make_world(s, 3);
  const auto [r, frames] = testing::observe_trial(s, world, 7, testing::RecordDetail::light);

  CHECK(log->made == 1);
  CHECK(log->field_half_length == world.world.field.half_length());
  // Training starts at the truth (the robot stands at the scenario's start in the ideal world).
  REQUIRE(log->inits.size() == 1);
  REQUIRE(log->inits[0].poses.size() == 1);
  CHECK(same_pose(log->inits[0].poses[0], s.start));
  CHECK(log->inits[0].sigma_xy == 0.05);
  CHECK(log->inits[0].sigma_theta == 0.03);
  CHECK(log->inits[0].at_step == 0);

  // The twin map is the field's half turn about the centre, applied once when the trial phase starts.
  REQUIRE(log->maps.size() == 1);
  const PeerLog::Map& m = log->maps[0];
  CHECK(m.at_step == training_frames(s));
  const SymmetryGroupd c2(2, Eigen::Vector2d::Zero());
  for (std::size_t i = 0; i < kProbes.size(); ++i) {
    INFO("probe " << i);
    CHECK(same_pose(m.probes[i], c2.apply(1, kProbes[i])));
    CHECK(same_pose(m.probes[i], world.group.apply(1, kProbes[i])));
  }
  CHECK(same_pose(m.before, s.start));
  CHECK(same_pose(m.after, c2.apply(1, s.start)));
  CHECK(log->resets.empty());
  CHECK(r.start_twin == 1);

  // One step per frame of both phases; no command, and the twin belief stays where the fake keeps it.
  CHECK(r.frames == std::lround(s.timeout_s * s.frame_rate));
  CHECK(log->steps == training_frames(s) + r.frames);
  CHECK(static_cast<long>(frames.size()) == log->steps);
  CHECK(r.first_command == ReorientationCommand::none);
  CHECK_FALSE(r.time_to_command_s);
  CHECK_FALSE(r.final_on_true_twin);
  CHECK(r.failed);
  CHECK_FALSE(r.correct);
  CHECK_FALSE(r.wrong_command);
  CHECK(r.final_pose_error_m == Approx(2 * s.start.translation().norm()));
  for (const FrameRecord& f : frames) {
    INFO("frame " << f.frame);
    CHECK(f.decision.command == ReorientationCommand::none);
    if (f.phase == TrialPhase::trial) CHECK(same_pose(f.estimate, c2.apply(1, s.start)));
  }
}

TEST_CASE("A fall resets the peer's orientation once, and the peer steps through the fall without percepts",
          "[trials][peer]") {
  const auto log = std::make_shared<PeerLog>();
  const Scenario s = with_peer("fall-centre", log);
  const TrialResult r = run_trial(s, 7, 3);
  REQUIRE(log->resets.size() == 1);
  CHECK(log->resets[0] == training_frames(s));
  CHECK(log->maps.empty());
  CHECK(log->inits.size() == 1);
  CHECK(log->steps == training_frames(s) + r.frames);
  CHECK(log->steps_without_percepts >= std::lround(s.fall_s * s.frame_rate));
  CHECK(r.first_command == ReorientationCommand::none);
}

TEST_CASE("A penalised robot's peer restarts on the two sideline poses, each the other's twin", "[trials][peer]") {
  const auto log = std::make_shared<PeerLog>();
  const Scenario s = with_peer("penalised", log, 8.0);  // past the end of the penalty (5 s)
  const TrialWorld world = make_world(s, 3);
  const TrialResult r = run_trial(s, world, 7);
  REQUIRE(log->inits.size() == 2);
  const PeerLog::Init& reentry = log->inits[1];
  REQUIRE(reentry.poses.size() == 2);
  CHECK(same_pose(reentry.poses[1], world.group.apply(1, reentry.poses[0])));
  CHECK(same_pose(reentry.poses[0], world.group.apply(1, reentry.poses[1])));
  CHECK(reentry.sigma_xy == 0.1);
  CHECK(reentry.sigma_theta == 0.05);
  CHECK(reentry.at_step == training_frames(s) + std::lround(s.penalty_s * s.frame_rate));
  CHECK(log->maps.empty());
  CHECK(log->resets.empty());
  CHECK(log->steps == training_frames(s) + r.frames);
  CHECK(r.first_command == ReorientationCommand::none);
}

TEST_CASE("A batch run by a peer never commands and names the peer as its localization", "[trials][peer][batch]") {
  const auto log = std::make_shared<PeerLog>();
  const Scenario s = with_peer("wrong-side-head", log, 3.0);
  const BatchStats b = run_trials(s, 3, 20, 3, 1);
  CHECK(b.localization == "fake");
  CHECK_FALSE(b.room_awareness);
  CHECK(b.trials == 3);
  CHECK(b.none == 3);
  CHECK(b.flip == 0);
  CHECK(b.purge == 0);
  CHECK_FALSE(b.time_to_command_s.median);
  CHECK_FALSE(b.flip_time_mean_s);
  CHECK_FALSE(b.purge_time_mean_s);
  // One peer per trial, each seeded from its trial's seed: the same trial again gets the same seed.
  REQUIRE(log->made == 3);
  CHECK(log->seeds[0] != log->seeds[1]);
  CHECK(log->seeds[1] != log->seeds[2]);
  run_trial(s, 21, 3);
  REQUIRE(log->seeds.size() == 4);
  CHECK(log->seeds[3] == log->seeds[1]);
  // The reference MCL alone names itself so.
  Scenario reference = s;
  reference.peer.reset();
  CHECK(run_trials(reference, 1, 20, 3, 1).localization == "reference");
}

TEST_CASE("A peer needs the SPL field and no features, and a way to make it", "[trials][peer][scenario]") {
  const auto log = std::make_shared<PeerLog>();
  Scenario s = with_peer("wrong-side-head", log);
  CHECK_NOTHROW(s.validate());
  Scenario with_features = s;
  with_features.room_awareness = true;
  CHECK_THROWS_AS(with_features.validate(), InvalidArgument);
  CHECK_THROWS_WITH(with_features.validate(), Contains("'fake'") && Contains("room_awareness must be false"));
  Scenario arena = testing::shortened_scenario("hexagon-wrong-twin", 6.0, 1.0);
  arena.room_awareness = false;
  arena.peer = s.peer;
  CHECK_THROWS_WITH(arena.validate(), Contains("SPL field only") && Contains("hexagon_arena"));
  Scenario unmade = s;
  unmade.peer->make = nullptr;
  CHECK_THROWS_WITH(unmade.validate(), Contains("cannot be made"));
  CHECK_THROWS_AS(run_trial(with_features, 1, 3), InvalidArgument);
  CHECK(log->made == 0);  // refused before any trial ran
}
