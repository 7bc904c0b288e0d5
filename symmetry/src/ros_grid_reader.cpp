#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include "reorient/error.hpp"
#include "reorient/map/map.hpp"
#include "reorient/map/readers.hpp"
#include "reader_support.hpp"

namespace reorient {
namespace {

enum class Mode { Trinary, Scale, Raw };

struct GridMeta {
  std::string image;
  double resolution{0};
  Eigen::Vector3d origin{0, 0, 0};
  bool negate{false};
  double occupied_thresh{0};
  double free_thresh{0};
  Mode mode{Mode::Trinary};
};

std::string lower(std::string s) {
  for (char& ch : s)
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
  return s;
}

class MetaReader {
 public:
  MetaReader(const YAML::Node& root, const std::string& yaml_path) : root_(root), yaml_(yaml_path) {}

  GridMeta read() const {
    GridMeta m;
    m.image = image();
    m.resolution = number(required("resolution"), "resolution");
    if (!(m.resolution > 0)) fail("resolution", detail::concat("must be > 0, found ", m.resolution));
    m.origin = origin();
    m.negate = negate();
    m.occupied_thresh = threshold("occupied_thresh");
    m.free_thresh = threshold("free_thresh");
    if (!(m.free_thresh < m.occupied_thresh))
      fail("free_thresh", detail::concat("must be less than occupied_thresh (", m.occupied_thresh, "), found ",
                                         m.free_thresh));
    m.mode = mode();
    return m;
  }

 private:
  [[noreturn]] void fail(const char* key, const std::string& problem) const {
    throw InputError(detail::concat(yaml_, ": key '", key, "': ", problem));
  }

  YAML::Node required(const char* key) const {
    const YAML::Node node = root_[key];
    if (!node.IsDefined() || node.IsNull()) fail(key, "missing");
    return node;
  }

  std::string scalar(const YAML::Node& node, const char* key, const char* expected) const {
    if (!node.IsScalar())
      fail(key, detail::concat("expected ", expected, ", found ",
                               node.IsMap() ? "a mapping" : node.IsSequence() ? "a sequence" : "null"));
    return node.Scalar();
  }

  // std::from_chars rather than yaml-cpp's stream conversion: independent of the global locale.
  double number(const YAML::Node& node, const char* key, const std::string& what = "a number") const {
    const std::string text = scalar(node, key, what.c_str());
    const char* first = text.data();
    const char* last = first + text.size();
    const bool plus = first != last && *first == '+';
    if (plus) ++first;
    double value = 0;
    const auto [ptr, ec] = std::from_chars(first, last, value);
    const std::string l = lower(text);
    const bool yaml_special = l == ".nan" || l == ".inf" || l == "-.inf" || l == "+.inf";
    if (yaml_special || (ec == std::errc() && ptr == last && !std::isfinite(value)) ||
        ec == std::errc::result_out_of_range)
      fail(key, detail::concat("must be finite, found '", text, "'"));
    if (ec != std::errc() || ptr != last || (plus && first != last && *first == '-'))
      fail(key, detail::concat("expected ", what, ", found '", text, "'"));
    return value;
  }

  std::string image() const {
    const std::string s = scalar(required("image"), "image", "a file name");
    if (s.empty()) fail("image", "must not be empty");
    return s;
  }

  Eigen::Vector3d origin() const {
    const YAML::Node node = required("origin");
    if (!node.IsSequence() || node.size() != 3) fail("origin", "expected a sequence [x, y, yaw] of 3 numbers");
    Eigen::Vector3d out;
    for (std::size_t i = 0; i < 3; ++i) out[static_cast<Eigen::Index>(i)] = number(node[i], "origin");
    return out;
  }

  bool negate() const {
    const std::string s = lower(scalar(required("negate"), "negate", "0 or 1"));
    if (s == "0" || s == "false") return false;
    if (s == "1" || s == "true") return true;
    fail("negate", detail::concat("must be 0 or 1, found '", s, "'"));
  }

  double threshold(const char* key) const {
    const double t = number(required(key), key);
    if (t < 0 || t > 1) fail(key, detail::concat("must be in [0, 1], found ", t));
    return t;
  }

  Mode mode() const {
    const YAML::Node node = root_["mode"];
    if (!node.IsDefined() || node.IsNull()) return Mode::Trinary;
    const std::string s = lower(scalar(node, "mode", "trinary, scale or raw"));
    if (s == "trinary") return Mode::Trinary;
    if (s == "scale") return Mode::Scale;
    if (s == "raw") return Mode::Raw;
    fail("mode", detail::concat("must be trinary, scale or raw, found '", s, "'"));
  }

  const YAML::Node& root_;
  const std::string& yaml_;
};

YAML::Node load_yaml(const std::string& yaml_path) {
  const std::string text = detail::read_text_file(yaml_path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(
        detail::concat(yaml_path, ":", e.mark.line + 1, ":", e.mark.column + 1, ": invalid YAML: ", e.msg));
  } catch (const YAML::Exception& e) {
    throw InputError(detail::concat(yaml_path, ": invalid YAML: ", e.msg));
  }
  if (!root.IsMap())
    throw InputError(detail::concat(yaml_path, ": expected a mapping with the map_server keys "
                                               "(image, resolution, origin, negate, occupied_thresh, free_thresh)"));
  return root;
}

// map_server's occupancy rule, per pixel: occupied above occupied_thresh; unknown between the thresholds
// in trinary mode and above 100 in raw mode. Colour pixels are the plain mean of their colour channels
// (not luminance), as map_server does; alpha is ignored. Fills `occupied` and `unknown` (255 = yes).
void cell_states(const cv::Mat& image, const GridMeta& meta, cv::Mat& occupied, cv::Mat& unknown) {
  const int channels = image.channels();
  const int colour_channels = channels >= 3 ? 3 : 1;
  occupied = cv::Mat(image.rows, image.cols, CV_8UC1, cv::Scalar(0));
  unknown = cv::Mat(image.rows, image.cols, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < image.rows; ++r) {
    const unsigned char* row = image.ptr<unsigned char>(r);
    unsigned char* occ = occupied.ptr<unsigned char>(r);
    unsigned char* unk = unknown.ptr<unsigned char>(r);
    for (int c = 0; c < image.cols; ++c) {
      const unsigned char* px = row + static_cast<std::ptrdiff_t>(c) * channels;
      double sum = 0;
      for (int k = 0; k < colour_channels; ++k) sum += px[k];
      const double v = sum / colour_channels;
      // nav2 semantics in raw mode: the value is an occupancy percentage, above 100 it means unknown;
      // negate is ignored.
      const bool raw_unknown = meta.mode == Mode::Raw && v > 100;
      const double p = meta.mode == Mode::Raw ? v / 100.0 : meta.negate ? v / 255.0 : (255.0 - v) / 255.0;
      if (raw_unknown) unk[c] = 255;
      else if (p > meta.occupied_thresh) occ[c] = 255;
      // Between the thresholds trinary says unknown; scale and raw say an occupancy probability.
      else if (meta.mode == Mode::Trinary && !(p < meta.free_thresh)) unk[c] = 255;
    }
  }
}

std::vector<Eigen::Vector2d> distinct_in_order(const std::vector<Eigen::Vector2d>& ring) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : ring)
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  return out;
}

class ContourTracer {
 public:
  ContourTracer(const GridMeta& meta, int image_rows) : meta_(meta), rows_(image_rows) {}

  // Pixel centre (c + ½, H − r − ½)·res in the grid frame, whose origin is the lower-left corner of the
  // image, then the grid frame placed in the world by origin = (x, y, yaw).
  Eigen::Vector2d world(const cv::Point& p) const {
    const double gx = (p.x + 0.5) * meta_.resolution;
    const double gy = (rows_ - p.y - 0.5) * meta_.resolution;
    const double c = std::cos(meta_.origin.z());
    const double s = std::sin(meta_.origin.z());
    return {meta_.origin.x() + c * gx - s * gy, meta_.origin.y() + s * gx + c * gy};
  }

  // Simplified ring in world coordinates. Simplification never collapses a ring that had ≥ 3 distinct
  // vertices (approxPolyDP turns a 2×2 block into a diagonal); then the unsimplified contour is kept.
  Ring ring(const std::vector<cv::Point>& contour) const {
    std::vector<cv::Point> simplified;
    cv::approxPolyDP(contour, simplified, 1.0, /*closed=*/true);
    Ring out = to_world(simplified);
    if (distinct_in_order(out).size() < 3) {
      Ring full = to_world(contour);
      if (distinct_in_order(full).size() >= 3) return full;
    }
    return out;
  }

 private:
  Ring to_world(const std::vector<cv::Point>& points) const {
    Ring out;
    out.reserve(points.size());
    for (const auto& p : points) out.push_back(world(p));
    return out;
  }

  const GridMeta& meta_;
  int rows_;
};

cv::Mat load_image(const std::string& yaml_path, const std::string& image_path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(image_path, ec))
    throw InputError(detail::concat(yaml_path, ": key 'image': image file '", image_path,
                                    "' does not exist or is not a regular file"));
  cv::Mat image;
  try {
    image = cv::imread(image_path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(detail::concat(yaml_path, ": key 'image': cannot read '", image_path, "': ", e.what()));
  }
  if (image.empty())
    throw InputError(detail::concat(yaml_path, ": key 'image': cannot decode '", image_path,
                                    "' (empty, truncated or not an image)"));
  if (image.depth() != CV_8U)
    throw InputError(detail::concat(yaml_path, ": key 'image': '", image_path,
                                    "' is not an 8-bit image; map_server maps are 8-bit"));
  return image;
}

/// Zeroes the 8-connected blobs of fewer than `min_cells` cells; returns how many blobs and cells.
std::pair<std::size_t, std::size_t> remove_speckle(cv::Mat& mask, int min_cells) {
  if (min_cells <= 1) return {0, 0};
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<char> drop(static_cast<std::size_t>(n), 0);
  std::size_t blobs = 0, cells = 0;
  for (int k = 1; k < n; ++k) {  // 0 is the background
    const int area = stats.at<int>(k, cv::CC_STAT_AREA);
    if (area >= min_cells) continue;
    drop[static_cast<std::size_t>(k)] = 1;
    ++blobs;
    cells += static_cast<std::size_t>(area);
  }
  if (blobs == 0) return {0, 0};
  for (int r = 0; r < mask.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    unsigned char* m = mask.ptr<unsigned char>(r);
    for (int c = 0; c < mask.cols; ++c)
      if (drop[static_cast<std::size_t>(l[c])]) m[c] = 0;
  }
  return {blobs, cells};
}

}  // namespace

Map read_ros_grid(const std::string& yaml_path, const GridReadParams& params) {
  params.validate();
  const YAML::Node root = load_yaml(yaml_path);
  const GridMeta meta = MetaReader(root, yaml_path).read();

  const std::filesystem::path image_rel(meta.image);
  const std::string image_path = image_rel.is_absolute()
                                     ? image_rel.string()
                                     : (std::filesystem::path(yaml_path).parent_path() / image_rel).string();
  const cv::Mat image = load_image(yaml_path, image_path);

  cv::Mat mask, unknown;
  cell_states(image, meta, mask, unknown);
  if (cv::countNonZero(mask) == 0)
    throw InputError(detail::concat(yaml_path, ": no occupied cells in ", image_path));
  const auto [speckle_blobs, speckle_cells] = remove_speckle(mask, params.min_blob_cells);
  if (cv::countNonZero(mask) == 0)
    throw InputError(detail::concat(yaml_path, ": every occupied cell of ", image_path, " is in a blob of fewer than ",
                                    params.min_blob_cells, " cells (min_blob_cells); nothing is left"));

  // The zero border keeps contours of cells on the image edge closed; the offset undoes it.
  cv::Mat padded;
  cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;  // next, previous, first child, parent
  cv::findContours(padded, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE, cv::Point(-1, -1));

  Map map;
  map.resolution = meta.resolution;
  map.source = yaml_path;
  map.speckle_blobs = speckle_blobs;
  map.speckle_cells = speckle_cells;
  if (cv::countNonZero(unknown) > 0) {
    UnknownCells u;
    u.origin = meta.origin.head<2>();
    u.yaw = meta.origin.z();
    u.resolution = meta.resolution;
    u.width = unknown.cols;
    u.height = unknown.rows;
    u.cells.assign(unknown.datastart, unknown.dataend);
    map.unknown = std::move(u);
  }
  const ContourTracer tracer(meta, image.rows);
  for (std::size_t k = 0; k < contours.size(); ++k) {
    if (hierarchy[k][3] != -1) continue;  // a hole; handled with its outer contour
    const std::string src = detail::concat(yaml_path, ": contour ", k);
    Ring outer = tracer.ring(contours[k]);
    const std::vector<Eigen::Vector2d> distinct = distinct_in_order(outer);
    if (distinct.size() == 1) {
      map.add_point(distinct.front(), "wall", src);
      continue;
    }
    if (distinct.size() == 2) {
      map.add_polyline(distinct, "wall", src);
      continue;
    }
    MapPolygon polygon;
    polygon.outer = std::move(outer);
    for (int child = hierarchy[k][2]; child >= 0; child = hierarchy[static_cast<std::size_t>(child)][0]) {
      Ring hole = tracer.ring(contours[static_cast<std::size_t>(child)]);
      // A hole that cannot be a ring is narrower than a cell; dropping it changes nothing at this resolution.
      if (distinct_in_order(hole).size() >= 3) polygon.holes.push_back(std::move(hole));
    }
    map.add_polygon(std::move(polygon), "wall", src);
  }
  return map;
}

}  // namespace reorient
