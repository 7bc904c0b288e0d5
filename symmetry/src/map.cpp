#include "reorient/map/map.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "reorient/error.hpp"
#include "reorient/map/readers.hpp"
#include "reader_support.hpp"

namespace reorient {

void Map::add_point(const Eigen::Vector2d& p, std::string label, std::string src) {
  MapElement e;
  e.kind = MapElement::Kind::Point;
  e.label = std::move(label);
  e.vertices.push_back(p);
  e.source = std::move(src);
  elements.push_back(std::move(e));
}

void Map::add_polyline(std::vector<Eigen::Vector2d> vertices, std::string label, std::string src) {
  MapElement e;
  e.kind = MapElement::Kind::Polyline;
  e.label = std::move(label);
  e.vertices = std::move(vertices);
  e.source = std::move(src);
  elements.push_back(std::move(e));
}

void Map::add_polygon(MapPolygon polygon, std::string label, std::string src) {
  MapElement e;
  e.kind = MapElement::Kind::Polygon;
  e.label = std::move(label);
  e.polygon = std::move(polygon);
  e.source = std::move(src);
  elements.push_back(std::move(e));
}

namespace {

bool all_finite(const std::vector<Eigen::Vector2d>& vertices) {
  return std::all_of(vertices.begin(), vertices.end(), [](const Eigen::Vector2d& v) { return v.allFinite(); });
}

std::string element_name(const Map& map, const MapElement& e, std::size_t index) {
  if (!e.source.empty()) return e.source;
  const std::string where = map.source.empty() ? std::string("<map>") : map.source;
  return detail::concat(where, ": element ", index);
}

void validate_ring(const Ring& ring, const std::string& name, const std::string& what) {
  if (!all_finite(ring)) throw InputError(detail::concat(name, ": ", what, " has a non-finite coordinate"));
  if (detail::count_distinct(ring) < 3)
    throw InputError(detail::concat(name, ": ", what, " has fewer than 3 distinct vertices"));
}

}  // namespace

void validate(const Map& map) {
  for (std::size_t i = 0; i < map.elements.size(); ++i) {
    const MapElement& e = map.elements[i];
    const std::string name = element_name(map, e, i);
    switch (e.kind) {
      case MapElement::Kind::Point:
        if (e.vertices.size() != 1)
          throw InputError(detail::concat(name, ": point has ", e.vertices.size(), " vertices, expected 1"));
        if (!all_finite(e.vertices)) throw InputError(detail::concat(name, ": point has a non-finite coordinate"));
        break;
      case MapElement::Kind::Polyline:
        if (!all_finite(e.vertices))
          throw InputError(detail::concat(name, ": polyline has a non-finite coordinate"));
        // A zero-length polyline has no direction, which the analysis cannot match.
        if (detail::count_distinct(e.vertices) < 2)
          throw InputError(detail::concat(name, ": polyline has fewer than 2 distinct vertices"));
        break;
      case MapElement::Kind::Polygon:
        validate_ring(e.polygon.outer, name, "outer ring");
        for (std::size_t h = 0; h < e.polygon.holes.size(); ++h)
          validate_ring(e.polygon.holes[h], name, detail::concat("hole ", h));
        break;
    }
  }
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> bounding_box(const Map& map) {
  REORIENT_CHECK(!map.empty(), "bounding_box: the map '", map.source, "' is empty");
  constexpr double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector2d lo(inf, inf);
  Eigen::Vector2d hi(-inf, -inf);
  auto extend = [&](const std::vector<Eigen::Vector2d>& vertices) {
    for (const auto& v : vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  };
  for (const auto& e : map.elements) {
    extend(e.vertices);
    extend(e.polygon.outer);
    for (const auto& hole : e.polygon.holes) extend(hole);
  }
  REORIENT_CHECK(lo.x() <= hi.x() && lo.y() <= hi.y(), "bounding_box: the map '", map.source,
                 "' has elements but no vertices");
  return {lo, hi};
}

Map transformed(const Map& map, double angle, const Eigen::Vector2d& t) {
  REORIENT_CHECK(std::isfinite(angle), "transformed: angle must be finite, got ", angle);
  REORIENT_CHECK(t.allFinite(), "transformed: translation must be finite, got (", t.x(), ", ", t.y(), ")");
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  auto move = [&](std::vector<Eigen::Vector2d>& vertices) {
    for (auto& v : vertices) v = Eigen::Vector2d(c * v.x() - s * v.y() + t.x(), s * v.x() + c * v.y() + t.y());
  };
  Map out = map;
  for (std::optional<GridCells>* cells : {&out.unknown, &out.occupied}) {
    if (!*cells) continue;
    GridCells& g = **cells;
    g.origin = Eigen::Vector2d(c * g.origin.x() - s * g.origin.y(), s * g.origin.x() + c * g.origin.y()) + t;
    g.yaw += angle;
  }
  for (auto& e : out.elements) {
    move(e.vertices);
    move(e.polygon.outer);
    for (auto& hole : e.polygon.holes) move(hole);
  }
  return out;
}

Eigen::Vector2d GridPlacement::to_grid(const Eigen::Vector2d& p) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2d d = p - origin;
  return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y()) / resolution;
}

Eigen::Vector2d GridPlacement::centre(int column, int row) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double gx = (column + 0.5) * resolution, gy = (height - row - 0.5) * resolution;
  return {origin.x() + c * gx - s * gy, origin.y() + s * gx + c * gy};
}

std::optional<std::pair<int, int>> GridPlacement::cell_of(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d g = to_grid(p);
  if (!(g.x() >= 0 && g.y() >= 0 && g.x() < width && g.y() < height)) return std::nullopt;
  return std::make_pair(static_cast<int>(g.x()), height - 1 - static_cast<int>(g.y()));
}

void GridReadParams::validate() const {
  REORIENT_CHECK(min_blob_cells >= 1 && min_blob_cells <= 1000000,
                 "GridReadParams: min_blob_cells must be in [1, 1000000], got ", min_blob_cells);
}

Map load_map(const std::string& path, const GridReadParams& grid) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(detail::concat(path, ": no such file (or not a regular file)"));
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (ext == ".wkt") return read_wkt_file(path);
  if (ext == ".geojson" || ext == ".json") return read_geojson_file(path);
  if (ext == ".yaml" || ext == ".yml") return read_ros_grid(path, grid);
  throw InputError(detail::concat(path, ": unsupported map extension '", ext,
                                  "'; supported: .wkt, .geojson, .json, .yaml, .yml (ROS map_server)"));
}

}  // namespace reorient
