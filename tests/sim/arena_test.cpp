// Arena worlds: the hexagonal arena of examples/maps/hexagon_arena.geojson rendered in a hall around its
// centre — pillars where they project, determinism per seed, the room enclosing the arena. The arena
// frame's cost against the SPL field's is measured by reorient_bench (BM_RenderArena, arena_bench.cpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "reorient/error.hpp"
#include "reorient/map/readers.hpp"
#include "reorient/sim/arena_map.hpp"
#include "reorient/sim/renderer.hpp"
#include "reorient/sim/room.hpp"
#include "support/render_fixtures.hpp"

using namespace reorient;
using Catch::Contains;
using reorient::testing::clean;

namespace {

const sim::ArenaGeometry& hexagon() {
  static const sim::ArenaGeometry a =
      sim::arena_geometry(load_map(std::string(REORIENT_SOURCE_DIR) + "/examples/maps/hexagon_arena.geojson"));
  return a;
}

sim::World arena_world(std::uint32_t seed) {
  const auto& a = hexagon();
  return sim::World::arena(a, sim::Room::generate(a.half_extent(), a.center(), seed));
}

bool near_colour(const cv::Vec3b& p, const sim::Bgr& c, double tol) {
  // Shading scales the colour by 0.6 … 1 and keeps its hue: compare ratios to the brightest channel.
  const double k = std::max({double(p[0]), double(p[1]), double(p[2])}) / std::max({c.b, c.g, c.r});
  return std::abs(p[0] - k * c.b) < tol && std::abs(p[1] - k * c.g) < tol && std::abs(p[2] - k * c.r) < tol &&
         k > 0.55;
}

/// A pose at distance `d` from pillar `i` on the line from the arena centre, facing the pillar.
Pose2d facing_pillar(std::size_t i, double d) {
  const Eigen::Vector2d c(1, 2), p = hexagon().pillars[i].center;
  const Eigen::Vector2d u = (p - c).normalized();
  const Eigen::Vector2d at = p - d * u;
  return Pose2d(at.x(), at.y(), std::atan2(u.y(), u.x()));
}

}  // namespace

TEST_CASE("arena_geometry reads the hexagonal arena: floor, walls and six pillars", "[sim][arena]") {
  const auto& a = hexagon();
  CHECK(a.floor.size() == 6);
  CHECK(a.outer.size() == 6);
  REQUIRE(a.pillars.size() == 6);
  for (const auto& p : a.pillars) {
    CHECK(std::abs((p.center - Eigen::Vector2d(1, 2)).norm() - 3.0) < 1e-4);
    CHECK(std::abs(p.radius - 0.25) < 1e-3);
  }
  CHECK(a.on_floor(Eigen::Vector2d(1, 2)));
  CHECK_FALSE(a.on_floor(Eigen::Vector2d(6, 2)));
  CHECK((a.center() - Eigen::Vector2d(1, 2)).norm() < 0.3);
}

TEST_CASE("A camera facing a pillar sees the pillar colour in the image centre column", "[sim][arena]") {
  const auto w = arena_world(5);
  const auto cam = PinholeCamerad::nao_v4(160, 120);
  const auto ext = CameraExtrinsicsd::nao_top_camera(0, 0);
  for (std::size_t i = 0; i < 6; ++i) {
    const Pose2d pose = facing_pillar(i, 1.5);
    const cv::Mat img = sim::render(w, pose, cam, ext, clean(), 1);
    const auto uv = cam.project(ext.world_to_camera(pose) *
                                Eigen::Vector3d(hexagon().pillars[i].center.x(), hexagon().pillars[i].center.y(), 0.5));
    REQUIRE(uv);
    const int col = img.cols / 2;
    const cv::Vec3b p = img.at<cv::Vec3b>(static_cast<int>(uv->y()), col);
    INFO("pillar " << i << " pixel " << p << " at row " << uv->y());
    CHECK(near_colour(p, w.arena_geometry->colours.pillar, 25));
    // A pillar is 0.5 m wide: 1.5 m away it spans ~20 % of a 61° image; the image edge shows no pillar.
    CHECK_FALSE(near_colour(img.at<cv::Vec3b>(static_cast<int>(uv->y()), 2), w.arena_geometry->colours.pillar, 25));
  }
}

TEST_CASE("Arena rendering: the floor, a wall and the hall above it", "[sim][arena]") {
  const auto w = arena_world(5);
  const auto cam = PinholeCamerad::nao_v4(160, 120);
  const auto ext = CameraExtrinsicsd::nao_top_camera(0, 0);
  // From the centre, looking between two pillars towards a wall vertex-free direction.
  const Pose2d pose(1, 2, (17.0 + 30.0) * pi_v<double> / 180);
  const cv::Mat img = sim::render(w, pose, cam, ext, clean(), 1);
  const auto to_cam = ext.world_to_camera(pose);
  const Eigen::Vector2d dir(std::cos(pose.heading()), std::sin(pose.heading()));
  const auto project = [&](double dist, double z) {
    const Eigen::Vector2d p = pose.translation() + dist * dir;
    return cam.project(to_cam * Eigen::Vector3d(p.x(), p.y(), z));
  };
  const auto floor_uv = project(1.5, 0);
  REQUIRE(floor_uv);
  REQUIRE(cam.contains(*floor_uv));
  const cv::Vec3b f = img.at<cv::Vec3b>(static_cast<int>(floor_uv->y()), static_cast<int>(floor_uv->x()));
  INFO("floor pixel " << f);
  CHECK(near_colour(f, w.arena_geometry->colours.floor, 3));
  // Above the wall (1 m up beyond it) the hall's wall shows, not the arena.
  const auto hall_uv = project(20, 2.0);
  REQUIRE(hall_uv);
  if (cam.contains(*hall_uv)) {
    const cv::Vec3b h = img.at<cv::Vec3b>(static_cast<int>(hall_uv->y()), static_cast<int>(hall_uv->x()));
    CHECK_FALSE(near_colour(h, w.arena_geometry->colours.floor, 3));
  }
}

TEST_CASE("Arena rendering is byte-identical for the same seeds", "[sim][arena]") {
  const auto cam = PinholeCamerad::nao_v4(160, 120);
  const Pose2d pose(2.0, 1.0, 2.0);
  const cv::Mat a = sim::render(arena_world(9), pose, 0.3, 0.1, cam, CameraMount<double>{}, sim::RenderParams{}, 4);
  const cv::Mat b = sim::render(arena_world(9), pose, 0.3, 0.1, cam, CameraMount<double>{}, sim::RenderParams{}, 4);
  CHECK(cv::norm(a, b, cv::NORM_L1) == 0);
  const cv::Mat c = sim::render(arena_world(10), pose, 0.3, 0.1, cam, CameraMount<double>{}, sim::RenderParams{}, 4);
  CHECK(cv::norm(a, c, cv::NORM_L1) > 0);
}

TEST_CASE("A room around the arena centre encloses it and one around the origin is rejected", "[sim][arena]") {
  const auto& a = hexagon();
  const auto room = sim::Room::generate(a.half_extent(), a.center(), 3);
  const auto plain = sim::Room::generate(a.half_extent(), 3);
  // Same hall, translated: the walls' content is unchanged.
  CHECK(room.x_min() - plain.x_min() == Approx(a.center().x()));
  CHECK(room.y_max() - plain.y_max() == Approx(a.center().y()));
  CHECK(room.items().size() == plain.items().size());
  CHECK_NOTHROW(sim::World::arena(a, room));
  // A small hall about the origin misses the arena (its bounding box reaches y = 6.5 m).
  sim::RoomParams tight;
  tight.min_margin = 0.1;
  tight.max_margin = 0.2;
  CHECK_THROWS_WITH(sim::World::arena(a, sim::Room::generate(a.half_extent(), 3, tight)), Contains("enclose the arena"));
  auto bad = a;
  bad.pillars[2].radius = 0;
  CHECK_THROWS_WITH(sim::World::arena(bad, room), Contains("pillar 2 radius"));
  bad = a;
  bad.floor.resize(2);
  CHECK_THROWS_WITH(sim::World::arena(bad, room), Contains("floor"));
}

TEST_CASE("Arena frames render at the camera's resolution as SPL field frames do", "[sim][arena]") {
  const SplFieldModel<double> field;
  const sim::World spl(field, sim::Room::generate(field, 7));
  const auto arena = arena_world(7);
  const auto cam = PinholeCamerad::nao_v4(160, 120);
  const auto check_frames = [&](const sim::World& w, const Pose2d& pose) {
    for (int k = 0; k < 20; ++k) {
      const cv::Mat img = sim::render(w, pose, 0.1 * (k % 5), 0.1, cam, CameraMount<double>{}, sim::RenderParams{}, k);
      CHECK(img.cols == 160);
    }
  };
  check_frames(spl, Pose2d(-1.5, -0.5, 0.4));
  check_frames(arena, Pose2d(2.0, 1.0, 2.0));
}
