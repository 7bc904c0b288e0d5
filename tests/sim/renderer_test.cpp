// The simulator's rendering core: room generation and the ray-casting camera image, down to
// the integration with the room-awareness feature that the simulator exists for (thesis §4.3).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/histogram_extraction.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/sim/renderer.hpp"
#include "reorient/sim/room.hpp"
#include "reorient/vision/opencv_image.hpp"
#include "support/render_fixtures.hpp"

using namespace reorient;
using Catch::Contains;
using reorient::testing::clean;
using reorient::testing::field;
using reorient::testing::mean_abs_diff;
using reorient::testing::world;

namespace {

cv::Vec3b at(const cv::Mat& img, double u, double v) {
  return img.at<cv::Vec3b>(static_cast<int>(std::floor(v)), static_cast<int>(std::floor(u)));
}
bool is_white(const cv::Vec3b& p) { return p[0] > 180 && p[1] > 180 && p[2] > 180; }
bool is_green(const cv::Vec3b& p) { return p[1] > p[0] + 40 && p[1] > p[2] + 40; }
bool is_yellow(const cv::Vec3b& p) { return p[2] > 140 && p[1] > 140 && p[0] < 90; }

/// A camera 2 m above the robot's ground point looking straight down; image u towards the robot's −y
/// (right), v towards its −x.
CameraExtrinsicsd looking_down(double height) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  t.translation() = Eigen::Vector3d(0, 0, height);
  return CameraExtrinsicsd(t);
}

}  // namespace

TEST_CASE("Rendering is deterministic for the same inputs and seeds", "[sim][renderer]") {
  const auto w = world(3);
  const auto cam = PinholeCamerad::nao_v4(320, 240);
  const Pose2d pose(-1.0, 0.4, 0.3);
  const cv::Mat a = sim::render(w, pose, 0.2, 0.1, cam, CameraMount<double>{}, sim::RenderParams{}, 99);
  const cv::Mat b = sim::render(world(3), pose, 0.2, 0.1, cam, CameraMount<double>{}, sim::RenderParams{}, 99);
  REQUIRE(a.type() == CV_8UC3);
  REQUIRE(a.cols == 320);
  REQUIRE(a.rows == 240);
  CHECK(cv::norm(a, b, cv::NORM_L1) == 0);
  // Another frame seed changes only the noise: small but non-zero differences.
  const cv::Mat c = sim::render(w, pose, 0.2, 0.1, cam, CameraMount<double>{}, sim::RenderParams{}, 100);
  CHECK(cv::norm(a, c, cv::NORM_L1) > 0);
  CHECK(mean_abs_diff(a, c) < 4);
}

TEST_CASE("Rooms are deterministic per seed and differ between seeds", "[sim][room]") {
  const auto a = sim::Room::generate(field(), 11), b = sim::Room::generate(field(), 11);
  const auto c = sim::Room::generate(field(), 12);
  CHECK(a.x_max() == b.x_max());
  CHECK(a.items().size() == b.items().size());
  CHECK(a.x_max() != c.x_max());
  const Eigen::Vector2d carpet = field().carpet_half_extent();
  for (const auto& r : {a, c}) {
    CHECK(r.x_max() - carpet.x() >= 2.0);
    CHECK(r.x_max() - carpet.x() <= 4.0);
    CHECK(-r.y_min() - carpet.y() >= 2.0);
    CHECK(-r.y_min() - carpet.y() <= 4.0);
    // Opposite walls never share their base paint.
    CHECK((r.wall_base_colour(0).b != r.wall_base_colour(2).b || r.wall_base_colour(0).r != r.wall_base_colour(2).r));
  }
  // Every kind of item occurs.
  for (auto kind : {sim::WallItemKind::furniture, sim::WallItemKind::door, sim::WallItemKind::window,
                    sim::WallItemKind::poster, sim::WallItemKind::spectators}) {
    int n = 0;
    for (const auto& it : a.items()) n += it.kind == kind ? 1 : 0;
    CHECK(n >= 1);
  }
}

TEST_CASE("Different room seeds give different walls and the same seed the same", "[sim][renderer]") {
  const auto cam = PinholeCamerad::nao_v4(320, 240);
  const Pose2d pose(0.5, -0.5, 2.0);
  auto upper = [&](std::uint32_t seed) {
    return sim::render(world(seed), pose, 0.0, -0.05, cam, CameraMount<double>{}, clean(), 1)(cv::Rect(0, 0, 320, 100))
        .clone();
  };
  const cv::Mat a = upper(5), b = upper(5), c = upper(6), d = upper(2024);
  CHECK(cv::norm(a, b, cv::NORM_L1) == 0);
  CHECK(mean_abs_diff(a, c) > 20);
  CHECK(mean_abs_diff(a, d) > 20);
}

TEST_CASE("A camera looking down at the centre circle sees the white line at its projected radius",
          "[sim][renderer]") {
  const auto w = world(1);
  const auto cam = PinholeCamerad::nao_v4(320, 240);
  const double h = 2.0;
  const cv::Mat img = sim::render(w, Pose2d(0, 0, 0), cam, looking_down(h), clean(), 1);
  const double r_px = cam.fx() * field().center_circle().radius / h;  // fx = fy up to rounding
  int white = 0, green = 0, samples = 0;
  for (int k = 0; k < 16; ++k) {
    const double a = (k + 0.5) * 2 * pi_v<double> / 16;
    const double u = cam.ox() + r_px * std::cos(a), v = cam.oy() + r_px * std::sin(a) * cam.fy() / cam.fx();
    white += is_white(at(img, u, v)) ? 1 : 0;
    // Halfway between the centre and the circle, off the halfway line (the image row v = oy).
    const double ui = cam.ox() + 0.5 * r_px * std::cos(a), vi = cam.oy() + 0.5 * r_px * std::sin(a);
    if (std::abs(vi - cam.oy()) > 6) {
      ++samples;
      green += is_green(at(img, ui, vi)) ? 1 : 0;
    }
  }
  CHECK(white == 16);
  CHECK(green == samples);
  CHECK(samples >= 12);
  // The halfway line crosses the centre: the image row through the principal point.
  CHECK(is_white(at(img, cam.ox() + 0.3 * r_px, cam.oy())));
  // Just inside and outside the line: carpet (line 5 cm = 0.05·fx/h ≈ 7 px wide).
  CHECK(is_green(at(img, cam.ox() + r_px * 0.707 - 8, cam.oy() + r_px * 0.707 - 8)));
  CHECK(is_green(at(img, cam.ox() + r_px * 0.707 + 8, cam.oy() + r_px * 0.707 + 8)));
}

TEST_CASE("A camera facing the goal from the penalty mark sees the yellow posts where they project",
          "[sim][renderer]") {
  const auto w = world(4);
  const auto cam = PinholeCamerad::nao_v4(320, 240);
  const Pose2d pose(field().dimensions().penalty_mark_x, 0, 0);  // on the +x penalty mark, facing the +x goal
  const auto ext = CameraExtrinsicsd::nao_top_camera(0, 0);
  const cv::Mat img = sim::render(w, pose, cam, ext, clean(), 1);
  const auto to_cam = ext.world_to_camera(pose);
  int checked = 0;
  for (const auto& post : field().goal_posts()) {
    if (post.x() < 0) continue;
    for (double z : {0.2, 0.4, 0.6}) {
      const auto uv = cam.project(to_cam * Eigen::Vector3d(post.x(), post.y(), z));
      REQUIRE(uv);
      REQUIRE(cam.contains(*uv));
      INFO("post (" << post.x() << ", " << post.y() << ") z " << z << " at (" << uv->x() << ", " << uv->y() << ")");
      CHECK(is_yellow(at(img, uv->x(), uv->y())));
      // 0.1 m at 1.85 m is ~15 px: 12 px beside the post's centre is no longer the post.
      CHECK_FALSE(is_yellow(at(img, uv->x() + (post.y() > 0 ? -12 : 12), uv->y())));
      ++checked;
    }
  }
  CHECK(checked == 6);
  // The crossbar's middle.
  const double gx = field().goal_posts()[0].x();
  const auto bar = cam.project(to_cam * Eigen::Vector3d(std::abs(gx), 0, w.post_height - w.post_radius));
  REQUIRE(bar);
  CHECK(is_yellow(at(img, bar->x(), bar->y())));
}

TEST_CASE("Other robots occlude what stands behind them", "[sim][renderer]") {
  const auto cam = PinholeCamerad::nao_v4(160, 120);
  const Pose2d pose(1.2, 0, 0);
  const auto ext = CameraExtrinsicsd::nao_top_camera(0, 0);
  auto w = world(4);
  const auto uv = *cam.project(ext.world_to_camera(pose) * Eigen::Vector3d(3.05, 0.75, 0.3));
  CHECK(is_yellow(at(sim::render(w, pose, cam, ext, clean(), 1), uv.x(), uv.y())));
  w.robots.push_back(sim::RobotOccluder{Eigen::Vector2d(2.0, 0.75 * 0.8 / 1.85), 0.15, 0.58});
  const cv::Vec3b p = at(sim::render(w, pose, cam, ext, clean(), 1), uv.x(), uv.y());
  INFO("pixel " << p);
  CHECK_FALSE(is_yellow(p));
  // The robot's white plastic or one of its grey bands: neutral, not dark.
  CHECK(std::abs(int(p[0]) - int(p[1])) < 10);
  CHECK(std::abs(int(p[1]) - int(p[2])) < 10);
  CHECK(p[1] > 90);
}

TEST_CASE("The room is not symmetric under the field's rotation but the field is", "[sim][renderer]") {
  const auto w = world(8);
  const auto cam = PinholeCamerad::nao_v4(320, 240);
  const auto group = field().symmetry_group();
  for (const Pose2d& pose : {Pose2d(-1.5, 0.6, 0.4), Pose2d(1.0, -1.2, 2.5), Pose2d(-0.5, 1.5, -1.2)}) {
    const Pose2d twin = group.apply(1, pose);
    // Level head: the upper half sees the room.
    const cv::Mat a = sim::render(w, pose, 0, -0.05, cam, CameraMount<double>{}, clean(), 1);
    const cv::Mat b = sim::render(w, twin, 0, -0.05, cam, CameraMount<double>{}, clean(), 1);
    const cv::Rect upper(0, 0, 320, 110);
    const double room_diff = mean_abs_diff(a(upper), b(upper));
    // Head down: the lower half sees only the field.
    const cv::Mat c = sim::render(w, pose, 0, 0.45, cam, CameraMount<double>{}, clean(), 1);
    const cv::Mat d = sim::render(w, twin, 0, 0.45, cam, CameraMount<double>{}, clean(), 1);
    const cv::Rect lower(0, 120, 320, 120);
    const double field_diff = mean_abs_diff(c(lower), d(lower));
    INFO("pose " << pose << ": room " << room_diff << ", field " << field_diff);
    CHECK(room_diff > 20);
    CHECK(field_diff < 1.0);
  }
}

TEST_CASE("YCbCr and YUYV helpers give images the perception can view", "[sim][renderer]") {
  const auto cam = PinholeCamerad::nao_v4(160, 120);
  const cv::Mat bgr = sim::render(world(2), Pose2d(0, 0, 0), 0, 0, cam, CameraMount<double>{}, sim::RenderParams{}, 3);
  const cv::Mat ycc = sim::to_ycbcr444(bgr), yuyv = sim::to_yuyv(bgr);
  CHECK(ycc.type() == CV_8UC3);
  CHECK(yuyv.type() == CV_8UC2);
  CHECK(view_of(ycc, PixelFormat::ycbcr444).width() == 160);
  CHECK(view_of(yuyv, PixelFormat::yuyv).height() == 120);
}

TEST_CASE("Bad render and room parameters are rejected with the parameter named", "[sim][renderer]") {
  const auto w = world(1);
  const auto cam = PinholeCamerad::nao_v4(160, 120);
  sim::RenderParams p;
  p.gain = -1;
  CHECK_THROWS_WITH(sim::render(w, Pose2d(0, 0, 0), 0, 0, cam, CameraMount<double>{}, p, 1), Contains("gain"));
  p = {};
  p.noise_sigma = std::nan("");
  CHECK_THROWS_WITH(sim::render(w, Pose2d(0, 0, 0), 0, 0, cam, CameraMount<double>{}, p, 1), Contains("noise_sigma"));
  p = {};
  p.block = 0;
  CHECK_THROWS_WITH(sim::render(w, Pose2d(0, 0, 0), 0, 0, cam, CameraMount<double>{}, p, 1), Contains("block"));
  CHECK_THROWS_AS(PinholeCamerad::nao_v4(0, 120), InvalidArgument);
  CHECK_THROWS_AS(Pose2d(std::nan(""), 0, 0), InvalidArgument);
  CHECK_THROWS_WITH(sim::render(w, Pose2d(40, 0, 0), 0, 0, cam, CameraMount<double>{}, {}, 1),
                    Contains("robot_pose"));
  CHECK_THROWS_WITH(sim::render(w, Pose2d(0, 0, 0), std::nan(""), 0, cam, CameraMount<double>{}, {}, 1),
                    Contains("head_yaw"));
  sim::RoomParams rp;
  rp.max_margin = 1;
  CHECK_THROWS_WITH(sim::Room::generate(field(), 1, rp), Contains("max_margin"));
  rp = {};
  rp.min_margin = 0;
  CHECK_THROWS_WITH(sim::Room::generate(field(), 1, rp), Contains("min_margin"));
  CHECK_THROWS_WITH(sim::Room::generate(Eigen::Vector2d(0, 1), 1), Contains("carpet"));
  auto bad = w;
  bad.robots.push_back(sim::RobotOccluder{Eigen::Vector2d(1, 1), -0.1, 0.5});
  CHECK_THROWS_WITH(sim::render(bad, Pose2d(0, 0, 0), 0, 0, cam, CameraMount<double>{}, {}, 1),
                    Contains("radius"));
}

// The time per frame at these resolutions is measured by reorient_bench (BM_Render/W, render_bench.cpp).
TEST_CASE("Frames render at the camera's resolution", "[sim][renderer]") {
  const auto w = world(7);
  for (const int width : {160, 320, 640}) {
    const int height = width * 3 / 4;
    const auto cam = PinholeCamerad::nao_v4(width, height);
    for (int k = 0; k < 5; ++k) {
      const cv::Mat img =
          sim::render(w, Pose2d(-1.5, -0.5, 0.4), 0.1 * k, 0.1, cam, CameraMount<double>{}, sim::RenderParams{}, k);
      CHECK(img.cols == width);
      CHECK(img.rows == height);
    }
  }
}

namespace {

/// A robot standing at `truth` whose feature is told `estimate`, perceiving rendered frames.
struct Rig {
  explicit Rig(std::uint32_t room_seed) : world(::world(room_seed)) { perception.histogram.step = 2; }

  sim::World world;
  PinholeCamerad camera = PinholeCamerad::nao_v4(320, 240);
  CameraMount<double> mount{};
  PerceptionParams<double> perception{};
  Perception<double> seen{};
  std::uint32_t frame{0};

  /// One cycle: render from the truth, perceive with the estimate's projection, update the feature.
  const SymmetryEvidence<double>& cycle(RoomAwarenessd& feature, const Pose2d& truth, const Pose2d& estimate,
                                        double yaw_prev, double yaw, bool trusted, const Pose2d& estimate_prev) {
    sim::RenderParams p;
    p.gain = 1.0 + 0.04 * std::sin(0.7 * frame);  // slow exposure drift
    const cv::Mat bgr = sim::render(world, truth, yaw, 0.0, camera, mount, p, ++frame);
    const cv::Mat yuyv = sim::to_yuyv(bgr);
    perceive(view_of(yuyv, PixelFormat::yuyv), feature.cylinder(), estimate, sim::head_extrinsics(mount, yaw, 0.0),
             camera, perception, seen);
    const CameraMotion<double> motion{camera_view(estimate_prev, yaw_prev, 0.0, mount),
                                      camera_view(estimate, yaw, 0.0, mount)};
    return feature.update(seen.tiles, motion, estimate, trusted);
  }
};

/// The head sweep between −π/2 and +π/2 (§4.2), one step per frame.
double sweep(int k) { return 1.5 * std::sin(0.25 * k); }

}  // namespace

TEST_CASE("Room-awareness trained on rendered frames favours the true twin", "[sim][integration]") {
  const std::uint32_t room_seed = GENERATE(21u, 5u, 1234u);
  INFO("room seed " << room_seed);
  Rig rig(room_seed);
  const auto group = field().symmetry_group();
  RoomAwarenessd trained(group);
  // Training phase with a trusted pose (§4.3 trains the background before each trial): the robot turns
  // in place on its spot while sweeping its head, so the whole wall is seen.
  const Eigen::Vector2d spot(-1.5, 0.7);
  Pose2d prev(spot, 0.0);
  for (int k = 0; k < 60; ++k) {
    const Pose2d now(spot, 0.11 * k);
    rig.cycle(trained, now, now, sweep(k - 1), sweep(k), true, prev);
    prev = now;
  }
  INFO("trained fraction " << trained.trained_fraction());
  REQUIRE(trained.trained_fraction() > 0.75);

  const Pose2d truth(spot, 0.3);
  const Pose2d twin = group.apply(1, truth);
  // Fresh features with only the trained background: the view filter starts from scratch, so whatever
  // the evidence says comes from the rendered test frames, not from the training phase's particles.
  RoomAwarenessd wrong(group), right(group);
  wrong.set_model(trained.model());
  right.set_model(trained.model());
  // The feature told the twin (the self-localization is on the wrong side), and told the truth.
  const SymmetryEvidence<double>* ew = nullptr;
  const SymmetryEvidence<double>* er = nullptr;
  int first_right = -1;  // the first cycle from which on the wrong-side feature ranks c_1 above c_0
  for (int k = 0; k < 40; ++k) {
    ew = &rig.cycle(wrong, truth, twin, sweep(k - 1), sweep(k), false, twin);
    er = &rig.cycle(right, truth, truth, sweep(k - 1), sweep(k), false, truth);
    if (!(ew->confidence[1] > ew->confidence[0])) first_right = -1;
    else if (first_right < 0) first_right = k;
  }
  std::cout << "integration (room seed " << room_seed << "): c_1 > c_0 from cycle " << first_right << " on\n";
  std::cout << "integration (room seed " << room_seed << "): told the twin c0 " << ew->confidence[0] << " c1 " << ew->confidence[1]
            << "; told the truth c0 " << er->confidence[0] << " c1 " << er->confidence[1] << "\n";
  CHECK(ew->available);
  CHECK(er->available);
  CHECK(ew->confidence[1] > ew->confidence[0]);
  CHECK(er->confidence[0] > er->confidence[1]);
  // Not just ranked right: a clear majority of the view weight, as a behaviour threshold would need.
  CHECK(ew->confidence[1] > 0.5);
  CHECK(er->confidence[0] > 0.5);
}
