// The map model: adding elements, validation naming the broken element, the bounding box and rigid
// transforms of a map.

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "reader_support.hpp"
#include "reorient/error.hpp"
#include "reorient/map/map.hpp"

using Catch::Matchers::Contains;
using reorient::Map;
using reorient::MapElement;
using reorient::testing::input_error;
using reorient::testing::near;
using Kind = reorient::MapElement::Kind;
using V2 = Eigen::Vector2d;

namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

TEST_CASE("Map add functions append elements of the right kind", "[readers]") {
  Map map;
  map.add_point({1, 2}, "goal", "here");
  map.add_polyline({{0, 0}, {1, 0}}, "line");
  map.add_polygon({{{0, 0}, {1, 0}, {0, 1}}, {}}, "room", "there");
  REQUIRE(map.size() == 3);
  CHECK(map.elements[0].kind == Kind::Point);
  CHECK(map.elements[0].vertices == std::vector<V2>{{1, 2}});
  CHECK(map.elements[0].label == "goal");
  CHECK(map.elements[0].source == "here");
  CHECK(map.elements[1].kind == Kind::Polyline);
  CHECK(map.elements[1].vertices.size() == 2);
  CHECK(map.elements[1].source.empty());
  CHECK(map.elements[2].kind == Kind::Polygon);
  CHECK(map.elements[2].polygon.outer.size() == 3);
  CHECK(map.elements[2].label == "room");
  CHECK_NOTHROW(reorient::validate(map));
}

TEST_CASE("validate rejects broken elements and names them", "[readers]") {
  Map map;
  map.source = "m";
  SECTION("non-finite point") {
    map.add_point({std::nan(""), 0}, "p", "a.wkt:4");
    CHECK_THAT(input_error([&] { reorient::validate(map); }), Contains("a.wkt:4") && Contains("non-finite"));
  }
  SECTION("polyline of one distinct vertex") {
    map.add_polyline({{1, 1}, {1, 1}}, "l");
    CHECK_THAT(input_error([&] { reorient::validate(map); }), Contains("m: element 0") && Contains("polyline"));
  }
  SECTION("ring of two distinct vertices") {
    map.add_point({0, 0}, "p");
    map.add_polygon({{{0, 0}, {1, 0}, {0, 0}}, {}}, "r", "f: feature 2");
    CHECK_THAT(input_error([&] { reorient::validate(map); }), Contains("f: feature 2") && Contains("outer ring"));
  }
  SECTION("degenerate hole") {
    map.add_polygon({{{0, 0}, {4, 0}, {0, 4}}, {{{1, 1}, {2, 1}}}}, "r", "src");
    CHECK_THAT(input_error([&] { reorient::validate(map); }), Contains("src") && Contains("hole 0"));
  }
  SECTION("point with two vertices") {
    MapElement e;
    e.vertices = {{0, 0}, {1, 1}};
    map.elements.push_back(e);
    CHECK_THAT(input_error([&] { reorient::validate(map); }), Contains("element 0") && Contains("expected 1"));
  }
}

TEST_CASE("bounding_box covers every vertex and rejects an empty map", "[readers]") {
  Map map;
  CHECK_THROWS_AS(reorient::bounding_box(map), reorient::InvalidArgument);
  map.add_point({3, -1}, "p");
  map.add_polyline({{-2, 0}, {0, 5}}, "l");
  map.add_polygon({{{0, 0}, {1, 0}, {0, 1}}, {{{0.1, 0.1}, {0.2, 0.1}, {0.1, -7}}}}, "r");
  const auto [lo, hi] = reorient::bounding_box(map);
  CHECK(lo == V2(-2, -7));
  CHECK(hi == V2(3, 5));
}

TEST_CASE("transformed applies x -> R(angle) x + t to every vertex", "[readers]") {
  Map map;
  map.source = "s";
  map.resolution = 0.05;
  map.add_point({1, 0}, "p", "src");
  map.add_polyline({{0, 1}, {2, 0}}, "l");
  map.add_polygon({{{1, 0}, {0, 1}, {0, 0}}, {{{0.5, 0}, {0, 0.5}, {0.1, 0.1}}}}, "r");
  const Map out = reorient::transformed(map, kPi / 2, V2(10, 20));
  REQUIRE(out.size() == 3);
  CHECK(out.source == "s");
  CHECK(out.resolution == 0.05);
  CHECK(out.elements[0].label == "p");
  CHECK(out.elements[0].source == "src");
  CHECK(near(out.elements[0].vertices[0], {10, 21}));
  CHECK(near(out.elements[1].vertices[0], {9, 20}));
  CHECK(near(out.elements[1].vertices[1], {10, 22}));
  CHECK(near(out.elements[2].polygon.outer[1], {9, 20}));
  CHECK(near(out.elements[2].polygon.holes[0][0], {10, 20.5}));
  CHECK_THROWS_AS(reorient::transformed(map, std::nan(""), V2(0, 0)), reorient::InvalidArgument);
  CHECK_THROWS_AS(reorient::transformed(map, 0, V2(INFINITY, 0)), reorient::InvalidArgument);
}
