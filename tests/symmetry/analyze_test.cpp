// Known-answer tests of analyze(): hand-made maps whose symmetry group is known exactly.
#include <catch2/catch.hpp>

#include <cmath>

#include "map_builders.hpp"
#include "reorient/error.hpp"
#include "reorient/map/analyze.hpp"

using namespace reorient;
using reorient::testing::regular_polygon;

namespace {

Map polygon_room(int n, double r, double phase = 0, const Eigen::Vector2d& c = Eigen::Vector2d::Zero()) {
  Map m;
  m.add_polygon({regular_polygon(n, r, phase, c), {regular_polygon(n, 0.9 * r, phase, c)}}, "wall");
  return m;
}

/// Smallest angular distance between two axis directions (lines, so modulo π).
double axis_gap(double a, double b) { return std::abs(std::remainder(a - b, pi_v<double>)); }

}  // namespace

TEST_CASE("regular n-gon rooms have D_n for odd and even n up to 12", "[analyze]") {
  for (int n : {3, 4, 5, 6, 7, 9, 12}) {
    CAPTURE(n);
    const MapSymmetry s = analyze(polygon_room(n, 5.0, 0.3, Eigen::Vector2d(2, -1)));
    CHECK(s.group.order() == n);
    CHECK_FALSE(s.continuous);
    CHECK((s.group.center() - Eigen::Vector2d(2, -1)).norm() < 1e-6);
    REQUIRE(s.group.mirror_axes().size() == static_cast<std::size_t>(n));
    // Axes of D_n are spaced by π/n, one through a vertex.
    for (const auto& axis : s.group.mirror_axes()) {
      const double k = (axis.angle - 0.3) / (pi_v<double> / n);
      CHECK(std::abs(k - std::round(k)) < 1e-6);
    }
    CHECK(s.residual < 1e-6);
  }
}

TEST_CASE("a chiral map has rotations but no mirror axis", "[analyze]") {
  // A pinwheel: a square room with a hook on each wall, all turning the same way.
  Map m = polygon_room(4, 5.0);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Rotation2Dd r(pi_v<double> / 2 * k);
    m.add_polyline({r * Eigen::Vector2d(2.0, 0.5), r * Eigen::Vector2d(3.0, 0.5), r * Eigen::Vector2d(3.0, 1.2)}, "hook");
  }
  const MapSymmetry s = analyze(m);
  CHECK(s.group.order() == 4);
  CHECK(s.group.mirror_axes().empty());
}

TEST_CASE("labels break a symmetry that geometry alone has", "[analyze]") {
  Map m;
  for (const auto& p : regular_polygon(4, 3.0)) m.add_point(p, "goal");
  CHECK(analyze(m).group.order() == 4);
  m.elements[0].label = "blue_goal";
  const MapSymmetry s = analyze(m);
  CHECK(s.group.order() == 1);
  REQUIRE(s.group.mirror_axes().size() == 1);  // the diagonal through the unique landmark survives
  CHECK(axis_gap(s.group.mirror_axes()[0].angle, 0.0) < 1e-6);
}

TEST_CASE("a door gap in one wall of a square hall leaves only the mirror through the door", "[analyze]") {
  Map m;
  const double h = 4.0;
  m.add_polyline({{-h, -h}, {h, -h}, {h, h}, {-h, h}, {-h, -h}}, "wall");
  // Replace the bottom wall by two pieces with a 1 m gap centred on x = 0.
  m.elements.clear();
  m.add_polyline({{-0.5, -h}, {-h, -h}, {-h, h}, {h, h}, {h, -h}, {0.5, -h}}, "wall");
  const MapSymmetry s = analyze(m, AnalyzeParams{0.05});
  CHECK(s.group.order() == 1);
  REQUIRE(s.group.mirror_axes().size() == 1);
  CHECK(axis_gap(s.group.mirror_axes()[0].angle, pi_v<double> / 2) < 1e-6);
}

TEST_CASE("holes count: a hole off the centre breaks the rotation", "[analyze]") {
  Map m;
  const auto outer = regular_polygon(4, 5.0, pi_v<double> / 4);
  m.add_polygon({outer, {regular_polygon(4, 0.5, pi_v<double> / 4, Eigen::Vector2d(1.5, 1.5))}}, "floor");
  const MapSymmetry s = analyze(m);
  CHECK(s.group.order() == 1);
  CHECK(s.group.mirror_axes().size() == 1);  // the diagonal through the hole
  m.elements[0].polygon.holes.push_back(regular_polygon(4, 0.5, pi_v<double> / 4, Eigen::Vector2d(-1.5, -1.5)));
  CHECK(analyze(m).group.order() == 2);
}

TEST_CASE("continuous symmetry: discs, annuli and a single point are reported as such", "[analyze]") {
  Map disc;
  disc.add_polygon({regular_polygon(720, 4.0), {}}, "wall");
  const MapSymmetry s = analyze(disc);
  CHECK(s.continuous);
  CHECK(s.continuous_mirror);
  CHECK(s.group.order() == AnalyzeParams{}.max_order);

  Map annulus;
  annulus.add_polygon({regular_polygon(360, 4.0), {regular_polygon(360, 3.0)}}, "wall");
  CHECK(analyze(annulus).continuous);

  Map point;
  point.add_point(Eigen::Vector2d(3, 4), "post");
  const MapSymmetry p = analyze(point);
  CHECK(p.continuous);
  CHECK((p.group.center() - Eigen::Vector2d(3, 4)).norm() < 1e-9);
}

TEST_CASE("collinear points: the line is a mirror, and a centred set also has C_2", "[analyze]") {
  Map uneven;
  for (double x : {-2.0, 1.0, 3.5}) uneven.add_point(Eigen::Vector2d(x, 0.5 * x), "p");
  const MapSymmetry u = analyze(uneven);
  CHECK(u.group.order() == 1);
  REQUIRE(u.group.mirror_axes().size() == 1);
  CHECK(axis_gap(u.group.mirror_axes()[0].angle, std::atan(0.5)) < 1e-6);

  Map even;
  for (double x : {-2.0, -1.0, 1.0, 2.0}) even.add_point(Eigen::Vector2d(x, 0.5 * x), "p");
  const MapSymmetry e = analyze(even);
  CHECK(e.group.order() == 2);
  CHECK(e.group.mirror_axes().size() == 2);
}

TEST_CASE("degenerate input and bad parameters give clear errors", "[analyze]") {
  Map empty;
  empty.source = "nothing.wkt";
  CHECK_THROWS_WITH(analyze(empty), Catch::Contains("nothing.wkt") && Catch::Contains("no elements"));
  Map m = polygon_room(4, 2.0);
  CHECK_THROWS_WITH(analyze(m, AnalyzeParams{-1.0}), Catch::Contains("tolerance"));
  CHECK_THROWS_WITH(analyze(m, AnalyzeParams{std::nan("")}), Catch::Contains("tolerance"));
  // A tolerance as wide as the room (4 m across, 5.66 m diagonal) would let anything pass.
  CHECK_THROWS_WITH(analyze(m, AnalyzeParams{6.0}), Catch::Contains("not smaller than the map") && Catch::Contains("diagonal"));
  CHECK_NOTHROW(analyze(m, AnalyzeParams{5.0}));
  AnalyzeParams bad;
  bad.max_order = 1;
  CHECK_THROWS_WITH(analyze(m, bad), Catch::Contains("max_order"));
  Map nan_map;
  nan_map.add_point(Eigen::Vector2d(std::nan(""), 0), "p", "map.geojson: feature 0");
  CHECK_THROWS_AS(analyze(nan_map), InputError);
}

TEST_CASE("default tolerance follows the map size and the raster resolution", "[analyze]") {
  Map m = polygon_room(4, 5.0, pi_v<double> / 4);  // 7.07 m square → diagonal 10 m
  CHECK(default_tolerance(m) == Approx(0.05));
  m.resolution = 0.05;
  CHECK(default_tolerance(m) == Approx(0.1));
}
