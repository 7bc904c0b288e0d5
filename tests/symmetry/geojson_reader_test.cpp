// The GeoJSON reader: known answers for every geometry type and label rule, errors naming source, feature
// index and JSON path, the nesting limit and hostile input.

#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include <Eigen/Core>

#include "reader_support.hpp"
#include "reorient/map/map.hpp"
#include "reorient/map/readers.hpp"

using Catch::Matchers::Contains;
using reorient::Map;
using reorient::testing::input_error;
using Kind = reorient::MapElement::Kind;
using V2 = Eigen::Vector2d;

namespace {

std::string geojson_error(const std::string& text) {
  return input_error([&] { reorient::read_geojson(text, "g.geojson"); });
}

std::string collection(const std::string& features) {
  return R"({"type": "FeatureCollection", "features": [)" + features + "]}";
}

std::string feature(const std::string& geometry, const std::string& properties = "null") {
  return R"({"type": "Feature", "properties": )" + properties + R"(, "geometry": )" + geometry + "}";
}

}  // namespace

TEST_CASE("GeoJSON Point and MultiPoint with labels from properties", "[readers]") {
  const Map map = reorient::read_geojson(
      collection(feature(R"({"type": "Point", "coordinates": [1, 2]})", R"({"label": "goal", "id": 7})") + "," +
                 feature(R"({"type": "MultiPoint", "coordinates": [[3, 4], [5.5, -6, 100]]})") + "," +
                 feature(R"({"type": "Point", "coordinates": [7, 8]})", R"({"name": "no label"})") + "," +
                 R"({"type": "Feature", "geometry": {"type": "Point", "coordinates": [9, 10]}})"),
      "field.geojson");
  CHECK(map.source == "field.geojson");
  REQUIRE(map.size() == 5);
  CHECK(map.elements[0].label == "goal");
  CHECK(map.elements[0].vertices == std::vector<V2>{{1, 2}});
  CHECK(map.elements[0].source == "field.geojson: feature 0");
  CHECK(map.elements[1].label == "point");
  CHECK(map.elements[1].vertices == std::vector<V2>{{3, 4}});
  CHECK(map.elements[2].vertices == std::vector<V2>{{5.5, -6}});
  CHECK(map.elements[2].source == "field.geojson: feature 1");
  CHECK(map.elements[3].label == "point");
  CHECK(map.elements[4].source == "field.geojson: feature 3");
  for (const auto& e : map.elements) CHECK(e.kind == Kind::Point);
}

TEST_CASE("GeoJSON LineString and MultiLineString", "[readers]") {
  const Map map = reorient::read_geojson(collection(
      feature(R"({"type": "LineString", "coordinates": [[0, 0], [1, 0], [1, 1]]})", R"({"label": "fence"})") + "," +
      feature(R"({"type": "MultiLineString", "coordinates": [[[0, 0], [2, 2]], [], [[3, 3], [4, 4]]]})")));
  REQUIRE(map.size() == 3);
  CHECK(map.elements[0].kind == Kind::Polyline);
  CHECK(map.elements[0].label == "fence");
  CHECK(map.elements[0].vertices == std::vector<V2>{{0, 0}, {1, 0}, {1, 1}});
  CHECK(map.elements[1].label == "linestring");
  CHECK(map.elements[1].vertices == std::vector<V2>{{0, 0}, {2, 2}});
  CHECK(map.elements[2].vertices == std::vector<V2>{{3, 3}, {4, 4}});
  CHECK(map.elements[2].source == "<geojson>: feature 1");
}

TEST_CASE("GeoJSON Polygon and MultiPolygon keep holes and drop the closing position", "[readers]") {
  const Map map = reorient::read_geojson(collection(
      feature(R"({"type": "Polygon", "coordinates": [[[0,0],[10,0],[10,10],[0,10],[0,0]], [[1,1],[2,1],[2,2],[1,1]]]})",
              R"({"label": "room"})") +
      "," +
      feature(R"({"type": "MultiPolygon", "coordinates": [[[[0,0],[1,0],[1,1],[0,0]]], [],
                 [[[5,5],[9,5],[9,9],[5,5]], [[6,6],[7,6],[7,7],[6,6]], [[8,6],[8.5,6],[8.5,6.5],[8,6]]]]})")));
  REQUIRE(map.size() == 3);
  const auto& room = map.elements[0];
  CHECK(room.kind == Kind::Polygon);
  CHECK(room.label == "room");
  CHECK(room.polygon.outer == reorient::Ring{{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  REQUIRE(room.polygon.holes.size() == 1);
  CHECK(room.polygon.holes[0] == reorient::Ring{{1, 1}, {2, 1}, {2, 2}});
  CHECK(map.elements[1].label == "polygon");
  CHECK(map.elements[1].polygon.outer == reorient::Ring{{0, 0}, {1, 0}, {1, 1}});
  CHECK(map.elements[1].polygon.holes.empty());
  CHECK(map.elements[2].polygon.outer == reorient::Ring{{5, 5}, {9, 5}, {9, 9}});
  CHECK(map.elements[2].polygon.holes.size() == 2);
  CHECK(map.elements[2].source == "<geojson>: feature 1");
}

TEST_CASE("GeoJSON GeometryCollection null geometry single Feature and empty geometries", "[readers]") {
  SECTION("collection parts take the feature's label, or their kind's") {
    const Map map = reorient::read_geojson(collection(
        feature("null") + "," +
        feature(R"({"type": "GeometryCollection", "geometries": [
                   {"type": "Point", "coordinates": [1, 1]},
                   {"type": "GeometryCollection", "geometries": [{"type": "LineString", "coordinates": [[0,0],[1,1]]}]},
                   {"type": "Polygon", "coordinates": []}]})") +
        "," +
        feature(R"({"type": "GeometryCollection", "geometries": [{"type": "Point", "coordinates": [2, 2]}]})",
                R"({"label": "door"})")));
    REQUIRE(map.size() == 3);
    CHECK(map.elements[0].label == "point");
    CHECK(map.elements[0].source == "<geojson>: feature 1");
    CHECK(map.elements[1].label == "linestring");
    CHECK(map.elements[2].label == "door");
    CHECK(map.elements[2].source == "<geojson>: feature 2");
  }
  SECTION("a single Feature") {
    const Map map = reorient::read_geojson(feature(R"({"type": "Point", "coordinates": [1, 2, 3]})"), "one.json");
    REQUIRE(map.size() == 1);
    CHECK(map.elements[0].vertices[0] == V2(1, 2));
    CHECK(map.elements[0].source == "one.json: feature 0");
  }
  SECTION("large integers and other members are fine") {
    const Map map = reorient::read_geojson(
        R"({"type": "FeatureCollection", "bbox": [0, 0, 1, 1], "crs": null, "features": [
            {"type": "Feature", "id": "a",
             "geometry": {"type": "Point", "coordinates": [18446744073709551615, -9007199254740993]},
             "properties": {"label": "x", "label2": 3}}]})");
    REQUIRE(map.size() == 1);
    CHECK(map.elements[0].vertices[0].x() == Approx(1.8446744073709552e19));
  }
}

TEST_CASE("GeoJSON errors name source feature index and path", "[readers]") {
  const std::string point = R"({"type": "Point", "coordinates": [1, 2]})";
  SECTION("JSON syntax error") {
    CHECK_THAT(geojson_error(R"({"type": "FeatureCollection", "features": [)"),
               Contains("g.geojson: invalid JSON at byte 44"));
    CHECK_THAT(geojson_error(""), Contains("g.geojson: invalid JSON at byte"));
    CHECK_THAT(geojson_error("{\"type\": \"Feature\"} x"), Contains("g.geojson: invalid JSON at byte"));
  }
  SECTION("number overflow") {
    CHECK_THAT(geojson_error(collection(feature(R"({"type": "Point", "coordinates": [1e999, 0]})"))),
               Contains("g.geojson: invalid JSON") && Contains("1e999"));
  }
  SECTION("wrong top-level type") {
    CHECK_THAT(geojson_error(point), Contains("g.geojson: top-level 'type'") && Contains("\"Point\""));
    CHECK_THAT(geojson_error("[1, 2]"), Contains("g.geojson: expected a JSON object, found array"));
    CHECK_THAT(geojson_error(R"({"features": []})"), Contains("g.geojson: missing string key 'type'"));
    CHECK_THAT(geojson_error(R"({"type": "FeatureCollection", "features": {}})"),
               Contains("g.geojson: key 'features'"));
  }
  SECTION("no geometry at all") {
    CHECK_THAT(geojson_error(collection("")), Contains("g.geojson: no geometry found"));
    CHECK_THAT(geojson_error(collection(feature("null") + "," + feature("null"))),
               Contains("g.geojson: no geometry found"));
  }
  SECTION("feature that is not a Feature") {
    CHECK_THAT(geojson_error(collection(feature(point) + "," + point)), Contains("g.geojson: feature 1: type"));
    CHECK_THAT(geojson_error(collection("3")), Contains("g.geojson: feature 0: expected an object, found number"));
  }
  SECTION("feature without geometry key") {
    CHECK_THAT(geojson_error(collection(feature(point) + R"(, {"type": "Feature", "properties": {}})")),
               Contains("g.geojson: feature 1: missing key 'geometry'"));
  }
  SECTION("label not a string, or empty") {
    CHECK_THAT(geojson_error(collection(feature(point, R"({"label": 3})"))),
               Contains("g.geojson: feature 0: properties.label: must be a string, found number"));
    CHECK_THAT(geojson_error(collection(feature(point, R"({"label": null})"))),
               Contains("feature 0: properties.label"));
    CHECK_THAT(geojson_error(collection(feature(point, R"({"label": ""})"))), Contains("feature 0: properties.label"));
    CHECK_THAT(geojson_error(collection(feature(point, "[]"))), Contains("feature 0: properties"));
  }
  SECTION("coordinates not numbers") {
    CHECK_THAT(geojson_error(collection(feature(point) + "," +
                                        feature(R"({"type": "LineString", "coordinates": [[0, 0], ["1", 1]]})"))),
               Contains("g.geojson: feature 1: geometry.coordinates[1][0]: expected a number, found string"));
    CHECK_THAT(geojson_error(collection(feature(R"({"type": "Point", "coordinates": [1, 2, null]})"))),
               Contains("feature 0: geometry.coordinates[2]"));
    CHECK_THAT(geojson_error(collection(feature(R"({"type": "Point", "coordinates": "here"})"))),
               Contains("feature 0: geometry.coordinates: expected an array"));
    CHECK_THAT(geojson_error(collection(feature(R"({"type": "MultiLineString", "coordinates": 5})"))),
               Contains("feature 0: geometry.coordinates: expected an array"));
    CHECK_THAT(geojson_error(collection(feature(R"({"type": "MultiPolygon", "coordinates": [7]})"))),
               Contains("feature 0: geometry.coordinates[0]: expected an array"));
  }
  SECTION("position too short") {
    CHECK_THAT(geojson_error(collection(feature(R"({"type": "Point", "coordinates": [1]})"))),
               Contains("feature 0: geometry.coordinates: a position needs at least 2"));
  }
  SECTION("geometry problems") {
    CHECK_THAT(geojson_error(collection(feature(R"({"type": "Circle", "coordinates": [1, 2]})"))),
               Contains("feature 0: geometry.type: unknown geometry type \"Circle\""));
    CHECK_THAT(geojson_error(collection(feature(R"({"coordinates": [1, 2]})"))),
               Contains("feature 0: geometry: missing key 'type'"));
    CHECK_THAT(geojson_error(collection(feature(R"({"type": "Point"})"))),
               Contains("feature 0: geometry: missing key 'coordinates'"));
    CHECK_THAT(geojson_error(collection(feature(R"({"type": "GeometryCollection"})"))),
               Contains("feature 0: geometry: missing key 'geometries'"));
    CHECK_THAT(geojson_error(collection(feature("[1, 2]"))), Contains("feature 0: geometry: expected an object"));
    CHECK_THAT(geojson_error(collection(feature(R"({"type": "LineString", "coordinates": [[0, 0]]})"))),
               Contains("feature 0: geometry.coordinates: a LineString needs at least 2 distinct"));
  }
  SECTION("unclosed ring") {
    CHECK_THAT(geojson_error(collection(feature(
                   R"({"type": "Polygon", "coordinates": [[[0,0],[9,0],[9,9],[0,0]], [[1,1],[2,1],[2,2]]]})"))),
               Contains("g.geojson: feature 0: geometry.coordinates[1]: ring is not closed"));
  }
  SECTION("ring with 2 distinct vertices") {
    CHECK_THAT(geojson_error(collection(feature(R"({"type": "Polygon", "coordinates": [[[0,0],[1,0],[0,0]]]})"))),
               Contains("feature 0: geometry.coordinates[0]: ring has fewer than 3 distinct"));
  }
  SECTION("error inside a collection") {
    CHECK_THAT(geojson_error(collection(feature(R"({"type": "GeometryCollection", "geometries": [
                   {"type": "Point", "coordinates": [0, 0]},
                   {"type": "MultiPoint", "coordinates": [[0, 0], [true, 1]]}]})"))),
               Contains("feature 0: geometry.geometries[1].coordinates[1][0]"));
  }
}

TEST_CASE("GeoJSON nesting limit and hostile input", "[readers]") {
  auto nested = [](int depth) {
    std::string g = R"({"type": "Point", "coordinates": [1, 2]})";
    for (int i = 0; i < depth; ++i) g = R"({"type": "GeometryCollection", "geometries": [)" + g + "]}";
    return collection(feature(g));
  };
  CHECK(reorient::read_geojson(nested(32)).size() == 1);
  CHECK_THAT(geojson_error(nested(33)), Contains("feature 0: geometry") && Contains("nested deeper than 32"));
  CHECK_THAT(geojson_error(nested(100)), Contains("feature 0: geometry") && Contains("nested deeper than 32"));
  CHECK_THAT(geojson_error(std::string(1 << 20, '[')), Contains("g.geojson: invalid JSON at byte"));
  CHECK_THAT(geojson_error(std::string(1 << 20, '{')), Contains("g.geojson: invalid JSON at byte"));
  const std::string deep_properties = std::string(100000, '[') + std::string(100000, ']');
  CHECK(reorient::read_geojson(collection(feature(R"({"type": "Point", "coordinates": [1, 2]})",
                                                  R"({"deep": )" + deep_properties + "}")))
            .size() == 1);
  CHECK_THAT(geojson_error(collection(feature(R"({"type": "Point", "coordinates": )" + deep_properties + "}"))),
             Contains("feature 0: geometry.coordinates"));
  CHECK_THAT(geojson_error(std::string("{\"type\": \"\xff\"}")), Contains("g.geojson: invalid JSON"));
}
