// analyze() on occupancy grids as SLAM leaves them: distances measured to the occupied cells, scan noise
// of one cell, thin walls beside unexplored space, and the same answer on every run however the work
// is shared among threads.

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "map_builders.hpp"
#include "reader_support.hpp"
#include "reorient/map/analyze.hpp"
#include "reorient/map/readers.hpp"
#include "reorient/geometry/angle.hpp"
#include "warehouse_grid.hpp"

using reorient::AnalyzeParams;
using reorient::Map;
using reorient::MapSymmetry;
using reorient::testing::TempDir;
using reorient::testing::write_grid;

TEST_CASE("one-cell scan noise on a half-turn warehouse costs at most a cell", "[analyze][grid][property]") {
  // The occupied cells of the two twins differ only where noise added a cell beside a wall, and such a
  // cell's image is one cell from its twin's wall: measured to the occupied cells, nothing is farther.
  // Traced contours cut corners between cell centres and would add up to twice that.
  rc::prop("C_2, no mirror, residual within 1.2 cells", [] {
    reorient::testing::WarehouseGrid spec;
    spec.size = 600;
    spec.dense = *rc::gen::arbitrary<bool>();
    spec.seed = *rc::gen::inRange(1u, 100000u);
    spec.speckles = 20;
    TempDir dir;
    const Map map = reorient::read_ros_grid(reorient::testing::write_warehouse(spec, dir.path(), "warehouse"));
    RC_ASSERT(map.speckle_blobs == 20u);
    const MapSymmetry s = reorient::analyze(map, AnalyzeParams{1.2 * spec.resolution});
    RC_ASSERT(s.group.order() == 2);
    RC_ASSERT(s.group.mirror_axes().empty());
    RC_ASSERT(s.residual <= 1.2 * spec.resolution);
    RC_ASSERT(s.group.center().norm() < 0.2 * spec.resolution);
  });
}

TEST_CASE("a hall with walls thinner than the tolerance keeps its group beside unexplored space", "[analyze][grid]") {
  // 10 m square, walls two cells thick, everything outside never observed: every wall cell is within
  // ε = 3 cells of unknown, yet each matches its twin — unknown only excuses a sample that misses.
  cv::Mat img(220, 220, CV_8UC1, cv::Scalar(205));
  img(cv::Rect(10, 10, 200, 200)).setTo(0);
  img(cv::Rect(12, 12, 196, 196)).setTo(254);
  TempDir dir;
  const Map map = reorient::read_ros_grid(write_grid(dir, img, "resolution: 0.05\norigin: [-5.5, -5.5, 0]\nnegate: 0\n"
                                                                "occupied_thresh: 0.65\nfree_thresh: 0.196\n"));
  const MapSymmetry s = reorient::analyze(map, AnalyzeParams{0.15});
  CHECK(s.group.order() == 4);
  CHECK(s.group.mirror_axes().size() == 4);
  CHECK(s.group.center().norm() < 0.01);
  CHECK(s.unknown_fraction == 0);
  // A door in one wall: the quarter turns now miss there, and the unknown beyond excuses nothing,
  // because the door's twins are walls.
  img(cv::Rect(100, 10, 20, 2)).setTo(254);
  TempDir door_dir;
  const MapSymmetry d = reorient::analyze(
      reorient::read_ros_grid(write_grid(door_dir, img, "resolution: 0.05\norigin: [-5.5, -5.5, 0]\nnegate: 0\n"
                                                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")),
      AnalyzeParams{0.15});
  CHECK(d.group.order() == 1);
}

TEST_CASE("a rotation miss is listed only when it is closer than its turn moves the map", "[analyze]") {
  // A 60-gon of radius 3 m with one vertex pushed out by 0.3 m nearly has every order up to 64 (each
  // misses by the pushed vertex), while a hexagon with a notch in one corner has only the half turn
  // as a meaningful miss: a turn by 2π/n moves its corners by about 2ρ·sin(π/n), which is all a
  // high-order "miss" would say.
  std::string polygon = "POLYGON ((";
  for (int k = 0; k <= 60; ++k) {
    const double r = k % 60 == 7 ? 3.3 : 3.0, a = 2 * reorient::pi_v<double> * k / 60;
    polygon += (k ? ", " : "") + std::to_string(r * std::cos(a)) + " " + std::to_string(r * std::sin(a));
  }
  polygon += "))";
  const MapSymmetry round = reorient::analyze(reorient::read_wkt(polygon), AnalyzeParams{0.1});
  CHECK(round.group.order() == 1);
  REQUIRE(round.nearest_misses.size() >= 30);
  for (const auto& m : round.nearest_misses)
    if (m.kind == reorient::NearestMiss::Kind::rotation) {
      CHECK(m.residual > 0.1);
      CHECK(m.residual < 0.35);
    }
  const MapSymmetry notched = reorient::analyze(
      reorient::read_wkt("POLYGON ((3 0, 1.5 2.598, -1.5 2.598, -3 0, -1.5 -2.598, 1.5 -2.598, 2.4 -1.1, 2.7 -0.9, 3 0))"),
      AnalyzeParams{0.05});
  for (const auto& m : notched.nearest_misses)
    if (m.kind == reorient::NearestMiss::Kind::rotation) CHECK(m.order <= 6);
}

TEST_CASE("the analysis of a large map is the same on every run", "[analyze]") {
  // Big enough that its residuals are shared among threads in many stretches.
  reorient::testing::WedgeSpec spec;
  spec.n = 5;
  spec.seed = 3;
  spec.points = 600;
  spec.segments = 600;
  spec.labels = 2;
  spec.radius = 10;
  spec.segment_length = 0.05;
  Map map = reorient::testing::replicated_wedge(spec);
  map.elements[3].vertices[0] += Eigen::Vector2d(0.004, 0.003);  // a defect that the residual must find
  const MapSymmetry a = reorient::analyze(map, AnalyzeParams{0.01});
  for (int run = 0; run < 3; ++run) {
    const MapSymmetry b = reorient::analyze(map, AnalyzeParams{0.01});
    REQUIRE(a.group.order() == 5);
    CHECK(b.group.order() == a.group.order());
    CHECK(b.group.center().x() == a.group.center().x());
    CHECK(b.group.center().y() == a.group.center().y());
    CHECK(b.residual == a.residual);
    CHECK(b.nearest_misses.size() == a.nearest_misses.size());
  }
  CHECK(a.residual > 0.001);
}
