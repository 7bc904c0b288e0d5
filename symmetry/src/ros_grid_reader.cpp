#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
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

YAML::Node parse_yaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(
        detail::concat(source, ":", e.mark.line + 1, ":", e.mark.column + 1, ": invalid YAML: ", e.msg));
  } catch (const YAML::Exception& e) {
    throw InputError(detail::concat(source, ": invalid YAML: ", e.msg));
  }
  if (!root.IsMap())
    throw InputError(detail::concat(source, ": expected a mapping with the map_server keys "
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

// The first three distinct vertices, in order: all that tells a point, a polyline and a ring apart. Stopping
// at three keeps this linear; a contour of a long jagged wall has tens of thousands of vertices.
std::vector<Eigen::Vector2d> first_distinct(const std::vector<Eigen::Vector2d>& ring) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : ring) {
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
    if (out.size() == 3) break;
  }
  return out;
}

GridPlacement placement_of(const GridMeta& meta, int cols, int rows) {
  GridPlacement p;
  p.origin = meta.origin.head<2>();
  p.yaw = meta.origin.z();
  p.resolution = meta.resolution;
  p.width = cols;
  p.height = rows;
  return p;
}

class ContourTracer {
 public:
  explicit ContourTracer(const GridPlacement& placement) : placement_(placement) {}

  // Pixel centres in the world (GridPlacement::centre).
  Eigen::Vector2d world(const cv::Point& p) const { return placement_.centre(p.x, p.y); }

  // Simplified ring in world coordinates. Simplification never collapses a ring that had ≥ 3 distinct
  // vertices (approxPolyDP turns a 2×2 block into a diagonal); then the unsimplified contour is kept.
  Ring ring(const std::vector<cv::Point>& contour) const {
    std::vector<cv::Point> simplified;
    cv::approxPolyDP(contour, simplified, 1.0, /*closed=*/true);
    Ring out = to_world(simplified);
    if (first_distinct(out).size() < 3) {
      Ring full = to_world(contour);
      if (first_distinct(full).size() >= 3) return full;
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

  const GridPlacement& placement_;
};

// A grid of more cells is refused before it is decoded: decoders allocate the whole image from the size in
// its header, so a few hostile bytes could otherwise ask for gigabytes. 2^28 cells (16384 × 16384, 820 m
// square at 5 cm) is far beyond any map the analysis can use.
constexpr std::uint64_t kMaxGridCells = std::uint64_t{1} << 28;

bool pnm_space(char ch) { return ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r' || ch == '\f' || ch == '\v'; }

// The formats map_server maps come in, told apart by their first bytes as OpenCV does: PNG, and netpbm
// P1–P6 (PBM, PGM, PPM; a whitespace after the magic number). Nothing else reaches a decoder: given other
// bytes, OpenCV tries every decoder it was built with, and the DICOM one (GDCM) aborts the process on some
// malformed files.
enum class ImageFormat { Png, Netpbm, Other };

ImageFormat image_format(const std::string& bytes) {
  if (bytes.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) == 0) return ImageFormat::Png;
  if (bytes.size() >= 3 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6' && pnm_space(bytes[2]))
    return ImageFormat::Netpbm;
  return ImageFormat::Other;
}

// What an image header says before any pixel is decoded; nullopt when the header is too broken to say
// (the decoder then refuses it).
struct ImageHeader {
  std::uint64_t width{0}, height{0};
  bool eight_bit{true};
};

// A netpbm header number exactly as OpenCV reads it, so that both see the same size: whitespace and '#'
// comments (to the end of the line) first, and the byte that ends the digits is swallowed, even a '#'.
// Saturates instead of overflowing, so that a huge size is still reported as huge.
std::optional<std::uint64_t> pnm_number(const std::string& bytes, std::size_t& pos) {
  while (pos < bytes.size() && (pnm_space(bytes[pos]) || bytes[pos] == '#')) {
    if (bytes[pos] == '#') {
      while (pos < bytes.size() && bytes[pos] != '\n' && bytes[pos] != '\r') ++pos;
    } else {
      ++pos;
    }
  }
  if (pos >= bytes.size() || bytes[pos] < '0' || bytes[pos] > '9') return std::nullopt;
  constexpr std::uint64_t saturated = std::uint64_t{1} << 40;
  std::uint64_t value = 0;
  for (; pos < bytes.size() && bytes[pos] >= '0' && bytes[pos] <= '9'; ++pos)
    value = std::min(saturated, value * 10 + static_cast<std::uint64_t>(bytes[pos] - '0'));
  if (pos < bytes.size()) ++pos;
  return value;
}

std::optional<ImageHeader> image_header(const std::string& bytes, ImageFormat format) {
  if (format == ImageFormat::Png) {
    // The IHDR chunk comes first: length, "IHDR", width, height (big-endian), bit depth.
    if (bytes.size() < 25 || bytes.compare(12, 4, "IHDR") != 0) return std::nullopt;
    const auto be32 = [&](std::size_t at) {
      std::uint64_t v = 0;
      for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
      return v;
    };
    return ImageHeader{be32(16), be32(20), static_cast<unsigned char>(bytes[24]) <= 8};
  }
  if (format != ImageFormat::Netpbm) return std::nullopt;
  std::size_t pos = 2;
  const auto width = pnm_number(bytes, pos);
  const auto height = width ? pnm_number(bytes, pos) : std::nullopt;
  if (!height) return std::nullopt;
  ImageHeader header{*width, *height, true};
  // P1 and P4 are bitmaps without a maximum value; a maximum above 255 means 16-bit samples.
  if (bytes[1] != '1' && bytes[1] != '4') {
    const auto maxval = pnm_number(bytes, pos);
    if (!maxval) return std::nullopt;
    header.eight_bit = *maxval <= 255;
  }
  return header;
}

cv::Mat decode_image(const std::string& bytes, const std::string& source, const std::string& image_name) {
  const auto fail = [&](const std::string& problem) {
    throw InputError(detail::concat(source, ": key 'image': ", problem));
  };
  const std::string quoted = "'" + image_name + "'";
  const auto check_size = [&](std::uint64_t width, std::uint64_t height) {
    if (width > kMaxGridCells || height > kMaxGridCells || width * height > kMaxGridCells)
      fail(detail::concat(quoted, " is ", width, " x ", height, " cells; a grid may have at most ", kMaxGridCells,
                          " (2^28)"));
  };
  const std::string undecodable = "cannot decode " + quoted + " (empty, truncated or not an image)";
  const std::string not_eight_bit = quoted + " is not an 8-bit image; map_server maps are 8-bit";
  if (bytes.empty()) fail(undecodable);
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) fail(quoted + " is larger than 2 GiB");
  const ImageFormat format = image_format(bytes);
  if (format == ImageFormat::Other)
    fail(quoted + " is neither a PNG nor a netpbm (PGM, PPM, PBM) image; map_server maps are PGM or PNG");
  if (const auto header = image_header(bytes, format)) {
    if (!header->eight_bit) fail(not_eight_bit);
    check_size(header->width, header->height);
  }
  cv::Mat image;
  try {
    // imdecode only reads the buffer; cv::Mat has no constructor from const data.
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
    image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    fail(detail::concat("cannot read ", quoted, ": ", e.what()));
  }
  if (image.empty()) fail(undecodable);
  if (image.depth() != CV_8U) fail(not_eight_bit);
  check_size(static_cast<std::uint64_t>(image.cols), static_cast<std::uint64_t>(image.rows));
  return image;
}

std::string read_image_file(const std::string& yaml_path, const std::string& image_path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(image_path, ec))
    throw InputError(detail::concat(yaml_path, ": key 'image': image file '", image_path,
                                    "' does not exist or is not a regular file"));
  try {
    return detail::read_text_file(image_path);
  } catch (const InputError& e) {
    throw InputError(detail::concat(yaml_path, ": key 'image': ", e.what()));
  }
}

// Grid cells must have finite world coordinates that a double can tell apart: a huge origin or resolution
// would otherwise give non-finite vertices, or collapse each wall into a point without a word.
void check_placement(const GridMeta& meta, int cols, int rows, const std::string& source) {
  const GridPlacement placement = placement_of(meta, cols, rows);
  double magnitude = std::max(std::abs(meta.origin.x()), std::abs(meta.origin.y()));
  for (const cv::Point corner :
       {cv::Point(0, 0), cv::Point(cols - 1, 0), cv::Point(0, rows - 1), cv::Point(cols - 1, rows - 1)}) {
    const Eigen::Vector2d w = placement.centre(corner.x, corner.y);
    if (!w.allFinite())
      throw InputError(detail::concat(source, ": keys 'origin' and 'resolution': the ", cols, " x ", rows,
                                      " cells of the image do not all have finite world coordinates"));
    magnitude = std::max({magnitude, std::abs(w.x()), std::abs(w.y())});
  }
  // A cell must span at least 2^20 steps of a double at the map's coordinates: 5 cm cells are fine up to
  // 200 000 km from the origin.
  const double step = std::nextafter(magnitude, std::numeric_limits<double>::infinity()) - magnitude;
  if (meta.resolution < std::ldexp(step, 20))
    throw InputError(detail::concat(source, ": key 'resolution': cells of ", meta.resolution,
                                    " m cannot be told apart at coordinates as large as ", magnitude,
                                    " (origin and image size); a double's step there is ", step, " m"));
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

// Everything after the image is decoded; `image_name` names the image in messages.
Map grid_map(const cv::Mat& image, const GridMeta& meta, const std::string& source, const std::string& image_name,
             const GridReadParams& params) {
  check_placement(meta, image.cols, image.rows, source);
  cv::Mat mask, unknown;
  cell_states(image, meta, mask, unknown);
  if (cv::countNonZero(mask) == 0) throw InputError(detail::concat(source, ": no occupied cells in ", image_name));
  const auto [speckle_blobs, speckle_cells] = remove_speckle(mask, params.min_blob_cells);
  if (cv::countNonZero(mask) == 0)
    throw InputError(detail::concat(source, ": every occupied cell of ", image_name, " is in a blob of fewer than ",
                                    params.min_blob_cells, " cells (min_blob_cells); nothing is left"));

  // The zero border keeps contours of cells on the image edge closed; the offset undoes it.
  cv::Mat padded;
  cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;  // next, previous, first child, parent
  cv::findContours(padded, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE, cv::Point(-1, -1));

  Map map;
  map.resolution = meta.resolution;
  map.source = source;
  map.speckle_blobs = speckle_blobs;
  map.speckle_cells = speckle_cells;
  const GridPlacement placement = placement_of(meta, image.cols, image.rows);
  const auto cells_of = [&](const cv::Mat& set) {
    return GridCells{placement, std::vector<unsigned char>(set.datastart, set.dataend)};
  };
  if (cv::countNonZero(unknown) > 0) map.unknown = cells_of(unknown);
  map.occupied = cells_of(mask);
  const ContourTracer tracer(placement);
  for (std::size_t k = 0; k < contours.size(); ++k) {
    if (hierarchy[k][3] != -1) continue;  // a hole; handled with its outer contour
    const std::string src = detail::concat(source, ": contour ", k);
    Ring outer = tracer.ring(contours[k]);
    const std::vector<Eigen::Vector2d> distinct = first_distinct(outer);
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
      if (first_distinct(hole).size() >= 3) polygon.holes.push_back(std::move(hole));
    }
    map.add_polygon(std::move(polygon), "wall", src);
  }
  return map;
}

}  // namespace

Map read_ros_grid(const std::string& yaml_path, const GridReadParams& params) {
  params.validate();
  const GridMeta meta = MetaReader(parse_yaml(detail::read_text_file(yaml_path), yaml_path), yaml_path).read();
  const std::filesystem::path image_rel(meta.image);
  const std::string image_path = image_rel.is_absolute()
                                     ? image_rel.string()
                                     : (std::filesystem::path(yaml_path).parent_path() / image_rel).string();
  const cv::Mat image = decode_image(read_image_file(yaml_path, image_path), yaml_path, image_path);
  return grid_map(image, meta, yaml_path, image_path, params);
}

Map read_ros_grid_from_memory(const std::string& yaml_text, const std::string& image_bytes, const std::string& source,
                              const GridReadParams& params) {
  params.validate();
  const GridMeta meta = MetaReader(parse_yaml(yaml_text, source), source).read();
  const cv::Mat image = decode_image(image_bytes, source, meta.image);
  return grid_map(image, meta, source, meta.image, params);
}

}  // namespace reorient
