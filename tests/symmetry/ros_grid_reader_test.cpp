// The ROS map_server grid reader: wall contours placed in the world by origin and yaw, the negate,
// trinary, scale and raw modes, colour images, tiny contours, image paths, and errors naming the YAML
// file, the key or the image.

#include <catch2/catch.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "reader_support.hpp"
#include "reorient/map/analyze.hpp"
#include "reorient/map/map.hpp"
#include "reorient/map/readers.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using reorient::Map;
using reorient::MapElement;
using reorient::testing::input_error;
using reorient::testing::kGridKeys;
using reorient::testing::near;
using reorient::testing::TempDir;
using reorient::testing::write_grid;
using Kind = reorient::MapElement::Kind;
using V2 = Eigen::Vector2d;

namespace {

/// Every vertex of `ring` is near one of `corners` and every corner is hit.
bool same_corners(const reorient::Ring& ring, const std::vector<V2>& corners, double tol = 1e-9) {
  if (ring.size() != corners.size()) return false;
  for (const auto& c : corners) {
    bool hit = false;
    for (const auto& v : ring) hit = hit || near(v, c, tol);
    if (!hit) return false;
  }
  return true;
}

/// 20×20 free image with a wall ring on pixels 2..17 whose free interior is pixels 5..14.
cv::Mat square_ring(unsigned char wall, unsigned char free) {
  cv::Mat img(20, 20, CV_8UC1, cv::Scalar(free));
  img(cv::Rect(2, 2, 16, 16)).setTo(wall);
  img(cv::Rect(5, 5, 10, 10)).setTo(free);
  return img;
}

/// The square-ring grid at res 0.1 without yaw: wall pixel centres span 0.25..1.75, the hole's bordering
/// wall pixels lie at 0.45 and 1.55.
void check_square_ring(const Map& map, const std::function<V2(const V2&)>& to_world) {
  REQUIRE(map.size() == 1);
  const MapElement& e = map.elements[0];
  CHECK(e.kind == Kind::Polygon);
  CHECK(e.label == "wall");
  CHECK_THAT(e.source, Contains("contour"));
  CHECK(same_corners(e.polygon.outer, {to_world({0.25, 0.25}), to_world({1.75, 0.25}), to_world({1.75, 1.75}),
                                       to_world({0.25, 1.75})}));
  REQUIRE(e.polygon.holes.size() == 1);
  const auto& hole = e.polygon.holes[0];
  CHECK(hole.size() >= 4);
  // Each hole vertex lies on the square through the centres of the wall pixels bordering the hole,
  // i.e. within half a cell of the free interior [0.5, 1.5]².
  for (const auto& w : hole) {
    bool on_square = false;
    for (double side : {0.45, 1.55})
      for (int k = 0; k <= 11; ++k) {
        const double t = 0.45 + 0.1 * k;
        on_square = on_square || near(w, to_world({side, t})) || near(w, to_world({t, side}));
      }
    CHECK(on_square);
  }
  reorient::validate(map);
}

}  // namespace

TEST_CASE("ROS grid: a square wall ring with a hole", "[readers]") {
  TempDir dir;
  const std::string yaml = write_grid(dir, square_ring(0, 254));
  const Map map = reorient::read_ros_grid(yaml);
  CHECK(map.resolution == 0.1);
  CHECK(map.source == yaml);
  CHECK_THAT(map.elements.at(0).source, Contains(yaml + ": contour "));
  check_square_ring(map, [](const V2& p) { return p; });
}

TEST_CASE("ROS grid: origin offset and yaw = pi/2 place the grid in the world", "[readers]") {
  TempDir dir;
  const std::string yaml = write_grid(dir, square_ring(0, 254),
                                      "resolution: 0.1\norigin: [1.0, 2.0, 1.5707963267948966]\nnegate: 0\n"
                                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const Map map = reorient::read_ros_grid(yaml);
  check_square_ring(map, [](const V2& p) { return V2(1.0 - p.y(), 2.0 + p.x()); });
  const auto [lo, hi] = reorient::bounding_box(map);
  CHECK(lo.x() == Approx(-0.75));
  CHECK(lo.y() == Approx(2.25));
  CHECK(hi.x() == Approx(0.75));
  CHECK(hi.y() == Approx(3.75));
}

TEST_CASE("ROS grid: negate = 1 makes white occupied", "[readers]") {
  TempDir dir;
  const std::string yaml =
      write_grid(dir, square_ring(255, 0), "resolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n"
                                           "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  check_square_ring(reorient::read_ros_grid(yaml), [](const V2& p) { return p; });
}

TEST_CASE("ROS grid: trinary and scale thresholds leave unknown cells out", "[readers]") {
  // p = (255 - v) / 255: 0 → 1 (occupied), 89 → 0.651 (occupied), 90 → 0.647, 205 → 0.196 (unknown), 254 free.
  cv::Mat img(30, 30, CV_8UC1, cv::Scalar(254));
  img(cv::Rect(1, 1, 4, 4)).setTo(0);
  img(cv::Rect(10, 1, 4, 4)).setTo(89);
  img(cv::Rect(20, 1, 4, 4)).setTo(90);
  img(cv::Rect(1, 10, 28, 10)).setTo(205);
  std::string mode;
  SECTION("default mode") {}
  SECTION("trinary") { mode = "mode: trinary\n"; }
  SECTION("scale") { mode = "mode: scale\n"; }
  TempDir dir;
  const Map map = reorient::read_ros_grid(write_grid(dir, img, std::string(kGridKeys) + mode));
  REQUIRE(map.size() == 2);
  auto [lo, hi] = reorient::bounding_box(map);
  CHECK(lo.x() == Approx(0.15));
  CHECK(hi.x() == Approx(1.35));
  CHECK(lo.y() == Approx(2.55));
  CHECK(hi.y() == Approx(2.85));
  for (const auto& e : map.elements) {
    CHECK(e.kind == Kind::Polygon);
    CHECK(e.polygon.outer.size() == 4);
    CHECK(e.polygon.holes.empty());
  }
}

TEST_CASE("ROS grid: raw mode reads values as occupancy percent", "[readers]") {
  // occupied iff v ≤ 100 and v / 100 > occupied_thresh; v > 100 is unknown; negate is ignored (as nav2).
  cv::Mat img(10, 30, CV_8UC1, cv::Scalar(0));
  img(cv::Rect(1, 1, 3, 3)).setTo(100);
  img(cv::Rect(6, 1, 3, 3)).setTo(66);
  img(cv::Rect(11, 1, 3, 3)).setTo(65);
  img(cv::Rect(16, 1, 3, 3)).setTo(101);
  img(cv::Rect(21, 1, 3, 3)).setTo(255);
  std::string negate;
  SECTION("negate 0") { negate = "0"; }
  SECTION("negate 1") { negate = "1"; }
  TempDir dir;
  const std::string keys =
      "resolution: 1\norigin: [0, 0, 0]\nnegate: " + negate + "\noccupied_thresh: 0.65\nfree_thresh: 0.2\nmode: raw\n";
  const Map map = reorient::read_ros_grid(write_grid(dir, img, keys));
  REQUIRE(map.size() == 2);
  const auto [lo, hi] = reorient::bounding_box(map);
  CHECK(lo.x() == Approx(1.5));
  CHECK(hi.x() == Approx(8.5));
}

TEST_CASE("ROS grid: colour images use the channel mean and ignore alpha", "[readers]") {
  // Pure green has mean 85 (p = 0.67, occupied) but luminance 150 (p = 0.41): this tells the rules apart.
  cv::Mat bgr(10, 20, CV_8UC3, cv::Scalar(255, 255, 255));
  bgr(cv::Rect(1, 1, 3, 3)).setTo(cv::Scalar(0, 255, 0));
  bgr(cv::Rect(10, 1, 3, 3)).setTo(cv::Scalar(0, 0, 0));
  bgr(cv::Rect(15, 5, 3, 3)).setTo(cv::Scalar(200, 200, 200));
  TempDir dir;
  SECTION("BGR") {
    const Map map = reorient::read_ros_grid(write_grid(dir, bgr, kGridKeys, "map.png"));
    CHECK(map.size() == 2);
  }
  SECTION("BGRA with transparent pixels") {
    cv::Mat bgra;
    cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
    bgra(cv::Rect(0, 0, 20, 5)).forEach<cv::Vec4b>([](cv::Vec4b& px, const int*) { px[3] = 0; });
    const Map map = reorient::read_ros_grid(write_grid(dir, bgra, kGridKeys, "map.png"));
    CHECK(map.size() == 2);
  }
}

TEST_CASE("ROS grid: tiny contours become points and polylines while small blocks stay polygons", "[readers]") {
  cv::Mat img(10, 20, CV_8UC1, cv::Scalar(254));
  img.at<unsigned char>(4, 3) = 0;                 // single cell → Point
  img(cv::Rect(8, 2, 6, 1)).setTo(0);              // 1-cell-wide straight wall → Polyline
  img(cv::Rect(15, 6, 2, 2)).setTo(0);             // 2×2 block → square, not a diagonal
  TempDir dir;
  // Every cell kept: the single cell is a point, not speckle.
  const Map map = reorient::read_ros_grid(write_grid(dir, img, "resolution: 0.5\norigin: [-1, -2, 0]\nnegate: 0\n"
                                                               "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                                          reorient::GridReadParams{1});
  REQUIRE(map.size() == 3);
  auto to_world = [](double c, double r) { return V2(-1 + (c + 0.5) * 0.5, -2 + (10 - r - 0.5) * 0.5); };
  int points = 0, polylines = 0, polygons = 0;
  for (const auto& e : map.elements) {
    CHECK(e.label == "wall");
    if (e.kind == Kind::Point) {
      ++points;
      CHECK(near(e.vertices.at(0), to_world(3, 4)));
    } else if (e.kind == Kind::Polyline) {
      ++polylines;
      CHECK(e.vertices.size() == 2);
      CHECK(same_corners(e.vertices, {to_world(8, 2), to_world(13, 2)}));
    } else {
      ++polygons;
      CHECK(same_corners(e.polygon.outer, {to_world(15, 6), to_world(16, 6), to_world(16, 7), to_world(15, 7)}));
    }
  }
  CHECK(points == 1);
  CHECK(polylines == 1);
  CHECK(polygons == 1);
  reorient::validate(map);
}

TEST_CASE("ROS grid: blobs smaller than min_blob_cells are speckle, dropped and counted", "[readers]") {
  cv::Mat img = square_ring(0, 254);
  img.at<unsigned char>(0, 0) = 0;               // one isolated cell
  img(cv::Rect(18, 19, 2, 1)).setTo(0);          // two cells side by side
  img.at<unsigned char>(10, 10) = 0;             // one cell in the hall
  img(cv::Rect(9, 7, 2, 2)).setTo(0);            // a 2×2 pillar: 4 cells, kept
  TempDir dir;
  const std::string yaml = write_grid(dir, img);
  const Map map = reorient::read_ros_grid(yaml);
  CHECK(map.speckle_blobs == 3);
  CHECK(map.speckle_cells == 4);
  REQUIRE(map.size() == 2);  // the ring and the pillar
  const Map all = reorient::read_ros_grid(yaml, reorient::GridReadParams{1});
  CHECK(all.speckle_blobs == 0);
  CHECK(all.size() == 5);
  const Map coarse = reorient::read_ros_grid(yaml, reorient::GridReadParams{5});
  CHECK(coarse.speckle_blobs == 4);
  CHECK(coarse.size() == 1);
  // Nothing left is an error that says why; bad parameters name the field.
  cv::Mat dust(10, 10, CV_8UC1, cv::Scalar(254));
  dust.at<unsigned char>(5, 5) = 0;
  TempDir dust_dir;
  CHECK_THROWS_WITH(reorient::read_ros_grid(write_grid(dust_dir, dust)), Contains("min_blob_cells"));
  CHECK_THROWS_WITH(reorient::read_ros_grid(yaml, reorient::GridReadParams{0}), Contains("min_blob_cells"));
}

TEST_CASE("ROS grid: speckle does not break a square hall's symmetry", "[readers][analyze]") {
  // A 10 m square hall at 5 cm, walls 4 cells thick, and 80 isolated occupied cells of scan noise.
  cv::Mat img(220, 220, CV_8UC1, cv::Scalar(254));
  img(cv::Rect(10, 10, 200, 200)).setTo(0);
  img(cv::Rect(14, 14, 192, 192)).setTo(254);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cell(20, 199);
  for (int placed = 0; placed < 80;) {
    const int r = cell(rng), c = cell(rng);
    if (cv::countNonZero(img(cv::Rect(c - 1, r - 1, 3, 3)) != 254) > 0) continue;  // keep them isolated
    img.at<unsigned char>(r, c) = 0;
    ++placed;
  }
  TempDir dir;
  const std::string yaml = write_grid(dir, img, "resolution: 0.05\norigin: [-5.5, -5.5, 0]\nnegate: 0\n"
                                                "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const reorient::MapSymmetry kept = reorient::analyze(reorient::read_ros_grid(yaml, reorient::GridReadParams{1}),
                                                       reorient::AnalyzeParams{0.1});
  CHECK(kept.group.order() == 1);
  const Map cleaned = reorient::read_ros_grid(yaml);
  CHECK(cleaned.speckle_blobs == 80);
  const reorient::MapSymmetry s = reorient::analyze(cleaned, reorient::AnalyzeParams{0.1});
  CHECK(s.group.order() == 4);
  CHECK(s.group.mirror_axes().size() == 4);
}

TEST_CASE("ROS grid: unknown cells neither confirm nor refute a symmetry", "[readers][analyze]") {
  // A 10 m square hall at 5 cm whose north-east corner was never explored: its walls and the room in
  // front of them are unknown (205 in trinary), or — the same image read as if observed — free.
  const auto hall = [](unsigned char unexplored) {
    cv::Mat img(220, 220, CV_8UC1, cv::Scalar(254));
    img(cv::Rect(10, 10, 200, 200)).setTo(0);
    img(cv::Rect(14, 14, 192, 192)).setTo(254);
    img(cv::Rect(150, 0, 70, 70)).setTo(unexplored);
    return img;
  };
  const std::string keys = "resolution: 0.05\norigin: [-5.5, -5.5, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  TempDir unknown_dir, free_dir;
  const Map unknown = reorient::read_ros_grid(write_grid(unknown_dir, hall(205), keys));
  REQUIRE(unknown.unknown);
  CHECK(unknown.unknown->width == 220);
  CHECK(unknown.unknown->contains(V2(5.0, 5.0)));
  CHECK_FALSE(unknown.unknown->contains(V2(0.0, 0.0)));
  const reorient::MapSymmetry s = reorient::analyze(unknown, reorient::AnalyzeParams{0.1});
  CHECK(s.group.order() == 4);
  CHECK(s.group.mirror_axes().size() == 4);
  CHECK(s.unknown_fraction > 0.02);
  CHECK(s.unknown_fraction < 0.3);
  // Observed as free, the same corner is a gap in two walls: no quarter turn survives.
  const Map free = reorient::read_ros_grid(write_grid(free_dir, hall(254), keys));
  CHECK_FALSE(free.unknown);
  const reorient::MapSymmetry f = reorient::analyze(free, reorient::AnalyzeParams{0.1});
  CHECK(f.group.order() == 1);
  CHECK(f.unknown_fraction == 0);
  // The unknown cells move with the map.
  const Map moved = reorient::transformed(unknown, 0.7, V2(3, -2));
  CHECK(moved.unknown->contains(Eigen::Rotation2Dd(0.7) * V2(5.0, 5.0) + V2(3, -2)));
}

TEST_CASE("ROS grid: walls on the image border and image paths", "[readers]") {
  cv::Mat img(6, 8, CV_8UC1, cv::Scalar(0));
  img(cv::Rect(1, 1, 6, 4)).setTo(254);
  TempDir dir;
  SECTION("relative to the YAML folder, border cells closed") {
    fs::create_directories(dir.path() / "maps" / "img");
    REQUIRE(cv::imwrite((dir.path() / "maps" / "img" / "m.pgm").string(), img));
    const std::string yaml = dir.write("maps/m.yaml", std::string("image: img/m.pgm\n") + kGridKeys);
    const Map map = reorient::read_ros_grid(yaml);
    REQUIRE(map.size() == 1);
    CHECK(same_corners(map.elements[0].polygon.outer, {{0.05, 0.05}, {0.75, 0.05}, {0.75, 0.55}, {0.05, 0.55}}));
    CHECK(map.elements[0].polygon.holes.size() == 1);
  }
  SECTION("absolute") {
    const std::string image = (dir.path() / "abs.pgm").string();
    REQUIRE(cv::imwrite(image, img));
    fs::create_directories(dir.path() / "elsewhere");
    const std::string yaml = dir.write("elsewhere/m.yaml", "image: " + image + "\n" + kGridKeys);
    CHECK(reorient::read_ros_grid(yaml).size() == 1);
  }
}

TEST_CASE("ROS grid YAML errors name the file and the key", "[readers]") {
  TempDir dir;
  cv::Mat img(4, 4, CV_8UC1, cv::Scalar(0));
  REQUIRE(cv::imwrite((dir.path() / "map.pgm").string(), img));
  const std::string yaml_path = (dir.path() / "map.yaml").string();
  auto error_with = [&](const std::string& body) {
    dir.write("map.yaml", body);
    return input_error([&] { reorient::read_ros_grid(yaml_path); });
  };
  const std::vector<std::pair<std::string, std::string>> keys{
      {"image", "map.pgm"},     {"resolution", "0.1"},      {"origin", "[0.0, 0.0, 0.0]"},
      {"negate", "0"},          {"occupied_thresh", "0.65"}, {"free_thresh", "0.196"}};
  auto body_with = [&](const std::string& key, const std::optional<std::string>& value) {
    std::string body;
    for (const auto& [k, v] : keys) {
      if (k != key) body += k + ": " + v + "\n";
      else if (value) body += k + ": " + *value + "\n";
    }
    return body;
  };
  dir.write("map.yaml", body_with("none", std::nullopt));
  REQUIRE(reorient::read_ros_grid(yaml_path).size() == 1);

  SECTION("each key is required") {
    for (const auto& [k, v] : keys) {
      CAPTURE(k);
      CHECK_THAT(error_with(body_with(k, std::nullopt)), Contains(yaml_path + ": key '" + k + "': missing"));
    }
  }
  SECTION("null counts as missing") {
    CHECK_THAT(error_with(body_with("resolution", "~")), Contains(yaml_path + ": key 'resolution': missing"));
  }
  SECTION("resolution must be finite and positive") {
    for (const char* bad : {"0", "-0.05", ".nan", "nan", ".inf", "1e999", "abc", "0.1m", "[1]"}) {
      CAPTURE(bad);
      CHECK_THAT(error_with(body_with("resolution", bad)), Contains(yaml_path + ": key 'resolution': "));
    }
  }
  SECTION("origin must be 3 finite numbers") {
    for (const char* bad : {"[0, 0]", "[0, 0, 0, 0]", "[0, .nan, 0]", "[0, x, 0]", "0", "{x: 0}", "[0, ~, 0]"}) {
      CAPTURE(bad);
      CHECK_THAT(error_with(body_with("origin", bad)), Contains(yaml_path + ": key 'origin': "));
    }
  }
  SECTION("thresholds") {
    CHECK_THAT(error_with(body_with("free_thresh", "0.65")),
               Contains(yaml_path + ": key 'free_thresh': must be less than occupied_thresh"));
    CHECK_THAT(error_with(body_with("free_thresh", "0.9")), Contains("key 'free_thresh'"));
    CHECK_THAT(error_with(body_with("occupied_thresh", "1.5")), Contains("key 'occupied_thresh': must be in [0, 1]"));
    CHECK_THAT(error_with(body_with("free_thresh", "-0.1")), Contains("key 'free_thresh': must be in [0, 1]"));
  }
  SECTION("negate must be 0 or 1") {
    for (const char* bad : {"2", "-1", "0.5", "yes please", "[0]"}) {
      CAPTURE(bad);
      CHECK_THAT(error_with(body_with("negate", bad)), Contains(yaml_path + ": key 'negate': "));
    }
  }
  SECTION("mode") {
    CHECK_THAT(error_with(body_with("none", std::nullopt) + "mode: foo\n"),
               Contains(yaml_path + ": key 'mode': must be trinary, scale or raw, found 'foo'"));
  }
  SECTION("image must be a non-empty string") {
    CHECK_THAT(error_with(body_with("image", "[a, b]")), Contains(yaml_path + ": key 'image': "));
    CHECK_THAT(error_with(body_with("image", "''")), Contains(yaml_path + ": key 'image': must not be empty"));
  }
  SECTION("not YAML, or not a mapping") {
    CHECK_THAT(error_with("image: [unclosed\n"), Contains(yaml_path + ":") && Contains("invalid YAML"));
    CHECK_THAT(error_with(""), Contains(yaml_path + ": expected a mapping"));
    CHECK_THAT(error_with("- 1\n- 2\n"), Contains(yaml_path + ": expected a mapping"));
    CHECK_THAT(error_with(std::string(100000, '[')), Contains(yaml_path));
  }
}

TEST_CASE("ROS grid image errors name the image", "[readers]") {
  TempDir dir;
  SECTION("missing image") {
    const std::string yaml = dir.write("map.yaml", std::string("image: gone.pgm\n") + kGridKeys);
    CHECK_THAT(input_error([&] { reorient::read_ros_grid(yaml); }), Contains(yaml) && Contains("gone.pgm"));
  }
  SECTION("empty or corrupt image") {
    dir.write("empty.png", "");
    const std::string yaml = dir.write("map.yaml", std::string("image: empty.png\n") + kGridKeys);
    CHECK_THAT(input_error([&] { reorient::read_ros_grid(yaml); }), Contains(yaml) && Contains("empty.png"));
    dir.write("empty.png", "not an image at all");
    CHECK_THAT(input_error([&] { reorient::read_ros_grid(yaml); }), Contains(yaml) && Contains("empty.png"));
    dir.write("empty.png", "P5\n100000 100000\n255\n");
    CHECK_THAT(input_error([&] { reorient::read_ros_grid(yaml); }), Contains(yaml) && Contains("empty.png"));
  }
  SECTION("an image with no occupied cell") {
    const std::string yaml = write_grid(dir, cv::Mat(8, 8, CV_8UC1, cv::Scalar(254)));
    CHECK_THAT(input_error([&] { reorient::read_ros_grid(yaml); }),
               Contains(yaml + ": no occupied cells in ") && Contains("map.pgm"));
  }
  SECTION("only unknown cells") {
    const std::string yaml = write_grid(dir, cv::Mat(8, 8, CV_8UC1, cv::Scalar(205)));
    CHECK_THAT(input_error([&] { reorient::read_ros_grid(yaml); }), Contains("no occupied cells"));
  }
  SECTION("16-bit image") {
    const std::string yaml = write_grid(dir, cv::Mat(8, 8, CV_16UC1, cv::Scalar(0)), kGridKeys, "deep.png");
    CHECK_THAT(input_error([&] { reorient::read_ros_grid(yaml); }), Contains(yaml) && Contains("8-bit"));
  }
}

