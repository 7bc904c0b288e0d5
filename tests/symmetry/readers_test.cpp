// What all map readers share: load_map choosing the reader by extension, and a property that no input
// makes a reader do anything but return a valid map or throw InputError. Each reader's own cases are in
// wkt_reader_test.cpp, geojson_reader_test.cpp and ros_grid_reader_test.cpp, the map model's in
// map_model_test.cpp.

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "reader_support.hpp"
#include "reorient/error.hpp"
#include "reorient/map/map.hpp"
#include "reorient/map/readers.hpp"

using Catch::Matchers::Contains;
using reorient::InputError;
using reorient::Map;
using reorient::testing::input_error;
using reorient::testing::kGridKeys;
using reorient::testing::TempDir;
using reorient::testing::write_grid;
using V2 = Eigen::Vector2d;

TEST_CASE("load_map chooses the reader by extension", "[readers]") {
  TempDir dir;
  const std::string wkt = dir.write("room.WKT", "POINT (1 2)");
  const std::string geojson = dir.write(
      "field.geojson", R"({"type":"Feature","geometry":{"type":"Point","coordinates":[3,4]},"properties":null})");
  const std::string json = dir.write("field.json", R"({"type":"FeatureCollection","features":[
      {"type":"Feature","geometry":{"type":"Point","coordinates":[5,6]},"properties":{"label":"goal"}}]})");
  cv::Mat img(4, 4, CV_8UC1, cv::Scalar(254));
  img(cv::Rect(1, 1, 2, 2)).setTo(0);  // a 4-cell blob: above the speckle size
  const std::string yaml = write_grid(dir, img);
  const std::string yml = dir.write("map.yml", std::string("image: map.pgm\n") + kGridKeys);

  CHECK(reorient::load_map(wkt).elements.at(0).vertices.at(0) == V2(1, 2));
  CHECK(reorient::load_map(wkt).source == wkt);
  CHECK(reorient::load_map(geojson).elements.at(0).vertices.at(0) == V2(3, 4));
  CHECK(reorient::load_map(json).elements.at(0).label == "goal");
  CHECK(reorient::load_map(yaml).elements.at(0).label == "wall");
  CHECK(reorient::load_map(yml).resolution == 0.1);

  const std::string other = dir.write("map.txt", "POINT (1 2)");
  CHECK_THAT(input_error([&] { reorient::load_map(other); }), Contains(other) && Contains(".wkt") &&
                                                                   Contains(".geojson") && Contains(".yaml"));
  const std::string missing = (dir.path() / "nope.wkt").string();
  CHECK_THAT(input_error([&] { reorient::load_map(missing); }), Contains(missing));
  CHECK_THAT(input_error([&] { reorient::read_wkt_file(missing); }), Contains(missing));
  CHECK_THAT(input_error([&] { reorient::read_geojson_file(missing); }), Contains(missing));
  CHECK_THAT(input_error([&] { reorient::read_ros_grid((dir.path() / "nope.yaml").string()); }),
             Contains("nope.yaml"));
  CHECK_THAT(input_error([&] { reorient::load_map(dir.path().string() + "/"); }), Contains(dir.path().string()));
}

// Robustness: anything goes in, a valid map or InputError comes out.

namespace {

void check_contract(const std::function<Map(const std::string&)>& read, const std::string& text) {
  std::optional<Map> map;
  try {
    map = read(text);
  } catch (const InputError&) {
    return;
  }
  RC_ASSERT(!map->empty());
  reorient::validate(*map);  // an InputError here is a reader bug and fails the property
}

/// (operation, position as a fraction of the length in millionths, byte, snippet index).
using Mutation = std::tuple<int, int, char, std::size_t>;

/// Replaces, inserts or deletes a byte, or inserts a snippet that is meaningful to the format, so that
/// mutants reach past the tokenizer into the structural checks.
std::string mutate(std::string s, const std::vector<Mutation>& mutations, const std::vector<std::string>& snippets) {
  for (const auto& [op, where, byte, snippet] : mutations) {
    const auto at = static_cast<std::size_t>(static_cast<double>(where) / 1e6 * static_cast<double>(s.size()));
    if (op == 0 && at < s.size()) s[at] = byte;
    else if (op == 1) s.insert(s.begin() + static_cast<std::ptrdiff_t>(at), byte);
    else if (op == 2 && at < s.size()) s.erase(at, 1);
    else if (op == 3) s.insert(at, snippets[snippet % snippets.size()]);
  }
  return s;
}

// rc::gen::inRange and arbitrary scale with the size parameter; fixing the size keeps positions and bytes
// uniform while the number of mutations stays small, so that most mutants are near-valid.
std::vector<Mutation> mutations() {
  const int count = *rc::gen::inRange(1, 5);
  return *rc::gen::container<std::vector<Mutation>>(
      static_cast<std::size_t>(count),
      rc::gen::resize(100, rc::gen::tuple(rc::gen::inRange(0, 4), rc::gen::inRange(0, 1000001),
                                          rc::gen::arbitrary<char>(), rc::gen::inRange<std::size_t>(0, 64))));
}

const std::vector<std::string> kWktSnippets{"(", ")", ",", ";", " ", "\n", "#", " EMPTY", " Z", " 1", " 1 2", "-",
                                            "e9", "nan", "POINT (0 0)", "GEOMETRYCOLLECTION (", "0 0, ", "POLYGON"};
const std::vector<std::string> kJsonSnippets{"null", "[]", "{}", "[0,0]", "[[0,0],[1,1]]", ",", ":", "\"", "1e308",
                                             "-0", "\"type\"", "\"Point\"", "\"label\":", "true", "]", "}"};

const char* const kValidWkt =
    "# map\nPOINT (1 2); MULTIPOINT ((3 4), (5 6))\nLINESTRING (0 0, 1 1, 2 0)\n"
    "POLYGON ((0 0, 10 0, 10 10, 0 10, 0 0), (1 1, 2 1, 2 2, 1 1))\n"
    "GEOMETRYCOLLECTION (POINT (1 1), MULTIPOLYGON (((0 0, 1 0, 1 1, 0 0))), MULTILINESTRING ((0 0, 1 0)))";

const char* const kValidGeojson =
    R"({"type":"FeatureCollection","features":[)"
    R"({"type":"Feature","properties":{"label":"goal"},"geometry":{"type":"Point","coordinates":[1,2]}},)"
    R"({"type":"Feature","properties":null,"geometry":{"type":"Polygon","coordinates":[[[0,0],[4,0],[4,4],[0,0]]]}},)"
    R"({"type":"Feature","properties":{},"geometry":{"type":"GeometryCollection","geometries":[)"
    R"({"type":"LineString","coordinates":[[0,0],[1,1]]},{"type":"MultiPoint","coordinates":[[1,1],[2,2]]}]}}]})";

}  // namespace

TEST_CASE("Readers return a valid map or throw InputError on any input", "[readers][property]") {
  const auto wkt = [](const std::string& s) { return reorient::read_wkt(s, "fuzz.wkt"); };
  const auto geojson = [](const std::string& s) { return reorient::read_geojson(s, "fuzz.geojson"); };
  REQUIRE(wkt(kValidWkt).size() == 8);
  REQUIRE(geojson(kValidGeojson).size() == 5);

  rc::prop("WKT: random printable strings", [&] {
    check_contract(wkt, *rc::gen::container<std::string>(rc::gen::inRange<char>(32, 127)));
  });
  rc::prop("WKT: random token soups", [&] {
    const std::vector<std::string> vocabulary{
        "POINT", "MULTIPOINT", "LINESTRING", "MULTILINESTRING", "POLYGON", "MULTIPOLYGON", "GEOMETRYCOLLECTION",
        "EMPTY", "Z",          "M",          "ZM",              "(",       ")",            ",",
        ";",     "#",          "\n",         "0",               "1",       "-2.5",         "1e999",
        "nan",   "0 0",        "1 0",        "0 1",             "0 0 0"};
    const auto tokens = *rc::gen::container<std::vector<std::string>>(rc::gen::elementOf(vocabulary));
    std::string text = *rc::gen::elementOf(std::vector<std::string>(vocabulary.begin(), vocabulary.begin() + 7));
    for (const auto& t : tokens) text += " " + t;
    check_contract(wkt, text);
  });
  rc::prop("WKT: byte mutations of a valid file",
           [&] { check_contract(wkt, mutate(kValidWkt, mutations(), kWktSnippets)); });
  rc::prop("GeoJSON: random printable strings", [&] {
    check_contract(geojson, *rc::gen::container<std::string>(rc::gen::inRange<char>(32, 127)));
  });
  rc::prop("GeoJSON: byte mutations of a valid file",
           [&] { check_contract(geojson, mutate(kValidGeojson, mutations(), kJsonSnippets)); });
}
