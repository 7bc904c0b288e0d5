// The SPL/NAO demo: a simulated NAO beside the 2012 SPL field, in a photographed hall, trains its
// room-awareness for 30 s with a known pose, then its self-localization is put on the twin pose (the
// wrong-side start of thesis §4.3). Room-awareness and the teammates' ball vote, the controller flips,
// and the demo writes what happened as PNG plots and prints the commands. The world is `realistic`
// (sim/conditions.hpp): the camera sits where calibration errors put it, not where the configuration
// says, it has automatic exposure, white balance, noise and a real lens, and people walk around.
//
//   reorient_spl_nao [--config FILE] [--out DIR] [--seed S] [--room-image FILE|none] [--room-seed R]
//                    [--conditions ideal|realistic|harsh] [--no-ball]
//
// The robot side is spl_nao_localization.hpp; everything below it in this file stands in for the
// robot's body, camera, perception and teammates.
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/config/robot_config.hpp"
#include "reorient/data_path.hpp"
#include "reorient/error.hpp"
#include "reorient/plots/frame.hpp"
#include "reorient/plots/output.hpp"
#include "reorient/plots/plots.hpp"
#include "reorient/enum_names.hpp"
#include "reorient/sim/camera_response.hpp"
#include "reorient/sim/conditions.hpp"
#include "reorient/sim/field_robots.hpp"
#include "reorient/sim/panorama.hpp"
#include "reorient/sim/people.hpp"
#include "reorient/sim/renderer.hpp"
#include "reorient/sim/room.hpp"
#include "reorient/sim/spl_percept_simulator.hpp"
#include "reorient/sim/team_ball_world.hpp"
#include "reorient/sim/true_camera.hpp"
#include "reorient/vision/opencv_image.hpp"
#include "spl_nao_localization.hpp"

namespace {

using namespace reorient;

struct Options {
  std::string config;  ///< empty: the bundled spl_nao/config/ours.yaml
  std::string out{"build/spl_nao_demo"};
  std::uint32_t seed{1};
  std::uint32_t room_seed{1};
  std::string room_image;  ///< empty: the bundled rooms/st_fagans_interior.png; "none": a generated hall
  std::string conditions{"realistic"};
  bool no_ball{false};
};

constexpr double kRate = 10.0;      // Hz
constexpr double kTraining = 30.0;  // s with the pose known (§4.3's training phase)
constexpr double kTrial = 20.0;     // s after the wrong-side start

int run(const Options& opt) {
  const RobotConfig config =
      load_robot_config(opt.config.empty() ? data_path("spl_nao/config/ours.yaml").string() : opt.config);
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  const auto conditions = enum_from_string<sim::Conditions>(opt.conditions);
  if (!conditions)
    throw InvalidArgument("--conditions must be one of " + enum_name_list<sim::Conditions>() + ", got '" +
                          opt.conditions + "'");
  const sim::ConditionLevels levels = sim::ConditionLevels::of(*conditions);
  const bool ideal = *conditions == sim::Conditions::ideal;
  sim::Room room = sim::Room::generate(field, opt.room_seed);
  if (opt.room_image != "none") {
    const std::string path = opt.room_image.empty() ? data_path("rooms/st_fagans_interior.png").string() : opt.room_image;
    room = sim::Room::photographed(room, std::make_shared<const sim::Panorama>(sim::Panorama::load(path)), 0.0);
  }
  sim::World world(field, room);
  // What the simulated world does that the robot is not told (sim/conditions.hpp).
  const sim::CameraOffsets offsets = sim::draw_camera_offsets(levels, opt.seed + 3);
  std::optional<sim::CameraResponse> response;
  if (levels.camera) response.emplace(*levels.camera, opt.seed + 4);
  std::optional<sim::Crowd> crowd;
  if (levels.crowd)
    crowd.emplace(room, Eigen::Vector2d(field.half_length(), field.half_width()), Eigen::Vector2d::Zero(),
                  *levels.crowd, opt.seed + 5);
  std::mt19937 world_rng(opt.seed + 6);
  const PinholeCamerad camera = PinholeCamerad::nao_v4(320, 240);
  const SymmetryGroupd group = field.symmetry_group();
  spl_nao::SplNaoLocalization robot(field, camera, config, /*goal_identity_known=*/false);

  std::mt19937 mcl_rng(opt.seed), percept_rng(opt.seed + 1);
  const Pose2d truth(-1.5, -2.0, pi_v<double> / 2);  // beside the field on the sideline, facing in
  std::optional<sim::FieldRobots> others;
  if (levels.field_robots)
    others.emplace(Eigen::Vector2d(field.half_length(), field.half_width()), Eigen::Vector2d::Zero(),
                   *levels.field_robots, opt.seed + 7, truth.translation());
  robot.core().localization().initialize_around(truth, 0.05, 0.03, mcl_rng);
  // The teammates' ball (sim/team_ball_world.hpp): on the field where the seed puts it, seen in view,
  // reported by one teammate once a second.
  sim::TeamBallWorld ball({}, Eigen::Vector2d(field.half_length(), field.half_width()), Eigen::Vector2d::Zero(),
                          opt.seed + 2);
  const double half_fov = std::atan(0.5 * camera.width() / camera.fx());
  const PerceptNoise<double> noise{};

  plots::prepare_output_dir(opt.out, "reorient_spl_nao");
  std::vector<plots::Frame> history;
  const long training = std::lround(kTraining * kRate), total = training + std::lround(kTrial * kRate);
  std::optional<double> first_flip;
  for (long k = 0; k < total; ++k) {
    const double t = static_cast<double>(k - training) / kRate;  // 0 = the wrong-side start
    if (k == training) {
      // Game start: a fresh feature keeps the trained background; the belief lands on the twin.
      robot.core().restart_feature(config.room_awareness.seed + 1);
      auto twin = robot.core().localization().particles();
      for (auto& p : twin) p.pose = group.apply(1, p.pose);
      robot.core().localization().set_particles(std::move(twin));
      std::cout << "t = 0.0 s: localization put on the twin pose\n";
    }
    spl_nao::NaoFrame f;
    f.head_yaw = (pi_v<double> / 2) * std::sin(2 * pi_v<double> * (static_cast<double>(k) / kRate) / 8.0);
    f.time = t;
    f.pose_trusted = k < training;
    simulate_percepts(field, truth, noise, percept_rng, f.percepts, f.head_yaw);
    const CameraMount<double> mount = robot.core().params().mount;
    cv::Mat bgr;
    sim::RenderParams rp;
    if (ideal) {
      rp.gain = 1.0 + 0.04 * std::sin(0.7 * static_cast<double>(k));
      bgr = sim::render(world, truth, f.head_yaw, f.head_pitch, camera, mount, rp,
                        opt.seed * 7919u + static_cast<std::uint32_t>(k));
    } else {
      // The camera where it really is; the percepts of a calibrated vision module that still deviates.
      const CameraExtrinsicsd seen = sim::true_extrinsics(mount, offsets, {}, f.head_yaw, f.head_pitch);
      const sim::TorsoSway residual = sim::vision_residual(levels, false, world_rng);
      sim::reproject(f.percepts, sim::true_extrinsics(mount, {}, residual, f.head_yaw, f.head_pitch),
                     head_extrinsics(mount, f.head_yaw, f.head_pitch));
      rp.noise_sigma = 0;
      world.robots = others->robots();
      bgr = sim::render(world, truth, camera, seen, rp, opt.seed * 7919u + static_cast<std::uint32_t>(k),
                        crowd->people());
      sim::FrameLight light;
      light.exposure = levels.drift_exposure(t, 0.0);
      const double speed = (pi_v<double> / 2) * (2 * pi_v<double> / 8.0) *
                           std::abs(std::cos(2 * pi_v<double> * (static_cast<double>(k) / kRate) / 8.0));
      response->apply(bgr, light, speed, 1.0 / kRate);
      f.obstacles = sim::detected_obstacles(crowd->people(), truth, levels.obstacle_range_m);
      sim::detect_obstacles(world.robots, truth, levels.obstacle_range_m, f.obstacles);
      crowd->step(1.0 / kRate);
      others->step(1.0 / kRate, truth.translation());
    }
    const cv::Mat yuyv = sim::to_yuyv(bgr);
    f.image = view_of(yuyv, PixelFormat::yuyv);
    if (!opt.no_ball) {
      f.own_ball = ball.seen_by(truth, f.head_yaw, half_fov);
      f.teammate_balls = ball.teammates(static_cast<double>(k) / kRate);
    }

    const LocalizationCycle<double>& c = robot.cycle(f, mcl_rng);

    if (c.decision.command != ReorientationCommand::none) {
      std::cout << "t = " << t << " s: " << to_string(c.decision.command);
      if (c.decision.command == ReorientationCommand::flip) std::cout << "(" << c.decision.m << ")";
      std::cout << "  (c_0 = " << c.fused.confidence[0] << ", c_1 = " << c.fused.confidence[1] << ")\n";
      if (c.decision.command == ReorientationCommand::flip && !first_flip) first_flip = t;
    }
    plots::Frame r;
    r.frame = static_cast<int>(k);
    r.phase = k < training ? plots::RunPhase::training : plots::RunPhase::trial;
    r.time = t;
    r.head_yaw = f.head_yaw;
    r.truth = truth;
    plots::record_cycle(r, c);
    const bool snapshot = k == training || k == total - 1;
    if (snapshot) {
      const auto& feature = robot.core().feature();
      plots::record_views(r, feature, robot.core().perception(), mount, f.head_pitch);
      r.mcl_particles.assign(robot.core().localization().particles().begin(),
                             robot.core().localization().particles().end());
      r.image = bgr.clone();
      r.projection = robot.core().perception().projection;
      plots::write_frame_plots(opt.out, k == training ? "start" : "end", plots::plot_field(field, r),
                               feature.cylinder(), r);
    }
    history.push_back(plots::history_entry(r));
    if (k % 50 == 49 || k == total - 1) std::cerr << "\rframe " << k + 1 << "/" << total << std::flush;
  }
  std::cerr << "\n";
  plots::write_png(opt.out + "/confidence.png", plots::plot_confidence_history(history, "SPL/NAO demo"));
  const Pose2d est = robot.core().localization().estimate().pose;
  const bool right = group.closest_element(truth, est) == 0;
  std::cout << "final estimate: (" << est.x() << ", " << est.y() << ", " << est.heading() << "), "
            << (right ? "on the true side" : "ON THE TWIN") << ", error "
            << (est.translation() - truth.translation()).norm() << " m\n";
  std::cout << "plots: " << opt.out << "/confidence.png, field_{start,end}.png, camera_{start,end}.png, "
            << "cylinder_{start,end}.png\n";
  return right && first_flip ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"SPL/NAO demo: a wrong-side start corrected by room-awareness and the teammates' ball"};
  app.add_option("--config", opt.config,
                 "Robot configuration YAML (docs/configuration.md); default: the bundled spl_nao/config/ours.yaml");
  app.add_option("--out", opt.out, "Directory for the PNG plots")->capture_default_str();
  app.add_option("--seed", opt.seed, "Seed of the localization, percepts and ball")->capture_default_str();
  app.add_option("--room-image", opt.room_image,
                 "The hall: an equirectangular panorama (PNG or JPEG, width = 2 x height), or none for a generated "
                 "hall; default: the bundled rooms/st_fagans_interior.png");
  app.add_option("--room-seed", opt.room_seed, "Seed of the generated hall (with a panorama: its geometry)")
      ->capture_default_str();
  app.add_option("--conditions", opt.conditions, "ideal|realistic|harsh: the simulated world (docs/simulator.md)")
      ->capture_default_str();
  app.add_flag("--no-ball", opt.no_ball, "Room-awareness alone (no teammates' ball)");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(opt);
  } catch (const reorient::Error& e) {
    std::cerr << "reorient_spl_nao: " << e.what() << "\n";
    return 2;
  }
}
