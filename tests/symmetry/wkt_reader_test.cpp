// The WKT reader: known answers for every geometry type, separators, comments and extra ordinates, errors
// naming source, line and column, and hostile input.

#include <catch2/catch.hpp>

#include <cstddef>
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

std::string wkt_error(const std::string& text) {
  return input_error([&] { reorient::read_wkt(text, "t.wkt"); });
}

}  // namespace

TEST_CASE("WKT POINT and MULTIPOINT in both spellings", "[readers]") {
  const Map map = reorient::read_wkt("POINT (1 2)\nMULTIPOINT (3 4, 5 6)\nMULTIPOINT ((7 8), (9 -10.5))", "p.wkt");
  CHECK(map.source == "p.wkt");
  CHECK(map.resolution == 0);
  REQUIRE(map.size() == 5);
  const std::vector<V2> expected{{1, 2}, {3, 4}, {5, 6}, {7, 8}, {9, -10.5}};
  for (std::size_t i = 0; i < 5; ++i) {
    CHECK(map.elements[i].kind == Kind::Point);
    CHECK(map.elements[i].label == "point");
    CHECK(map.elements[i].vertices == std::vector<V2>{expected[i]});
  }
  CHECK(map.elements[0].source == "p.wkt:1");
  CHECK(map.elements[2].source == "p.wkt:2");
  CHECK(map.elements[4].source == "p.wkt:3");
}

TEST_CASE("WKT LINESTRING and MULTILINESTRING", "[readers]") {
  const Map map =
      reorient::read_wkt("LINESTRING (0 0, 1 0, 1 1)\nMULTILINESTRING ((0 0, 2 2), EMPTY, (3 3, 4 4, 5 3))");
  REQUIRE(map.size() == 3);
  for (const auto& e : map.elements) {
    CHECK(e.kind == Kind::Polyline);
    CHECK(e.label == "linestring");
  }
  CHECK(map.elements[0].vertices == std::vector<V2>{{0, 0}, {1, 0}, {1, 1}});
  CHECK(map.elements[1].vertices == std::vector<V2>{{0, 0}, {2, 2}});
  CHECK(map.elements[2].vertices == std::vector<V2>{{3, 3}, {4, 4}, {5, 3}});
  CHECK(map.elements[0].source == "<wkt>:1");
}

TEST_CASE("WKT POLYGON has the outer ring first then holes and drops the closing vertex", "[readers]") {
  const Map map = reorient::read_wkt(
      "POLYGON ((0 0, 10 0, 10 10, 0 10, 0 0), (1 1, 2 1, 2 2, 1 1), (5 5, 6 5, 6 6, 5 5))", "room.wkt");
  REQUIRE(map.size() == 1);
  const auto& e = map.elements[0];
  CHECK(e.kind == Kind::Polygon);
  CHECK(e.label == "polygon");
  CHECK(e.polygon.outer == reorient::Ring{{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  REQUIRE(e.polygon.holes.size() == 2);
  CHECK(e.polygon.holes[0] == reorient::Ring{{1, 1}, {2, 1}, {2, 2}});
  CHECK(e.polygon.holes[1] == reorient::Ring{{5, 5}, {6, 5}, {6, 6}});
  CHECK(e.source == "room.wkt:1");
}

TEST_CASE("WKT MULTIPOLYGON", "[readers]") {
  const Map map = reorient::read_wkt(
      "MULTIPOLYGON (((0 0, 1 0, 1 1, 0 0)), EMPTY,\n ((5 5, 9 5, 9 9, 5 9, 5 5), (6 6, 7 6, 7 7, 6 6)))");
  REQUIRE(map.size() == 2);
  CHECK(map.elements[0].polygon.outer == reorient::Ring{{0, 0}, {1, 0}, {1, 1}});
  CHECK(map.elements[0].polygon.holes.empty());
  CHECK(map.elements[1].polygon.outer == reorient::Ring{{5, 5}, {9, 5}, {9, 9}, {5, 9}});
  REQUIRE(map.elements[1].polygon.holes.size() == 1);
  CHECK(map.elements[1].polygon.holes[0] == reorient::Ring{{6, 6}, {7, 6}, {7, 7}});
  CHECK(map.elements[0].source == "<wkt>:1");
  CHECK(map.elements[1].source == "<wkt>:2");
  CHECK(map.elements[1].label == "polygon");
}

TEST_CASE("WKT GEOMETRYCOLLECTION parts keep their kind's label and EMPTY is skipped", "[readers]") {
  const Map map = reorient::read_wkt(
      "GEOMETRYCOLLECTION (POINT (1 1), POINT EMPTY,\n"
      "  GEOMETRYCOLLECTION (LINESTRING (0 0, 1 1), GEOMETRYCOLLECTION EMPTY),\n"
      "  POLYGON ((0 0, 1 0, 0 1, 0 0)), MULTIPOINT EMPTY)\n"
      "LINESTRING EMPTY; POLYGON EMPTY; MULTIPOLYGON EMPTY; MULTILINESTRING EMPTY",
      "c.wkt");
  REQUIRE(map.size() == 3);
  CHECK(map.elements[0].label == "point");
  CHECK(map.elements[0].source == "c.wkt:1");
  CHECK(map.elements[1].label == "linestring");
  CHECK(map.elements[1].source == "c.wkt:2");
  CHECK(map.elements[2].label == "polygon");
  CHECK(map.elements[2].source == "c.wkt:3");
  CHECK(map.elements[2].polygon.outer == reorient::Ring{{0, 0}, {1, 0}, {0, 1}});
}

TEST_CASE("WKT separators comments case numbers and Z/M ordinates", "[readers]") {
  SECTION("separators and comments") {
    const Map map = reorient::read_wkt(
        "# a room\n;;point(1 2);POINT(3 4)   # trailing comment\n\n\tPoInT (+5 -6e1) ; ; # end", "s.wkt");
    REQUIRE(map.size() == 3);
    CHECK(map.elements[2].vertices[0] == V2(5, -60));
    CHECK(map.elements[2].source == "s.wkt:4");
  }
  SECTION("number syntax") {
    const Map map = reorient::read_wkt("LINESTRING (.5 -0.25, 1. 1e-3, -1E+2 0)");
    CHECK(map.elements[0].vertices == std::vector<V2>{{0.5, -0.25}, {1, 1e-3}, {-100, 0}});
  }
  SECTION("consistent extra ordinates are ignored") {
    const Map map = reorient::read_wkt(
        "POINT Z (1 2 3)\nLINESTRING (0 0 9, 1 1 9)\nPOLYGON ZM ((0 0 1 2, 1 0 1 2, 0 1 1 2, 0 0 1 2))\n"
        "POINT M (4 5 6)\nGEOMETRYCOLLECTION Z (POINT (1 1 1), POINT Z (2 2 2))");
    REQUIRE(map.size() == 6);
    CHECK(map.elements[0].vertices[0] == V2(1, 2));
    CHECK(map.elements[1].vertices == std::vector<V2>{{0, 0}, {1, 1}});
    CHECK(map.elements[2].polygon.outer == reorient::Ring{{0, 0}, {1, 0}, {0, 1}});
    CHECK(map.elements[3].vertices[0] == V2(4, 5));
  }
  SECTION("a ring closed in 2-D but not in z is closed") {
    CHECK(reorient::read_wkt("POLYGON Z ((0 0 1, 1 0 1, 0 1 1, 0 0 2))").size() == 1);
  }
}

TEST_CASE("WKT errors name source line and column", "[readers]") {
  SECTION("empty input") { CHECK_THAT(wkt_error(""), Contains("t.wkt: no geometry found")); }
  SECTION("only comments, blanks and separators") {
    CHECK_THAT(wkt_error("# nothing\n   ;\n# here\n"), Contains("t.wkt: no geometry found"));
  }
  SECTION("only EMPTY geometries") {
    CHECK_THAT(wkt_error("POINT EMPTY\nGEOMETRYCOLLECTION (POLYGON EMPTY)"), Contains("t.wkt: no geometry found"));
  }
  SECTION("truncated geometry") {
    CHECK_THAT(wkt_error("LINESTRING (0 0, 1"), Contains("t.wkt:1:19:") && Contains("end of input"));
  }
  SECTION("truncated after a comma, on a later line") {
    CHECK_THAT(wkt_error("POINT (0 0)\nPOLYGON ((0 0, 1 0,"), Contains("t.wkt:2:20:") && Contains("end of input"));
  }
  SECTION("text where a separator belongs") {
    CHECK_THAT(wkt_error("\n\nLINESTRING (0 0, 1 1 x)"),
               Contains("t.wkt:3:22: expected ',' or ')' in LINESTRING, found 'x'"));
  }
  SECTION("unknown keyword") {
    CHECK_THAT(wkt_error("POINT (0 0)\n  TRIANGLE ((0 0, 1 0, 0 1, 0 0))"),
               Contains("t.wkt:2:3:") && Contains("unknown geometry type 'TRIANGLE'"));
  }
  SECTION("NaN coordinate") {
    CHECK_THAT(wkt_error("POINT (nan 1)"), Contains("t.wkt:1:8:") && Contains("non-finite"));
  }
  SECTION("infinite coordinate") {
    CHECK_THAT(wkt_error("POINT (1 -inf)"), Contains("t.wkt:1:10:") && Contains("non-finite"));
  }
  SECTION("overflowing coordinate") {
    CHECK_THAT(wkt_error("LINESTRING (0 0, 1e999 0)"), Contains("t.wkt:1:18:") && Contains("'1e999'"));
  }
  SECTION("malformed numbers") {
    CHECK_THAT(wkt_error("POINT (1-2 3)"), Contains("t.wkt:1:8:") && Contains("'1-2'"));
    CHECK_THAT(wkt_error("POINT (+-1 3)"), Contains("t.wkt:1:8:"));
    CHECK_THAT(wkt_error("POINT (0x10 3)"), Contains("t.wkt:1:8:"));
    CHECK_THAT(wkt_error("POINT (1 +)"), Contains("t.wkt:1:10:"));
  }
  SECTION("unclosed ring") {
    CHECK_THAT(wkt_error("POLYGON ((0 0, 1 0, 1 1, 0 1))"), Contains("t.wkt:1:10:") && Contains("not closed"));
  }
  SECTION("unclosed hole") {
    CHECK_THAT(wkt_error("POLYGON ((0 0, 9 0, 9 9, 0 0), (1 1, 2 1, 2 2))"),
               Contains("t.wkt:1:32:") && Contains("not closed"));
  }
  SECTION("ring with 2 distinct vertices") {
    CHECK_THAT(wkt_error("POLYGON ((0 0, 1 0, 0 0))"), Contains("t.wkt:1:10:") && Contains("3 distinct"));
  }
  SECTION("ring of a single vertex") {
    CHECK_THAT(wkt_error("POLYGON ((0 0))"), Contains("t.wkt:1:10:"));
  }
  SECTION("linestring of one vertex, or of one repeated vertex") {
    CHECK_THAT(wkt_error("LINESTRING (1 2)"), Contains("t.wkt:1:12:") && Contains("2 distinct"));
    CHECK_THAT(wkt_error("LINESTRING (1 2, 1 2)"), Contains("t.wkt:1:12:"));
  }
  SECTION("wrong number of ordinates") {
    CHECK_THAT(wkt_error("POINT (1)"), Contains("t.wkt:1:9:"));
    CHECK_THAT(wkt_error("POINT (1 2 3 4 5)"), Contains("t.wkt:1:16:"));
    CHECK_THAT(wkt_error("LINESTRING (0 0, 1 1 1)"), Contains("t.wkt:1:18:") && Contains("ordinates"));
    CHECK_THAT(wkt_error("POINT Z (1 2)"), Contains("t.wkt:1:10:") && Contains("ordinates"));
    CHECK_THAT(wkt_error("GEOMETRYCOLLECTION (POINT (1 2), POINT Z (1 2 3))"),
               Contains("t.wkt:1:40:") && Contains("ordinates"));
  }
  SECTION("missing parenthesis") {
    CHECK_THAT(wkt_error("POINT 1 2"), Contains("t.wkt:1:7: expected '(' in POINT, found '1'"));
    CHECK_THAT(wkt_error("POLYGON (0 0, 1 0, 0 1, 0 0)"), Contains("t.wkt:1:10:"));
  }
  SECTION("garbage after a geometry") {
    CHECK_THAT(wkt_error("POINT (1 2) )"), Contains("t.wkt:1:13:") && Contains("found ')'"));
    CHECK_THAT(wkt_error("POINT (1 2) junk"), Contains("t.wkt:1:13:") && Contains("'junk'"));
    CHECK_THAT(wkt_error("POINT (1 2), POINT (3 4)"), Contains("t.wkt:1:12:") && Contains("found ','"));
    CHECK_THAT(wkt_error("POINT (1 2))"), Contains("t.wkt:1:12:"));
  }
  SECTION("non-printable bytes are escaped in the message") {
    CHECK_THAT(wkt_error(std::string("POINT (1 \xff\x01)")), Contains("t.wkt:1:10:") && Contains("\\xff\\x01"));
  }
  SECTION("a huge token is shown shortened") {
    const std::string msg = wkt_error("POINT (" + std::string(100000, '7') + "x 1)");
    CHECK_THAT(msg, Contains("t.wkt:1:8:") && Contains("..."));
    CHECK(msg.size() < 200);
  }
}

TEST_CASE("WKT GEOMETRYCOLLECTION nesting is limited to 32 levels", "[readers]") {
  auto nested = [](int depth) {
    std::string s;
    for (int i = 0; i < depth; ++i) s += "GEOMETRYCOLLECTION (";
    s += "POINT (1 2)";
    for (int i = 0; i < depth; ++i) s += ")";
    return s;
  };
  CHECK(reorient::read_wkt(nested(32)).size() == 1);
  CHECK_THAT(wkt_error(nested(33)), Contains("t.wkt:1:641:") && Contains("32"));
  CHECK_THAT(wkt_error(nested(100)), Contains("t.wkt:1:641:") && Contains("nested deeper"));
}

TEST_CASE("WKT hostile input does not exhaust the stack", "[readers]") {
  const std::string parens(1 << 20, '(');
  CHECK_THAT(wkt_error(parens), Contains("t.wkt:1:1:") && Contains("found '('"));
  CHECK_THAT(wkt_error("MULTIPOLYGON " + parens), Contains("t.wkt:1:17:"));
  CHECK_THAT(wkt_error("GEOMETRYCOLLECTION " + parens), Contains("t.wkt:1:21:"));
  std::string collections;
  for (int i = 0; i < 50000; ++i) collections += "GEOMETRYCOLLECTION(";
  CHECK_THAT(wkt_error(collections), Contains("nested deeper"));
  CHECK_THAT(wkt_error(std::string(1 << 20, ')')), Contains("t.wkt:1:1:"));
  CHECK_THAT(wkt_error(std::string("POINT (1\0 2)", 12)), Contains("t.wkt:1:8:"));
}
