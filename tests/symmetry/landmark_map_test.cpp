// landmark_map() on the bundled hexagonal arena: six pillar centroids and six inner wall corners where
// the geometry puts them, the floor the wall's hole; and its errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/map/landmarks.hpp"
#include "reorient/map/readers.hpp"

using namespace reorient;

namespace {
const std::string kArena = std::string(REORIENT_SOURCE_DIR) + "/examples/maps/hexagon_arena.geojson";
}

TEST_CASE("landmark_map: the hexagonal arena gives 6 pillars and 6 corners", "[landmark][map]") {
  const Map map = load_map(kArena);
  const LandmarkMap<double> lm = landmark_map(map);
  REQUIRE(lm.landmarks().size() == 12);
  REQUIRE(lm.class_names().size() == 2);
  CHECK(lm.class_names()[0] == "pillar");
  CHECK(lm.class_names()[1] == "corner");
  const Eigen::Vector2d c(1, 2);
  const double r_in = 5.0 - 0.2 / std::cos(pi_v<double> / 6);
  int pillars = 0, corners = 0;
  for (const auto& l : lm.landmarks()) {
    const double r = (l.position - c).norm();
    if (l.label == 0) {
      ++pillars;
      CHECK(std::abs(r - 3.0) < 1e-4);
    } else {
      ++corners;
      CHECK(std::abs(r - r_in) < 1e-4);
    }
  }
  CHECK(pillars == 6);
  CHECK(corners == 6);
  CHECK(lm.floor().size() == 6);
  CHECK(LandmarkMap<double>::signed_area(lm.floor()) > 0);
  CHECK(lm.contains(c));
  CHECK_FALSE(lm.contains(c + Eigen::Vector2d(4.9, 0)));
}

TEST_CASE("landmark_map: errors name the map and the label", "[landmark][map]") {
  const Map map = load_map(kArena);
  LandmarkMapOptions o;
  o.floor_label = "floor";
  CHECK_THROWS_WITH(landmark_map(map, o), Catch::Contains("no polygon labelled 'floor'"));
  o = LandmarkMapOptions();
  o.floor_label = "pillar";
  CHECK_THROWS_WITH(landmark_map(map, o), Catch::Contains("more than one polygon labelled 'pillar'"));
  o = LandmarkMapOptions();
  o.centroid_labels = {""};
  CHECK_THROWS_WITH(landmark_map(map, o), Catch::Contains("centroid_labels"));
}
