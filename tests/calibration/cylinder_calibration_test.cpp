// The cylinder calibration fits the histogram cylinder to a generated hall from views at several places,
// refuses data that cannot determine it with the counts, and the wall offset it relies on leaves the
// thesis' cylinder unchanged when zero.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "reorient/calibration/cylinder_calibration.hpp"
#include "reorient/error.hpp"
#include "reorient/features/room_awareness/tile_projection.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/sim/renderer.hpp"

using namespace reorient;
using namespace reorient::calibration;
using Catch::Contains;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A frame of `world` seen by a standing robot at `pose` with its head turned by `head_yaw`.
ViewFrame view(const sim::World& world, const Pose2d& pose, double head_yaw, const PinholeCamerad& camera,
               std::uint32_t seed) {
  const CameraMount<double> mount;
  const cv::Mat yuyv = sim::to_yuyv(sim::render(world, pose, head_yaw, 0.0, camera, mount, sim::RenderParams{}, seed));
  return view_frame(pose, head_yaw, 0.0, yuyv.cols, yuyv.rows, yuyv.data);
}

/// A walking training's views: at each place a full turn of the body in `per_place` steps, the head
/// straight ahead, starting from a heading that differs per place.
std::vector<ViewFrame> walk(const sim::World& world, const std::vector<Eigen::Vector2d>& places, int per_place,
                            const PinholeCamerad& camera) {
  std::vector<ViewFrame> out;
  std::uint32_t seed = 1;
  for (std::size_t p = 0; p < places.size(); ++p)
    for (int k = 0; k < per_place; ++k) {
      const double heading = 2 * kPi * (k + 0.37 * static_cast<double>(p)) / per_place;
      out.push_back(view(world, Pose2d(places[p].x(), places[p].y(), heading), 0.0, camera, seed++));
    }
  return out;
}

/// The places of a walk over the thesis' 6 m × 4 m field.
std::vector<Eigen::Vector2d> field_places() {
  return {{-2.0, -1.2}, {2.0, 1.2}, {-2.0, 1.2}, {2.0, -1.2}, {0.0, 0.0}};
}

/// m, the distance from the symmetry centre to the hall's walls averaged over the polar angle.
double mean_wall_distance(const sim::Room& room) {
  double sum = 0;
  const int n = 3600;
  for (int k = 0; k < n; ++k) sum += room.distance_to_wall(Eigen::Vector2d::Zero(), 2 * kPi * (k + 0.5) / n);
  return sum / n;
}

}  // namespace

TEST_CASE("The fit makes a tile look more alike from the places of a walk and moves the radius to the walls",
          "[calibration][cylinder]") {
  const SplFieldModel<double> field;
  const PinholeCamerad camera = PinholeCamerad::nao_v4(160, 120);
  for (std::uint32_t seed : {3u, 11u}) {
    const sim::Room room = sim::Room::generate(field, seed);
    const sim::World world(field, room);
    const auto frames = walk(world, field_places(), 16, camera);
    const CylinderCalibration c = calibrate_cylinder(frames, camera, CameraMount<double>{}, CylinderParams<double>{});
    const double walls = mean_wall_distance(room);
    INFO("hall seed " << seed << ": walls at " << walls << " m on average, hall centre (" << room.center().x() << ", "
                      << room.center().y() << "), fitted r " << c.cylinder.radius
                      << ", band [" << c.cylinder.z_min << ", " << c.cylinder.z_max << "], offset ("
                      << c.cylinder.wall_offset.x() << ", " << c.cylinder.wall_offset.y() << "), SSD mean "
                      << c.before.mean << " -> " << c.after.mean << ", median " << c.before.median << " -> "
                      << c.after.median << "; " << c.summary);
    CHECK(c.after.mean < c.before.mean);
    CHECK(c.after.median < c.before.median);
    CHECK(std::abs(c.cylinder.radius - walls) < std::abs(4.0 - walls));
    CHECK(c.cylinder.z_max - c.cylinder.z_min >= CylinderCalibrationParams{}.min_band_height - 1e-9);
    CHECK(c.frames_used <= static_cast<int>(frames.size()));
    CHECK(c.frames_used >= static_cast<int>(frames.size()) * 9 / 10);
    CHECK(c.places == 5);
    CHECK(c.tiles_used > 0);
    CHECK_FALSE(c.summary.empty());
    // The fit keeps what it does not estimate.
    CHECK(c.cylinder.rows == 2);
    CHECK(c.cylinder.columns == 26);
    CHECK(c.cylinder.center == Eigen::Vector2d::Zero());
    if (c.std) CHECK(c.std->radius > 0);
    else CHECK_FALSE(c.std_note.empty());
    // The reported spreads are those tile_spread measures for the two cylinders.
    const auto p = CylinderCalibrationParams{}.perception;
    CHECK(tile_spread(frames, camera, CameraMount<double>{}, c.cylinder, p).mean == c.after.mean);
    CHECK(tile_spread(frames, camera, CameraMount<double>{}, CylinderParams<double>{}, p).mean == c.before.mean);
  }
}

TEST_CASE("The same frames in another order give the same fit", "[calibration][cylinder]") {
  const SplFieldModel<double> field;
  const PinholeCamerad camera = PinholeCamerad::nao_v4(96, 72);
  const sim::World world(field, sim::Room::generate(field, 5));
  auto frames = walk(world, {{-2.0, -1.0}, {2.0, 1.0}, {0.0, 1.0}}, 12, camera);
  CylinderCalibrationParams p;
  p.radius_steps = 8;
  p.offset_steps = 1;
  const CylinderCalibration a = calibrate_cylinder(frames, camera, CameraMount<double>{}, {}, p);
  std::mt19937 rng(9);
  std::shuffle(frames.begin(), frames.end(), rng);
  const CylinderCalibration b = calibrate_cylinder(frames, camera, CameraMount<double>{}, {}, p);
  CHECK(a.cylinder.radius == b.cylinder.radius);
  CHECK(a.cylinder.z_min == b.cylinder.z_min);
  CHECK(a.cylinder.z_max == b.cylinder.z_max);
  CHECK(a.cylinder.wall_offset == b.cylinder.wall_offset);
  CHECK(a.after.mean == b.after.mean);
  CHECK(a.summary == b.summary);
}

TEST_CASE("Views that cannot determine the cylinder are refused with the counts", "[calibration][cylinder]") {
  const SplFieldModel<double> field;
  const PinholeCamerad camera = PinholeCamerad::nao_v4(96, 72);
  const sim::World world(field, sim::Room::generate(field, 4));
  const CameraMount<double> mount;
  const CylinderParams<double> initial;

  // Too few frames.
  const auto few = walk(world, {{-2.0, 0.0}, {2.0, 0.0}}, 4, camera);
  CHECK_THROWS_AS(calibrate_cylinder(few, camera, mount, initial), CalibrationError);
  CHECK_THROWS_WITH(calibrate_cylinder(few, camera, mount, initial), Contains("8 of 8 frames") && Contains("12 needed"));

  // A standing training: every frame from one place.
  const auto standing = walk(world, {{-1.0, -1.0}}, 16, camera);
  CHECK_THROWS_WITH(calibrate_cylinder(standing, camera, mount, initial),
                    Contains("1 place(s)") && Contains("2 needed") && Contains("walking"));

  // Two places, but each looks at its own half of the hall: no tile is seen from both.
  std::vector<ViewFrame> apart;
  for (int k = 0; k < 8; ++k) {
    apart.push_back(view(world, Pose2d(-2.0, 0.0, kPi + (k - 3.5) * 0.1), 0.0, camera, 100 + k));
    apart.push_back(view(world, Pose2d(2.0, 0.0, (k - 3.5) * 0.1), 0.0, camera, 200 + k));
  }
  CHECK_THROWS_WITH(calibrate_cylinder(apart, camera, mount, initial),
                    Contains("0 of the") && Contains("from two or more places") && Contains("8 needed"));

  // A solve cut short is reported with Ceres' summary line, not returned.
  const auto frames = walk(world, {{-2.0, -1.0}, {2.0, 1.0}, {0.0, 1.0}}, 12, camera);
  CylinderCalibrationParams short_solve;
  short_solve.max_iterations = 1;
  short_solve.radius_steps = 4;
  short_solve.offset_steps = 0;
  try {
    calibrate_cylinder(frames, camera, mount, initial, short_solve);
    SUCCEED("converged in one iteration");
  } catch (const CalibrationError& e) {
    CHECK_THAT(e.what(), Contains("did not converge") && Contains("Ceres Solver Report"));
  }

  // Bad input names what is wrong.
  auto bad = frames;
  bad[3].yuyv.pop_back();
  CHECK_THROWS_AS(calibrate_cylinder(bad, camera, mount, initial), InvalidArgument);
  CHECK_THROWS_WITH(calibrate_cylinder(bad, camera, mount, initial), Contains("frame 3"));
  bad = frames;
  bad[5].head_yaw = NAN;
  CHECK_THROWS_WITH(calibrate_cylinder(bad, camera, mount, initial), Contains("frame 5") && Contains("head readings"));
  CHECK_THROWS_WITH(calibrate_cylinder(frames, PinholeCamerad::nao_v4(160, 120), mount, initial),
                    Contains("96 x 72"));
  CylinderCalibrationParams p;
  p.min_band_height = 0.05;
  CHECK_THROWS_WITH(calibrate_cylinder(frames, camera, mount, initial, p), Contains("min_band_height"));
  p = {};
  p.max_offset = 3;
  CHECK_THROWS_WITH(calibrate_cylinder(frames, camera, mount, initial, p), Contains("max_offset"));
  p = {};
  p.elevation_band = CylinderCalibrationParams::ElevationBand{0.2, 0.1};
  CHECK_THROWS_WITH(calibrate_cylinder(frames, camera, mount, initial, p), Contains("elevation_band"));
  p.elevation_band = CylinderCalibrationParams::ElevationBand{0.0, NAN};
  CHECK_THROWS_WITH(calibrate_cylinder(frames, camera, mount, initial, p), Contains("elevation_band"));
}

TEST_CASE("On an elevation band the radius is judged alike whatever each view's unrecorded tilt",
          "[calibration][cylinder]") {
  // Each view is taken with the camera pitched by up to ±3° more than it records, as a walking robot's
  // torso sways: on the wall's tiles the spread then favours near cylinders, whose tiles are taller in
  // the image; on the elevation band's tiles every radius meets the same tilt.
  const SplFieldModel<double> field;
  const PinholeCamerad camera = PinholeCamerad::nao_v4(160, 120);
  const CameraMount<double> mount;
  for (std::uint32_t seed : {3u, 11u}) {
    const sim::Room room = sim::Room::generate(field, seed);
    const sim::World world(field, room);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> tilt(-3 * kPi / 180, 3 * kPi / 180);
    std::vector<ViewFrame> frames;
    std::uint32_t frame_seed = 1;
    const auto places = field_places();
    for (std::size_t p = 0; p < places.size(); ++p)
      for (int k = 0; k < 16; ++k) {
        const Pose2d pose(places[p].x(), places[p].y(), 2 * kPi * (k + 0.37 * static_cast<double>(p)) / 16);
        const cv::Mat yuyv = sim::to_yuyv(
            sim::render(world, pose, 0.0, tilt(rng), camera, mount, sim::RenderParams{}, frame_seed++));
        frames.push_back(view_frame(pose, 0.0, 0.0, yuyv.cols, yuyv.rows, yuyv.data));
      }
    CylinderCalibrationParams p;
    p.elevation_band.emplace();
    const CylinderParams<double> initial;
    const CylinderCalibration banded = calibrate_cylinder(frames, camera, mount, initial, p);
    const CylinderCalibration walls = calibrate_cylinder(frames, camera, mount, initial);
    const double d = mean_wall_distance(room);
    INFO("hall seed " << seed << ": walls at " << d << " m on average; elevation band r " << banded.cylinder.radius
                      << " band [" << banded.cylinder.z_min << ", " << banded.cylinder.z_max << "], wall tiles r "
                      << walls.cylinder.radius << " band [" << walls.cylinder.z_min << ", " << walls.cylinder.z_max
                      << "]; " << banded.summary);
    CHECK(std::abs(banded.cylinder.radius - d) < std::abs(4.0 - d));
    CHECK(std::abs(banded.cylinder.radius - d) < std::abs(walls.cylinder.radius - d));
    // The band, fitted after the radius on the wall's tiles, still makes them agree better than r = 4 m.
    CHECK(banded.after.mean < banded.before.mean);
    CHECK_THAT(banded.summary, Contains("the band:"));
    // Without fit_band the band is kept as given, bit for bit, and has no deviation.
    p.fit_band = false;
    const CylinderCalibration kept = calibrate_cylinder(frames, camera, mount, initial, p);
    CHECK(kept.cylinder.radius == banded.cylinder.radius);
    CHECK(kept.cylinder.z_min == initial.z_min);
    CHECK(kept.cylinder.z_max == initial.z_max);
    if (kept.std) CHECK_FALSE(kept.std->z_min.has_value());
  }
}

TEST_CASE("The wall offset", "[calibration][cylinder][property]") {
  rc::prop("zero: the tile corners are thesis eq. 3.7 bit for bit, and so is the projection", [] {
    CylinderParams<double> p;
    p.radius = *rc::gen::inRange(500, 9000) / 1000.0;
    p.center = Eigen::Vector2d(*rc::gen::inRange(-2000, 2000) / 1000.0, *rc::gen::inRange(-2000, 2000) / 1000.0);
    p.first_column_angle = *rc::gen::inRange(-3141, 3141) / 1000.0;
    const Cylinderd cyl(p);
    RC_ASSERT_FALSE(cyl.has_wall_offset());
    RC_ASSERT(cyl.wall_center() == p.center);
    for (int t = 0; t < cyl.tiles(); ++t) {
      const double a0 = p.first_column_angle + cyl.column_of(t) * cyl.column_width();
      const double z0 = p.z_min + cyl.row_of(t) * cyl.row_height();
      const Eigen::Vector3d eq37(p.center.x() + p.radius * std::cos(a0), p.center.y() + p.radius * std::sin(a0), z0);
      RC_ASSERT(cyl.tile_corners(t)[0] == eq37);
    }
    // An explicitly zero offset (also −0) projects exactly as the default.
    CylinderParams<double> q = p;
    q.wall_offset = Eigen::Vector2d(-0.0, 0.0);
    const Pose2d pose(p.center.x() + 0.3, p.center.y() - 0.2, *rc::gen::inRange(-3141, 3141) / 1000.0);
    TileProjection<double> a, b;
    const auto ext = CameraExtrinsicsd::nao_top_camera(0.4, 0.1);
    project_tiles(cyl, pose, ext, PinholeCamerad::nao_v4(), {}, a);
    project_tiles(Cylinderd(q), pose, ext, PinholeCamerad::nao_v4(), {}, b);
    RC_ASSERT(a.visible.size() == b.visible.size());
    for (std::size_t i = 0; i < a.visible.size(); ++i) {
      RC_ASSERT(a.visible[i].tile == b.visible[i].tile);
      RC_ASSERT(a.visible[i].corners == b.visible[i].corners);
      RC_ASSERT(a.visible[i].incidence == b.visible[i].incidence);
    }
  });

  rc::prop("non-zero: a wall point lies on the offset wall, at its polar angle about the symmetry centre", [] {
    CylinderParams<double> p;
    p.radius = *rc::gen::inRange(2000, 9000) / 1000.0;
    p.center = Eigen::Vector2d(*rc::gen::inRange(-2000, 2000) / 1000.0, *rc::gen::inRange(-2000, 2000) / 1000.0);
    const double f = *rc::gen::inRange(0, 900) / 1000.0, phi = *rc::gen::inRange(-3141, 3141) / 1000.0;
    p.wall_offset = f * p.radius * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    const Cylinderd cyl(p);
    const double theta = *rc::gen::inRange(-3141, 3141) / 1000.0;
    const Eigen::Vector3d w = cyl.point(theta, 0.7);
    RC_ASSERT(std::abs((w.head<2>() - p.center - p.wall_offset).norm() - p.radius) < 1e-9);
    const Eigen::Vector2d d = w.head<2>() - p.center;
    RC_ASSERT(std::abs(angle_diff(std::atan2(d.y(), d.x()), theta)) < 1e-9);
    RC_ASSERT(std::abs(cyl.distance_to_wall(theta) - d.norm()) < 1e-12);
    // A ray from the centre (the view particles' wall intersection) meets the wall at that same point.
    const auto hit = wall_point_of_ray(cyl, Eigen::Vector3d(p.center.x(), p.center.y(), 0.7), theta, 0.0);
    RC_ASSERT(hit.has_value());
    RC_ASSERT(std::abs(angle_diff(hit->theta, theta)) < 1e-9);
  });

  CylinderParams<double> p;
  p.wall_offset = Eigen::Vector2d(4.0, 0.0);
  CHECK_THROWS_WITH(Cylinderd(p), Contains("wall_offset") && Contains("shorter than the radius"));
}
