// Hostile inputs the map readers once mishandled, each with the defect it showed, and the in-memory grid
// reader that the ROS fuzz target drives (tests/fuzz/, docs/map-formats.md "Robustness: fuzzing the readers").
// An input a fuzz target finds to break a reader's promise gets its case here.

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "reader_support.hpp"
#include "reorient/map/map.hpp"
#include "reorient/map/readers.hpp"

using Catch::Matchers::Contains;
using reorient::Map;
using reorient::testing::input_error;
using reorient::testing::kGridKeys;
using reorient::testing::TempDir;
using reorient::testing::write_grid;
using Kind = reorient::MapElement::Kind;

namespace {

const std::string kImageKey = "image: map.pgm\n";

std::string grid_error(const std::string& yaml, const std::string& image) {
  return input_error([&] { reorient::read_ros_grid_from_memory(yaml, image, "mem.yaml"); });
}

std::string encoded(const cv::Mat& image, const std::string& extension) {
  std::vector<unsigned char> bytes;
  REQUIRE(cv::imencode(extension, image, bytes));
  return std::string(bytes.begin(), bytes.end());
}

/// 20×20 free image with a wall ring on pixels 2..17, a 205 (unknown) patch and a single speckle cell.
cv::Mat ring_with_unknown_and_speckle() {
  cv::Mat img(20, 20, CV_8UC1, cv::Scalar(254));
  img(cv::Rect(2, 2, 16, 16)).setTo(0);
  img(cv::Rect(5, 5, 10, 10)).setTo(254);
  img(cv::Rect(6, 6, 3, 3)).setTo(205);
  img.at<unsigned char>(10, 10) = 0;
  return img;
}

/// A wall two cells thick with one-cell teeth on every other column on both sides; tooth i is
/// 2 + 2·ctz(i + 1) cells long, so that Douglas–Peucker's farthest point falls in the middle of every
/// segment: the simplification stays fast and keeps every tooth, about 5 vertices per tooth.
cv::Mat ruler_comb(int teeth) {
  const auto tooth = [](int i) {
    int zeros = 0;
    for (int v = i + 1; v % 2 == 0; v /= 2) ++zeros;
    return 2 + 2 * zeros;
  };
  int longest = 0;
  for (int i = 0; i < teeth; ++i) longest = std::max(longest, tooth(i));
  const int mid = longest + 2;
  cv::Mat img(2 * longest + 6, 2 * teeth, CV_8UC1, cv::Scalar(254));
  img.rowRange(mid, mid + 2).setTo(0);
  for (int i = 0; i < teeth; ++i) {
    img(cv::Rect(2 * i, mid - tooth(i), 1, tooth(i))).setTo(0);
    img(cv::Rect(2 * i, mid + 2, 1, tooth(i))).setTo(0);
  }
  return img;
}

}  // namespace

TEST_CASE("ROS grid from memory reads what the file reader reads", "[readers]") {
  TempDir dir;
  const std::string yaml_path =
      write_grid(dir, ring_with_unknown_and_speckle(), kGridKeys + std::string("mode: trinary\n"));
  std::ifstream yaml_in(yaml_path, std::ios::binary), image_in((dir.path() / "map.pgm").string(), std::ios::binary);
  const std::string yaml((std::istreambuf_iterator<char>(yaml_in)), std::istreambuf_iterator<char>());
  const std::string image((std::istreambuf_iterator<char>(image_in)), std::istreambuf_iterator<char>());

  const Map file = reorient::read_ros_grid(yaml_path);
  const Map memory = reorient::read_ros_grid_from_memory(yaml, image, "mem.yaml");
  CHECK(memory.source == "mem.yaml");
  CHECK(memory.resolution == file.resolution);
  CHECK(memory.speckle_blobs == 1);
  CHECK(memory.speckle_cells == file.speckle_cells);
  REQUIRE(memory.unknown);
  REQUIRE(file.unknown);
  CHECK(memory.unknown->cells == file.unknown->cells);
  REQUIRE(memory.size() == file.size());
  for (std::size_t i = 0; i < memory.size(); ++i) {
    const auto& m = memory.elements[i];
    const auto& f = file.elements[i];
    CHECK(m.kind == f.kind);
    CHECK(m.label == "wall");
    CHECK(m.polygon.outer == f.polygon.outer);
    CHECK(m.polygon.holes == f.polygon.holes);
    CHECK(m.source == "mem.yaml: contour " + f.source.substr(f.source.rfind(' ') + 1));
  }
  // The image key names the image in messages; it is still required.
  CHECK_THAT(grid_error(yaml, ""), Contains("mem.yaml: key 'image': cannot decode 'map.pgm'"));
  CHECK_THAT(grid_error(kGridKeys, image), Contains("mem.yaml: key 'image': missing"));
  CHECK_THAT(grid_error("image: [", image), Contains("mem.yaml:1:") && Contains("invalid YAML"));
  CHECK_THROWS_AS(reorient::read_ros_grid_from_memory(yaml, image, "mem.yaml", reorient::GridReadParams{0}),
                  reorient::InvalidArgument);
}

TEST_CASE("ROS grid: an image of more than 2^28 cells is refused from its header", "[readers]") {
  const std::string yaml = kImageKey + kGridKeys;
  // A header alone asks the decoder for width × height × channels bytes before any pixel is read.
  CHECK_THAT(grid_error(yaml, "P5\n16385 16384\n255\n"),
             Contains("mem.yaml: key 'image': 'map.pgm' is 16385 x 16384 cells; a grid may have at most 268435456"));
  CHECK_THAT(grid_error(yaml, "P6 # comment\n100000\t100000 255 "), Contains("'map.pgm' is 100000 x 100000 cells"));
  CHECK_THAT(grid_error(yaml, "P4\n99999999999999999999999 1\n"), Contains("is 1099511627776 x 1 cells"));
  // OpenCV swallows the byte after a number, here the '#', so it reads the "comment" as the height; the header
  // check read 10000 x 255 and let the decoder allocate 10^9 cells.
  CHECK_THAT(grid_error(yaml, "P5\n10000# 100000\n255\n"), Contains("'map.pgm' is 10000 x 100000 cells"));
  std::string png = encoded(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), ".png");
  const std::string size_40000 = {0, 0, '\x9c', '\x40', 0, 0, '\x9c', '\x40'};
  png.replace(16, 8, size_40000);
  CHECK_THAT(grid_error(yaml, png), Contains("'map.pgm' is 40000 x 40000 cells"));
  // At the limit the header passes and the truncated data fails to decode.
  CHECK_THAT(grid_error(yaml, "P5\n16384 16384\n255\n"), Contains("cannot decode 'map.pgm'"));
}

TEST_CASE("ROS grid: 16-bit images are refused from their header", "[readers]") {
  const std::string yaml = kImageKey + kGridKeys;
  const std::string not_8_bit = "mem.yaml: key 'image': 'map.pgm' is not an 8-bit image";
  CHECK_THAT(grid_error(yaml, "P5\n2 2\n65535\n" + std::string(8, '\0')), Contains(not_8_bit));
  CHECK_THAT(grid_error(yaml, encoded(cv::Mat(4, 4, CV_16UC1, cv::Scalar(0)), ".png")), Contains(not_8_bit));
}

TEST_CASE("ROS grid: only PNG and netpbm images reach a decoder", "[readers]") {
  const std::string yaml = kImageKey + kGridKeys;
  const std::string refused =
      "mem.yaml: key 'image': 'map.pgm' is neither a PNG nor a netpbm (PGM, PPM, PBM) image; map_server maps are PGM "
      "or PNG";
  // Not a netpbm header ("P8"), so OpenCV tried its other decoders, up to DICOM's, which found "DICM" at
  // offset 128 and aborted the process in an assert of its library (GDCM).
  const char dicom[] =
    "P8\x0a" "12 ://h 0\x00\x10://\x01\x00\x00://thr"
    "sh: : 0h:#?RGBEDICM\x01\x00" "DICM\x00"
    "\x00\x00\x00" "DTEesh: 0free_thr\xc6\xd4" "4>\x8d\x8b"
    "\x88\xef" "CM\x00\x00" "DTEesh: 0free_thresh"
    ": 0DICM: 0free_thresh: 0DI"
    "CM";
  CHECK_THAT(grid_error(yaml, std::string(dicom, sizeof dicom - 1)), Contains(refused));
  // OpenCV takes "P1" to "P6" for netpbm only with a whitespace after them.
  CHECK_THAT(grid_error(yaml, "P5x 2 2 255\n" + std::string(4, '\0')), Contains(refused));
  CHECK_THAT(grid_error(yaml, "PF\n2 2\n-1.0\n" + std::string(48, '\0')), Contains(refused));
  CHECK_THAT(grid_error(yaml, "P7\nWIDTH 2\nHEIGHT 2\nDEPTH 1\nMAXVAL 255\nENDHDR\n" + std::string(4, '\0')),
             Contains(refused));
  cv::Mat img(8, 8, CV_8UC1, cv::Scalar(254));
  img(cv::Rect(2, 2, 4, 4)).setTo(0);
  for (const char* extension : {".bmp", ".jpg", ".tiff"}) {
    CAPTURE(extension);
    CHECK_THAT(grid_error(yaml, encoded(img, extension)), Contains(refused));
  }
  cv::Mat colour;
  cv::merge(std::vector<cv::Mat>{img, img, img}, colour);
  for (const auto& [extension, image] : {std::pair<const char*, cv::Mat>{".pgm", img}, {".pbm", img}, {".png", img},
                                         {".ppm", colour}, {".png", colour}}) {
    CAPTURE(extension, image.channels());
    CHECK(reorient::read_ros_grid_from_memory(yaml, encoded(image, extension), "mem.yaml").size() == 1);
  }
  std::vector<unsigned char> ascii;
  REQUIRE(cv::imencode(".pgm", img, ascii, {cv::IMWRITE_PXM_BINARY, 0}));
  CHECK(reorient::read_ros_grid_from_memory(yaml, std::string(ascii.begin(), ascii.end()), "mem.yaml").size() == 1);
}

TEST_CASE("ROS grid: cells without finite, distinguishable world coordinates are refused", "[readers]") {
  cv::Mat img(20, 20, CV_8UC1, cv::Scalar(254));
  img(cv::Rect(2, 2, 16, 16)).setTo(0);
  const std::string image = encoded(img, ".pgm");
  const auto keys = [](const std::string& resolution, const std::string& origin) {
    return kImageKey + "resolution: " + resolution + "\norigin: " + origin +
           "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  };
  // These returned maps with infinite vertices, which failed validate().
  const std::string infinite =
      "mem.yaml: keys 'origin' and 'resolution': the 20 x 20 cells of the image do not all have finite world "
      "coordinates";
  CHECK_THAT(grid_error(keys("1e308", "[0, 0, 0]"), image), Contains(infinite));
  CHECK_THAT(grid_error(keys("1e307", "[0, 1.7e308, 0]"), image), Contains(infinite));
  // This collapsed the wall ring into a single point without a word.
  CHECK_THAT(grid_error(keys("0.05", "[1e20, 0, 0]"), image),
             Contains("mem.yaml: key 'resolution': cells of 0.05 m cannot be told apart at coordinates as large as "
                      "1e+20"));
  CHECK_THAT(grid_error(keys("1e-300", "[1e-10, 0, 0]"), image), Contains("key 'resolution': cells of 1e-300 m"));
  // Real maps keep working: UTM coordinates at 5 cm, and a tiny grid at the origin.
  for (const auto& [resolution, origin] : {std::pair<std::string, std::string>{"0.05", "[500000, 5000000, 0.3]"},
                                           {"1e-300", "[0, 0, 0]"}}) {
    CAPTURE(resolution, origin);
    const Map map = reorient::read_ros_grid_from_memory(keys(resolution, origin), image, "mem.yaml");
    REQUIRE(map.size() == 1);
    CHECK(map.elements[0].kind == Kind::Polygon);
    CHECK(map.elements[0].polygon.outer.size() == 4);
    reorient::validate(map);
  }
}

TEST_CASE("ROS grid: a long jagged wall is read in linear time", "[readers]") {
  // 131072 × 74 cells, a 24 KB PNG: telling points, polylines and rings apart compared every vertex of the
  // simplified ring with every other, 57 s in a release build; now well under a second.
  const cv::Mat comb = ruler_comb(65536);
  const auto start = std::chrono::steady_clock::now();
  const Map map = reorient::read_ros_grid_from_memory("image: comb.png\n" + std::string(kGridKeys),
                                                      encoded(comb, ".png"), "comb.yaml");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  REQUIRE(map.size() == 1);
  CHECK(map.elements[0].polygon.outer.size() > 300000);  // every tooth survives the simplification
  CHECK(seconds < 10);
}
