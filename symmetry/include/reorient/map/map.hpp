#pragma once
/// @file
/// Map: a 2-D map as a set of labelled geometric elements (polygons with holes, polylines, points).
///
/// A symmetry of a map must send every element onto geometry of the same label, so labels are how a
/// map says "these two goals are alike" or "this door is unique". Coordinates are metres in the map
/// frame. Every element remembers where it came from (`source`, e.g. "field.geojson: feature 3") so
/// that errors and reports can point back into the file.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace reorient {

using Ring = std::vector<Eigen::Vector2d>;  ///< closed ring; the last vertex is not repeated

struct MapPolygon {
  Ring outer;
  std::vector<Ring> holes;
};

struct MapElement {
  enum class Kind { Point, Polyline, Polygon };

  Kind kind{Kind::Point};
  std::string label;
  /// Point: one vertex. Polyline: ≥ 2 vertices, open.
  std::vector<Eigen::Vector2d> vertices;
  /// Polygon only.
  MapPolygon polygon;
  /// Where the element was read from, for messages.
  std::string source;
};

/// Where an occupancy grid lies in the map frame (the ROS map_server convention, docs/map-formats.md):
/// cell (c, r), row 0 at the top of the image, has its centre at (c + ½, H − r − ½)·resolution in the grid
/// frame, whose origin is the image's lower-left corner, placed in the map frame at `origin` turned by
/// `yaw`.
struct GridPlacement {
  Eigen::Vector2d origin{Eigen::Vector2d::Zero()};
  double yaw{0};
  double resolution{0};
  int width{0}, height{0};

  /// Map-frame point `p` in the grid frame, in cells (x along the columns, y up the rows).
  Eigen::Vector2d to_grid(const Eigen::Vector2d& p) const;
  /// The map-frame centre of cell (column, row).
  Eigen::Vector2d centre(int column, int row) const;
  /// The cell holding map-frame point `p`, or nullopt outside the grid: (column, row).
  std::optional<std::pair<int, int>> cell_of(const Eigen::Vector2d& p) const;
};

/// A set of cells of an occupancy grid: the never-observed cells (which the analysis treats as "don't
/// care") or the occupied ones (docs/map-analysis.md).
struct GridCells : GridPlacement {
  std::vector<unsigned char> cells;  ///< row-major, width × height, non-zero = in the set

  /// Whether `p` lies in a cell of the set.
  bool contains(const Eigen::Vector2d& p) const {
    const auto c = cell_of(p);
    return c && cells[static_cast<std::size_t>(c->second) * static_cast<std::size_t>(width) + static_cast<std::size_t>(c->first)] != 0;
  }
};

struct Map {
  std::vector<MapElement> elements;
  /// Grid maps with unknown cells: where they are. Absent for vector maps and fully explored grids.
  std::optional<GridCells> unknown;
  /// Grid maps: the occupied cells the geometry was traced from (speckle dropped). The analysis measures
  /// how far a moved sample is from them, so that a wall a few cells thick matches wherever it is hit.
  /// Absent for vector maps.
  std::optional<GridCells> occupied;
  /// Cell size of the raster the map was extracted from (0 for vector maps); a floor for the tolerance.
  double resolution{0};
  /// File or description the map came from.
  std::string source;
  /// Occupied blobs the grid reader dropped as speckle (GridReadParams::min_blob_cells) and their cells;
  /// zero for vector maps.
  std::size_t speckle_blobs{0}, speckle_cells{0};

  std::size_t size() const { return elements.size(); }
  bool empty() const { return elements.empty(); }

  void add_point(const Eigen::Vector2d& p, std::string label, std::string src = {});
  void add_polyline(std::vector<Eigen::Vector2d> vertices, std::string label, std::string src = {});
  void add_polygon(MapPolygon polygon, std::string label, std::string src = {});
};

/// Checks the structural invariants (finite coordinates, enough vertices, rings of ≥ 3 distinct vertices)
/// and throws InputError naming the element's source and the problem.
void validate(const Map& map);

/// Axis-aligned bounding box of every vertex: (min, max). Throws InvalidArgument on an empty map.
std::pair<Eigen::Vector2d, Eigen::Vector2d> bounding_box(const Map& map);

/// Applies a rigid motion x ↦ R(angle) x + t to every vertex and to the grid cells' placement (used by
/// tests and map generators).
Map transformed(const Map& map, double angle, const Eigen::Vector2d& t);

/// How an occupancy grid becomes geometry.
struct GridReadParams {
  /// Occupied blobs (8-connected) of fewer cells are speckle — the isolated cells of scan noise any SLAM
  /// map has — and are dropped (counted in Map::speckle_blobs); 1 keeps every cell. In [1, 10⁶].
  int min_blob_cells{3};
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

/// Reads any supported map, choosing the reader by extension: .wkt, .geojson/.json, .yaml/.yml (ROS grid,
/// read with `grid`).
Map load_map(const std::string& path, const GridReadParams& grid = {});

}  // namespace reorient
