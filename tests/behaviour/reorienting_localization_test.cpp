// ReorientingLocalization end to end on rendered SPL images: the per-frame cycle's training and command
// rules (thesis §3.4.3, §3.7), the wrong-side start of §4.3, the localization-reset events, the extra
// evidence hook and restart_feature. The rig mirrors examples/spl_nao/main.cpp (10 Hz, sweeping head)
// so that what is tested is what the demo runs; every generator is seeded, nothing depends on timing.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/behaviour/reorienting_localization.hpp"
#include "reorient/belief/mcl/monte_carlo_localization.hpp"
#include "reorient/belief/mcl/odometry_motion_model.hpp"
#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/belief/mcl/spl_sensor_model.hpp"
#include "reorient/sim/renderer.hpp"
#include "reorient/sim/room.hpp"
#include "reorient/sim/spl_percept_simulator.hpp"
#include "reorient/vision/opencv_image.hpp"
#include "reorient/world/spl_field.hpp"

namespace {

using namespace reorient;

using Mcl = MonteCarloLocalization<double, OdometryMotionModel<double>, SplSensorModel<double>>;
using Loc = ReorientingLocalization<Mcl>;

constexpr double kRate = 10.0;  // Hz, as the demo

/// A simulated NAO standing still beside the 2012 field, its camera rendered from the true pose.
struct Rig {
  SplFieldModel<double> field{SplFieldDimensions::spl_2012()};
  sim::World world{field, sim::Room::generate(field, 1)};
  PinholeCamerad camera{PinholeCamerad::nao_v4(320, 240)};
  Pose2d truth{-1.5, -2.0, pi_v<double> / 2};  // on the sideline, facing in (the demo's pose)
  Loc loc;
  std::mt19937 mcl_rng{1}, percept_rng{2};
  long k{0};
  double time{-100};
  cv::Mat yuyv;  // the image the last frame viewed; kept alive through the cycle

  explicit Rig(ReorientingLocalizationParams<double> p = {})
      : loc(Mcl(OdometryMotionModel<double>(), SplSensorModel<double>(field), field.symmetry_group(), {}), camera, p) {
    loc.localization().initialize_around(truth, 0.05, 0.03, mcl_rng);
  }

  const SymmetryGroupd& group() const { return loc.localization().symmetry_group(); }

  LocalizationFrame<double> frame(bool trusted, SplPercepts<double>& z) {
    LocalizationFrame<double> f;
    f.head_yaw = (pi_v<double> / 2) * std::sin(2 * pi_v<double> * (static_cast<double>(k) / kRate) / 8.0);
    f.time = time;
    f.pose_trusted = trusted;
    simulate_percepts(field, truth, PerceptNoise<double>{}, percept_rng, z, f.head_yaw);
    const cv::Mat bgr = sim::render(world, truth, f.head_yaw, f.head_pitch, camera, loc.params().mount,
                                    sim::RenderParams{}, 7919u + static_cast<std::uint32_t>(k));
    yuyv = sim::to_yuyv(bgr);
    f.image = view_of(yuyv, PixelFormat::yuyv);
    return f;
  }

  void advance() {
    ++k;
    time += 1.0 / kRate;
  }

  /// One frame; `edit` may change the frame (flags) before the cycle.
  template <class Edit, class Extra>
  const LocalizationCycle<double>& step(bool trusted, Edit&& edit, Extra&& extra) {
    SplPercepts<double> z;
    LocalizationFrame<double> f = frame(trusted, z);
    edit(f);
    const LocalizationCycle<double>& c = loc.cycle(f, z, mcl_rng, extra);
    advance();
    return c;
  }
  const LocalizationCycle<double>& step(bool trusted) {
    SplPercepts<double> z;
    const LocalizationFrame<double> f = frame(trusted, z);
    const LocalizationCycle<double>& c = loc.cycle(f, z, mcl_rng);
    advance();
    return c;
  }

  void train(double seconds) {
    for (long i = 0; i < std::lround(seconds * kRate); ++i) step(true);
  }

  /// The demo's game start: fresh feature on the trained background, belief optionally on the twin.
  void start_game(bool on_twin) {
    loc.restart_feature(loc.params().room_awareness.seed + 1);
    if (!on_twin) return;
    auto twin = loc.localization().particles();
    for (auto& p : twin) p.pose = group().apply(1, p.pose);
    loc.localization().set_particles(std::move(twin));
  }

  /// The robot carried `dx` along x with its belief moved alike, the odometry not told: the estimate
  /// jumps although it stays right.
  void carry(double dx) {
    truth = Pose2d(truth.x() + dx, truth.y(), truth.heading());
    auto moved = loc.localization().particles();
    for (auto& q : moved) q.pose = Pose2d(q.pose.x() + dx, q.pose.y(), q.pose.heading());
    loc.localization().set_particles(std::move(moved));
  }

  bool estimate_on_true_side() const { return group().closest_element(truth, loc.localization().estimate().pose) == 0; }
};

bool same_pose(const Pose2d& a, const Pose2d& b) {
  return a.x() == b.x() && a.y() == b.y() && a.heading() == b.heading();
}

}  // namespace

TEST_CASE("reorienting localization - trusted frames never command and always train", "[behaviour][reorienting]") {
  Rig rig;
  // Even with the belief on the twin, a trusted frame must not consult the controller.
  for (int i = 0; i < 150; ++i) {
    if (i == 100) rig.start_game(true);
    const auto& c = rig.step(true);
    INFO("frame " << i);
    REQUIRE(c.decision.command == ReorientationCommand::none);
    REQUIRE(c.trained);
    REQUIRE(c.decision.train_background);
  }
  CHECK(rig.loc.feature().trained_fraction() > 0.0);
  CHECK_FALSE(rig.loc.controller().last_command_time().has_value());
}

TEST_CASE("reorienting localization - with the jump guard, a trusted frame trains only while the estimate follows the odometry",
          "[behaviour][reorienting]") {
  for (const bool guarded : {false, true}) {
    ReorientingLocalizationParams<double> p;
    if (guarded) p.controller.jump_guard = JumpGuardParams<double>{};  // 0.1 m, 0.1 rad, 1 s
    Rig rig(p);
    INFO("guarded " << guarded);
    // A standing robot's estimate scatters by far less than the guard's limits: every frame trains.
    for (int i = 0; i < 30; ++i) REQUIRE(rig.step(true).trained);
    // Carried 0.5 m with its belief: a jump, although the new estimate is right again.
    rig.carry(0.5);
    const auto& c = rig.step(true);
    CHECK(c.trained == !guarded);
    CHECK(c.decision.train_background == !guarded);
    CHECK(c.decision.pause == (guarded ? TrainingPause::poor_localization : TrainingPause::none));
    CHECK(c.decision.command == ReorientationCommand::none);
    // Within settle_s (1 s = 10 frames) of the jump no frame trains; from the 11th on every one does.
    for (int i = 1; i <= 9; ++i) {
      INFO("frame " << i << " after the jump");
      REQUIRE(rig.step(true).trained == !guarded);
    }
    rig.step(true);  // exactly settle_s after the jump, up to rounding of the clock
    for (int i = 11; i <= 30; ++i) {
      INFO("frame " << i << " after the jump");
      REQUIRE(rig.step(true).trained);
    }
  }
}

TEST_CASE("reorienting localization - with settle_s 0 the jump guard leaves out exactly the cycle that jumps",
          "[behaviour][reorienting]") {
  ReorientingLocalizationParams<double> p;
  p.controller.jump_guard = JumpGuardParams<double>{0.1, 0.1, 0.0};
  Rig rig(p);
  for (int i = 0; i < 10; ++i) REQUIRE(rig.step(true).trained);
  rig.carry(0.5);
  CHECK_FALSE(rig.step(true).trained);
  for (int i = 0; i < 10; ++i) REQUIRE(rig.step(true).trained);
}

TEST_CASE("reorienting localization - reinitialize is not a jump for the jump guard", "[behaviour][reorienting]") {
  ReorientingLocalizationParams<double> p;
  p.controller.jump_guard = JumpGuardParams<double>{};
  Rig rig(p);
  for (int i = 0; i < 10; ++i) REQUIRE(rig.step(true).trained);
  rig.truth = Pose2d(rig.truth.x() + 1.0, rig.truth.y(), rig.truth.heading());
  rig.loc.reinitialize({rig.truth}, 0.02, 0.01, rig.mcl_rng);
  const auto& c = rig.step(true);
  CHECK(c.trained);
  CHECK(c.decision.pause == TrainingPause::none);
}

TEST_CASE("reorienting localization - fallen or penalised frames never train and never command", "[behaviour][reorienting]") {
  Rig rig;
  rig.train(20);
  // On the twin, an autonomous robot would flip within a few seconds (see the wrong-side test); lying
  // or penalised it must neither act on the evidence nor learn from the view.
  rig.start_game(true);
  for (const bool trusted : {false, true}) {
    for (int i = 0; i < 60; ++i) {
      const bool fallen = i % 2 == 0;
      const auto& c = rig.step(
          trusted,
          [&](LocalizationFrame<double>& f) {
            f.fallen = fallen;
            f.penalised = !fallen;
          },
          [](const Pose2d&) { return std::optional<SymmetryEvidence<double>>(); });
      INFO("trusted " << trusted << " frame " << i);
      REQUIRE(c.decision.command == ReorientationCommand::none);
      REQUIRE_FALSE(c.trained);
      REQUIRE_FALSE(c.decision.train_background);
      REQUIRE(c.decision.pause == (fallen ? TrainingPause::fallen : TrainingPause::penalised));
    }
  }
  CHECK_FALSE(rig.estimate_on_true_side());
}

TEST_CASE("reorienting localization - a wrong-side start is flipped within 5 s and ends on the true side", "[behaviour][reorienting]") {
  Rig rig;
  rig.train(20);
  REQUIRE(rig.estimate_on_true_side());
  rig.start_game(true);
  REQUIRE_FALSE(rig.estimate_on_true_side());
  int flips = 0;
  std::optional<double> first_flip;
  const double start = rig.time;
  for (int i = 0; i < 50; ++i) {
    const auto& c = rig.step(false);
    if (c.decision.command == ReorientationCommand::flip) {
      ++flips;
      CHECK(c.decision.m == 1);
      if (!first_flip) first_flip = rig.time - start;
    }
  }
  REQUIRE(first_flip.has_value());
  CHECK(*first_flip <= 5.0);
  CHECK(flips == 1);
  CHECK(rig.estimate_on_true_side());
  const Pose2d est = rig.loc.localization().estimate().pose;
  CHECK((est.translation() - rig.truth.translation()).norm() < 0.3);
}

TEST_CASE("reorienting localization - a right-side start is not flipped", "[behaviour][reorienting]") {
  Rig rig;
  rig.train(20);
  rig.start_game(false);
  int trained = 0;
  for (int i = 0; i < 50; ++i) {
    const auto& c = rig.step(false);
    REQUIRE(c.decision.command != ReorientationCommand::flip);
    trained += c.trained ? 1 : 0;
  }
  CHECK(rig.estimate_on_true_side());
  // With the belief right the controller keeps training going (most frames).
  CHECK(trained > 25);
}

TEST_CASE("reorienting localization - reset_orientation marks the next cycle as a localization reset", "[behaviour][reorienting]") {
  Rig rig;
  rig.train(10);
  rig.start_game(false);
  for (int i = 0; i < 30; ++i) rig.step(false);
  rig.loc.reset_orientation(rig.mcl_rng);
  const auto& c = rig.step(false);
  CHECK(c.decision.reset_confidences);
  CHECK(c.decision.pause == TrainingPause::settling);
  CHECK_FALSE(c.decision.train_background);
  CHECK_FALSE(c.trained);
  // The next frame is still settling (settle_s = 1 s at 10 Hz) but no longer a reset event.
  const auto& d = rig.step(false);
  CHECK_FALSE(d.trained);
  CHECK(d.decision.pause == TrainingPause::settling);
}

TEST_CASE("reorienting localization - reinitialize spreads the particles over the given poses and marks a reset", "[behaviour][reorienting]") {
  Rig rig;
  rig.train(10);
  rig.start_game(false);
  for (int i = 0; i < 30; ++i) rig.step(false);
  const Pose2d a = rig.truth, b = rig.group().apply(1, rig.truth);
  rig.loc.reinitialize({a, b}, 0.1, 0.05, rig.mcl_rng);
  const auto& ps = rig.loc.localization().particles();
  REQUIRE(ps.size() == rig.loc.localization().params().particle_count);
  int near_a = 0, near_b = 0;
  for (const auto& p : ps) {
    REQUIRE(p.weight == ps.front().weight);
    if ((p.pose.translation() - a.translation()).norm() < 0.5) ++near_a;
    if ((p.pose.translation() - b.translation()).norm() < 0.5) ++near_b;
  }
  CHECK(near_a + near_b == static_cast<int>(ps.size()));
  CHECK(std::abs(near_a - near_b) <= 1);
  const auto& c = rig.step(false);
  CHECK(c.decision.reset_confidences);
  CHECK(c.decision.pause == TrainingPause::settling);
  CHECK_FALSE(c.trained);
}

TEST_CASE("reorienting localization - the extra evidence sees the cycle's estimate and is fused in its direction", "[behaviour][reorienting]") {
  Rig rig;
  rig.train(20);
  rig.start_game(false);
  for (int i = 0; i < 10; ++i) rig.step(false);
  std::optional<Pose2d> asked;
  SymmetryEvidence<double> extra(2);
  extra.available = true;
  extra.confidence = {0.02, 0.98};
  const auto& c = rig.step(
      false, [](LocalizationFrame<double>&) {},
      [&](const Pose2d& estimate) {
        asked = estimate;
        return std::optional<SymmetryEvidence<double>>(extra);
      });
  REQUIRE(asked.has_value());
  CHECK(same_pose(*asked, c.estimate.pose));
  REQUIRE(c.decision.command == ReorientationCommand::none);  // one cycle cannot meet min_cycles
  const SymmetryEvidence<double>& room = rig.loc.feature().last_evidence();
  REQUIRE(room.available);
  const SymmetryEvidence<double> alone = combine(std::vector<SymmetryEvidence<double>>{room});
  INFO("room alone c_1 = " << alone.confidence[1] << ", fused c_1 = " << c.fused.confidence[1]);
  CHECK(c.fused.confidence[1] > alone.confidence[1] + 0.05);
  CHECK(c.fused.confidence[0] < alone.confidence[0]);
}

TEST_CASE("reorienting localization - restart_feature keeps the background and drops the view history", "[behaviour][reorienting]") {
  Rig rig;
  rig.train(10);
  const BackgroundModel<double> before = rig.loc.feature().model();
  REQUIRE(rig.loc.feature().trained_fraction() > 0.0);
  REQUIRE(rig.loc.feature().last_evidence().available);
  rig.loc.restart_feature(99);
  const BackgroundModel<double>& after = rig.loc.feature().model();
  REQUIRE(after.tiles() == before.tiles());
  for (int t = 0; t < before.tiles(); ++t) {
    INFO("tile " << t);
    REQUIRE(after.count(t) == before.count(t));
    REQUIRE(after.mean(t) == before.mean(t));
  }
  CHECK_FALSE(rig.loc.feature().last_evidence().available);
  CHECK(rig.loc.feature().params().seed == 99u);
}

namespace {

/// A rig trained `seconds` with the pose trusted, every frame kept as relearn_background takes it, and
/// the background the training built.
struct KeptTraining {
  Rig rig;
  std::vector<cv::Mat> images;  // the bytes the views point into
  std::vector<TrainingView<double>> views;
  BackgroundModel<double> trained{1, 1};

  explicit KeptTraining(double seconds) {
    for (long i = 0; i < std::lround(seconds * kRate); ++i) {
      SplPercepts<double> z;
      const LocalizationFrame<double> f = rig.frame(true, z);
      const LocalizationCycle<double>& c = rig.loc.cycle(f, z, rig.mcl_rng);
      images.push_back(rig.yuyv);
      views.push_back(TrainingView<double>{*f.image, c.estimate.pose, f.head_yaw, f.head_pitch, f.obstacles});
      rig.advance();
    }
    trained = rig.loc.feature().model();
  }
};

void require_same_model(const BackgroundModel<double>& a, const BackgroundModel<double>& b) {
  REQUIRE(a.tiles() == b.tiles());
  for (int t = 0; t < a.tiles(); ++t) {
    INFO("tile " << t);
    REQUIRE(a.count(t) == b.count(t));
    REQUIRE(a.mean(t) == b.mean(t));
    REQUIRE(a.variance(t) == b.variance(t));
  }
}

}  // namespace

TEST_CASE("reorienting localization - relearn_background on the training's own cylinder gives the training's model",
          "[behaviour][reorienting]") {
  KeptTraining k(8);
  REQUIRE(k.rig.loc.feature().trained_fraction() > 0.0);
  k.rig.loc.relearn_background(k.rig.loc.params().room_awareness.cylinder, k.views);
  require_same_model(k.rig.loc.feature().model(), k.trained);
}

TEST_CASE("reorienting localization - relearn_background sees the training's views through the mount in use",
          "[behaviour][reorienting]") {
  // A calibration at the end of training changes the mount; the background learned again from the same
  // views must then project them through the new camera (the trials' --calibrate), and through the old
  // one it gives the training's model back.
  KeptTraining k(8);
  const CameraMount<double> nominal = k.rig.loc.params().mount;
  CameraMount<double> calibrated = nominal;
  calibrated.camera_pitch += 0.05;
  k.rig.loc.set_mount(calibrated);
  k.rig.loc.relearn_background(k.rig.loc.params().room_awareness.cylinder, k.views);
  const BackgroundModel<double>& moved = k.rig.loc.feature().model();
  bool differs = false;
  for (int t = 0; t < moved.tiles(); ++t)
    differs = differs || moved.count(t) != k.trained.count(t) || moved.mean(t) != k.trained.mean(t);
  CHECK(differs);
  k.rig.loc.set_mount(nominal);
  k.rig.loc.relearn_background(k.rig.loc.params().room_awareness.cylinder, k.views);
  require_same_model(k.rig.loc.feature().model(), k.trained);
}

TEST_CASE("reorienting localization - relearn_background moves to the new cylinder and leaves the belief alone",
          "[behaviour][reorienting]") {
  KeptTraining k(8);
  Rig& rig = k.rig;
  const std::vector<TrainingView<double>>& views = k.views;
  const BackgroundModel<double>& trained = k.trained;
  const std::vector<Pose2d> poses = [&] {
    std::vector<Pose2d> out;
    for (const auto& p : rig.loc.localization().particles()) out.push_back(p.pose);
    return out;
  }();
  CylinderParams<double> wider = rig.loc.params().room_awareness.cylinder;
  wider.radius = 6.5;
  wider.z_max = 2.0;
  rig.loc.relearn_background(wider, views);
  CHECK(rig.loc.feature().cylinder().params().radius == 6.5);
  CHECK(rig.loc.params().room_awareness.cylinder.z_max == 2.0);
  CHECK(rig.loc.feature().trained_fraction() > 0.0);
  bool differs = false;
  for (int t = 0; t < trained.tiles(); ++t) differs = differs || !(rig.loc.feature().model().mean(t) == trained.mean(t));
  CHECK(differs);
  const auto& now = rig.loc.localization().particles();
  REQUIRE(now.size() == poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) REQUIRE(same_pose(now[i].pose, poses[i]));
  // Training goes on on the new cylinder: restart_feature keeps it.
  rig.loc.restart_feature(5);
  CHECK(rig.loc.feature().cylinder().params().radius == 6.5);
}

TEST_CASE("reorienting localization - relearn_background refuses a bad view or cylinder and changes nothing",
          "[behaviour][reorienting]") {
  KeptTraining k(3);
  Rig& rig = k.rig;
  const std::vector<TrainingView<double>>& views = k.views;
  const CylinderParams<double> configured = rig.loc.params().room_awareness.cylinder;
  CylinderParams<double> wider = configured;
  wider.radius = 6.0;

  std::vector<TrainingView<double>> nan_yaw = views;
  nan_yaw[3].head_yaw = std::nan("");
  REQUIRE_THROWS_WITH(rig.loc.relearn_background(wider, nan_yaw), Catch::Contains("view 3") && Catch::Contains("finite"));
  std::vector<TrainingView<double>> small = views;
  small[5].image = ImageView(k.images[5].data, 80, 60, 160, PixelFormat::yuyv);
  REQUIRE_THROWS_WITH(rig.loc.relearn_background(wider, small), Catch::Contains("view 5"));
  CylinderParams<double> odd = configured;
  odd.columns = 15;  // not a multiple of the field's n = 2
  REQUIRE_THROWS_AS(rig.loc.relearn_background(odd, views), InvalidArgument);

  CHECK(rig.loc.feature().cylinder().params().radius == configured.radius);
  CHECK(rig.loc.params().room_awareness.cylinder.radius == configured.radius);
  require_same_model(rig.loc.feature().model(), k.trained);
}

TEST_CASE("reorienting localization - without the goal's identity, estimate_twin_injection keeps the twin",
          "[behaviour][reorienting]") {
  // The belief starts on the twin and the robot sees the goal ahead: ungated sensor resetting injects
  // the goal sighting's hypotheses on both twins, so weight reaches the true side without any evidence;
  // with the component every injected hypothesis lands on the estimate's twin.
  const auto twin_weight_after = [](bool component) {
    ReorientingLocalizationParams<double> p;
    if (component) p.controller.estimate_twin_injection.emplace();
    p.controller.flip_threshold = 1.0;  // no commands: what is measured is the injection alone
    p.controller.purge_threshold = 1.0;
    Rig rig(p);
    rig.truth = Pose2d(1.5, 0.0, 0.0);  // facing the +x goal from the middle of the half
    rig.loc.localization().initialize_around(rig.group().apply(1, rig.truth), 0.05, 0.03, rig.mcl_rng);
    double most = 0;
    for (int i = 0; i < 40; ++i) {
      rig.step(false);
      const Pose2d est = rig.loc.localization().estimate().pose;
      double off = 0;
      for (const auto& q : rig.loc.localization().particles())
        if (rig.group().closest_element(q.pose, est) != 0) off += q.weight;
      most = std::max(most, off);
    }
    return std::pair<double, bool>(most, rig.estimate_on_true_side());
  };
  const auto [ungated, ungated_right] = twin_weight_after(false);
  const auto [kept, kept_right] = twin_weight_after(true);
  CHECK(ungated > 0.01);
  CHECK(kept == 0.0);
  CHECK_FALSE(kept_right);  // only a command may change the twin
  (void)ungated_right;
}

TEST_CASE("reorienting localization - the goal-confidence gate needs goal regions and reports their confidences",
          "[behaviour][reorienting]") {
  ReorientingLocalizationParams<double> p;
  p.gate_injection = true;
  p.controller.injection_gate = InjectionGateKind::goal_confidences;
  const SplFieldModel<double> field{SplFieldDimensions::spl_2012()};
  const auto mcl = [&] { return Mcl(OdometryMotionModel<double>(), SplSensorModel<double>(field), field.symmetry_group(), {}); };
  CHECK_THROWS_WITH(Loc(mcl(), PinholeCamerad::nao_v4(320, 240), p), Catch::Contains("goal regions"));

  // The goals seen from the centre: ±(2 columns about 0 and π) on the default 26-column wall.
  const Cylinder<double> cylinder(p.room_awareness.cylinder);
  const std::vector<ViewRegion> goals{view_region_about(cylinder, "goal +x", 0.0, 0.3),
                                      view_region_about(cylinder, "goal -x", pi_v<double>, 0.3)};
  CHECK(goals[0].columns == 2);  // column centres at ±6.9° lie within 0.3 rad, at ±20.8° not
  CHECK(goals[0].first_column == 25);
  CHECK(goals[1].first_column == 12);
  Loc loc(mcl(), PinholeCamerad::nao_v4(320, 240), p, goals);
  REQUIRE(loc.feature().regions().size() == 2);
  CHECK(loc.feature().regions()[1].label == "goal -x");
  // Before any cycle the head suggestion is that of neutral evidence on an untrained model: train here.
  const auto look = loc.suggest_look(0.0, 0.0);
  CHECK(look.train_here);
  CHECK(std::abs(look.head_yaw) <= 2.0857);
  // Without regions the evidence gate needs none.
  p.controller.injection_gate = InjectionGateKind::evidence;
  CHECK_NOTHROW(Loc(mcl(), PinholeCamerad::nao_v4(320, 240), p));
}
