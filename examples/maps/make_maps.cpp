/// @file
/// reorient_make_maps: writes every bundled example map of examples/maps/.
///
/// Usage: reorient_make_maps OUTDIR
///
/// Each map is built in its own frame, placed by a rigid motion (so that the analysis is exercised off
/// the origin and at an angle), and written in one of the three formats the readers accept: GeoJSON,
/// WKT, and a ROS map_server occupancy grid (YAML + PGM). Output is byte-identical on every run:
/// coordinates are rounded to 1e-6 m and printed with integer arithmetic, the order of elements is
/// fixed, and nothing depends on time or locale. examples/maps/README.md lists the expected symmetry of
/// each map and the sources of the RoboCup SPL dimensions.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "reorient/world/spl_field.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pose2.hpp"

namespace reorient {
namespace {

using Vec = Eigen::Vector2d;
using Path = std::vector<Vec>;

constexpr double kPi = pi_v<double>;

double deg(double degrees) { return degrees * kPi / 180.0; }

// ------------------------------------------------------------------------------------------------
// Geometry of the generated maps
// ------------------------------------------------------------------------------------------------

/// One element as it is written: a point, an open or closed polyline, or a polygon whose rings are
/// closed (last vertex repeats the first), outer ring first and counter-clockwise, holes clockwise
/// (the orientation RFC 7946 asks of GeoJSON; WKT readers ignore it).
struct Feature {
  enum class Kind { Point, LineString, Polygon };
  Kind kind{Kind::Point};
  std::vector<Path> parts;  ///< Point: {{p}}; LineString: {vertices}; Polygon: rings.
  std::string label;
  std::string note;  ///< Citation or remark; GeoJSON only.
};

struct VectorMap {
  std::string name;
  std::vector<std::string> comments;  ///< Header lines; WKT only ('#' comments).
  std::vector<Feature> features;
};

Feature point(const Vec& p, std::string label, std::string note = {}) {
  return {Feature::Kind::Point, {{p}}, std::move(label), std::move(note)};
}

Feature polyline(Path vertices, std::string label, std::string note = {}) {
  return {Feature::Kind::LineString, {std::move(vertices)}, std::move(label), std::move(note)};
}

Feature polygon(std::vector<Path> rings, std::string label, std::string note = {}) {
  return {Feature::Kind::Polygon, std::move(rings), std::move(label), std::move(note)};
}

/// Closes a ring by repeating its first vertex exactly (not a recomputed copy), so that readers that
/// compare first and last vertex bit for bit see a closed ring.
Path closed(Path ring) {
  ring.push_back(ring.front());
  return ring;
}

Path reversed(Path ring) { return Path(ring.rbegin(), ring.rend()); }

/// Axis-aligned rectangle [lo, hi], counter-clockwise, closed.
Path rectangle(const Vec& lo, const Vec& hi) {
  return closed({Vec(lo.x(), lo.y()), Vec(hi.x(), lo.y()), Vec(hi.x(), hi.y()), Vec(lo.x(), hi.y())});
}

/// Rectangle centred on the origin with half extents (hx, hy).
Path centerd_rectangle(double hx, double hy) { return rectangle(Vec(-hx, -hy), Vec(hx, hy)); }

/// Regular n-gon of circumradius r about `centre`, first vertex at angle `phase`, counter-clockwise,
/// closed. Vertex k is at phase + 2πk/n, so a rotation by 2π/n about the centre maps the vertex set
/// onto itself exactly up to rounding.
Path regular_polygon(const Vec& center, double r, int n, double phase) {
  Path ring;
  ring.reserve(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k < n; ++k) {
    const double a = phase + 2.0 * kPi * k / n;
    ring.push_back(center + r * Vec(std::cos(a), std::sin(a)));
  }
  return closed(std::move(ring));
}

/// Applies the rigid motion `pose` (x ↦ R x + t) to every vertex of every feature.
VectorMap placed(VectorMap map, const Pose2d& pose) {
  for (Feature& f : map.features)
    for (Path& part : f.parts)
      for (Vec& v : part) v = pose * v;
  return map;
}

// ------------------------------------------------------------------------------------------------
// Writers
// ------------------------------------------------------------------------------------------------

/// A coordinate rounded to 1e-6 m, printed with integer arithmetic: no locale, no "-0.000000", no
/// dependence on how printf rounds binary fractions.
std::string coord(double v) {
  if (!std::isfinite(v)) throw std::runtime_error("non-finite coordinate");
  const long long q = std::llround(v * 1e6);
  const long long a = q < 0 ? -q : q;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s%lld.%06lld", q < 0 ? "-" : "", a / 1000000, a % 1000000);
  return buf;
}

std::string quoted(const std::string& s) { return nlohmann::json(s).dump(); }

std::string geojson_position(const Vec& p) { return "[" + coord(p.x()) + ", " + coord(p.y()) + "]"; }

std::string geojson_path(const Path& path) {
  std::string out = "[";
  for (std::size_t i = 0; i < path.size(); ++i) out += (i ? ", " : "") + geojson_position(path[i]);
  return out + "]";
}

std::string geojson_geometry(const Feature& f) {
  switch (f.kind) {
    case Feature::Kind::Point:
      return R"({"type": "Point", "coordinates": )" + geojson_position(f.parts.at(0).at(0)) + "}";
    case Feature::Kind::LineString:
      return R"({"type": "LineString", "coordinates": )" + geojson_path(f.parts.at(0)) + "}";
    case Feature::Kind::Polygon: {
      std::string rings = "[";
      for (std::size_t i = 0; i < f.parts.size(); ++i) rings += (i ? ", " : "") + geojson_path(f.parts[i]);
      return R"({"type": "Polygon", "coordinates": )" + rings + "]}";
    }
  }
  throw std::logic_error("unknown feature kind");
}

/// One feature per line, so that a diff of a regenerated map shows which element changed.
std::string to_geojson(const VectorMap& map) {
  std::string out = "{\n  \"type\": \"FeatureCollection\",\n  \"name\": " + quoted(map.name) + ",\n  \"features\": [\n";
  for (std::size_t i = 0; i < map.features.size(); ++i) {
    const Feature& f = map.features[i];
    std::string props = "{\"label\": " + quoted(f.label);
    if (!f.note.empty()) props += ", \"note\": " + quoted(f.note);
    props += "}";
    out += "    {\"type\": \"Feature\", \"properties\": " + props + ", \"geometry\": " + geojson_geometry(f) + "}";
    out += i + 1 < map.features.size() ? ",\n" : "\n";
  }
  out += "  ]\n}\n";
  // A malformed document would only surface in the readers' tests; parse it here instead.
  if (!nlohmann::json::accept(out)) throw std::logic_error("generated GeoJSON for '" + map.name + "' is not JSON");
  return out;
}

std::string wkt_path(const Path& path) {
  std::string out = "(";
  for (std::size_t i = 0; i < path.size(); ++i) out += (i ? ", " : "") + coord(path[i].x()) + " " + coord(path[i].y());
  return out + ")";
}

/// One geometry per line; WKT has no labels, so the readers label elements by geometry kind.
std::string to_wkt(const VectorMap& map) {
  std::string out;
  for (const std::string& c : map.comments) out += "# " + c + "\n";
  for (const Feature& f : map.features) {
    switch (f.kind) {
      case Feature::Kind::Point:
        out += "POINT " + wkt_path(f.parts.at(0)) + "\n";
        break;
      case Feature::Kind::LineString:
        out += "LINESTRING " + wkt_path(f.parts.at(0)) + "\n";
        break;
      case Feature::Kind::Polygon: {
        std::string rings;
        for (std::size_t i = 0; i < f.parts.size(); ++i) rings += (i ? ", " : "") + wkt_path(f.parts[i]);
        out += "POLYGON (" + rings + ")\n";
        break;
      }
    }
  }
  return out;
}

// ------------------------------------------------------------------------------------------------
// RoboCup SPL fields
// ------------------------------------------------------------------------------------------------

// The dimensions are the library's own SplFieldDimensions (the field model the MCL and the simulator
// use), so the bundled maps and the field model cannot disagree; the notes cite their sources.

struct SplNotes {
  std::string boundary, halfway, circle, penalty_area, goal_box, penalty_mark, center_mark, post, carpet;
};

/// A box drawn against the goal line at x = sign·L/2: three sides, open at the goal line, which is part
/// of the boundary line.
Path goal_line_box(const SplFieldDimensions& f, double sign, const SplBoxDimensions& box) {
  const double xg = sign * f.field_length / 2, xb = sign * (f.field_length / 2 - box.depth), y = box.width / 2;
  return {Vec(xg, y), Vec(xb, y), Vec(xb, -y), Vec(xg, -y)};
}

/// Both goals get the same label: the two halves are alike, which is why an SPL robot cannot tell its
/// own half from the opponent's by the field alone (the 180° rotation of the field).
VectorMap spl_field(const std::string& name, const SplFieldDimensions& f, const SplNotes& n) {
  f.validate();
  VectorMap m;
  m.name = name;
  const double hx = f.field_length / 2, hy = f.field_width / 2;
  m.features.push_back(polyline(centerd_rectangle(hx, hy), "line", n.boundary));
  m.features.push_back(polyline({Vec(0, -hy), Vec(0, hy)}, "line", n.halfway));
  // 64 segments starting on the +x axis: 64 is a multiple of 4, so the polygon keeps both mirror axes
  // of the field and its 180° rotation exactly.
  m.features.push_back(polyline(regular_polygon(Vec::Zero(), f.center_circle_radius, 64, 0.0), "line", n.circle));
  for (double sign : {-1.0, 1.0}) {
    m.features.push_back(polyline(goal_line_box(f, sign, f.penalty_area), "line", n.penalty_area));
    if (f.goal_area) m.features.push_back(polyline(goal_line_box(f, sign, *f.goal_area), "line", n.goal_box));
  }
  for (double sign : {-1.0, 1.0})
    m.features.push_back(point(Vec(sign * f.penalty_mark_x, 0), "penalty_mark", n.penalty_mark));
  if (f.center_mark) m.features.push_back(point(Vec::Zero(), "center_mark", n.center_mark));
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0})
      m.features.push_back(point(Vec(sx * f.goal_post_x, sy * f.goal_post_y), "goal_post", n.post));
  m.features.push_back(
      polygon({centerd_rectangle(hx + f.border_strip, hy + f.border_strip)}, "carpet", n.carpet));
  return m;
}

const char* const kRules2012 =
    "SPL rule book 2012 (github.com/RoboCup-SPL/Rules, SPL-Rules.tex at commit 3c5e018, '2012 rules')";
const char* const kRulesCurrent =
    "SPL rule book (github.com/RoboCup-SPL/Rules, content/setup_environment.tex, sec. 'Field Construction', "
    "Figure 'Schematic diagram of the soccer field', measured to the centre of lines)";

/// The 2012 field: 6 m x 4 m, both goals yellow. Only the carpet size, line width, centre circle and
/// goal colour are in the 2012 rule-book text; the field, penalty area and penalty mark are in a figure
/// (figs/fieldDimensions2012.pdf) that could not be read, so those figures come from team configurations.
/// The 2012 text mentions no centre mark (kick-off is from "the center point of the center circle"), so
/// none is generated.
VectorMap spl_2012() {
  const std::string team2010 =
      "team FieldDimensions.cpp (B-Human derived, 2010+ hockey-ball era): ";
  // SplFieldDimensions::spl_2012(): field 6 m x 4 m; penalty area 0.6 m x 2.2 m
  // (xPosOpponentPenaltyArea = 2400 with the goal line at 3000, yPosLeftPenaltyArea = 1100); penalty
  // marks at x = +-1.2, drawn at x = 1200, 1.8 m in front of the goal line at 3000; centre circle 0.6 m
  // (2012 rules sec. 1.2: outside diameter 1250 mm, lines 50 mm wide -> line centre at 0.625 - 0.025);
  // border strip 0.7 m (carpet 7.4 m x 5.4 m, 2012 rules sec. 1.1, around a 6 m x 4 m field); posts at
  // x = 3.05 (xPosOpponentGoalpost = 3050), y = +-0.75 (yPosLeftGoal = 750); no goal area, no centre mark.
  const SplFieldDimensions f = SplFieldDimensions::spl_2012();
  SplNotes n;
  n.boundary = "6 m x 4 m field (line centres), not in the 2012 rule-book text (figure only): " + team2010 +
               "xPosOpponentGroundline = 3000, yPosLeftSideline = 2000; lines 50 mm: " + kRules2012 +
               " sec. 1.2 'Lines'";
  n.halfway = "halfway line, 50 mm: " + std::string(kRules2012) + " sec. 1.2 'Lines'";
  n.circle = "centre circle, outside diameter 1250 mm, 50 mm line -> line-centre radius 0.6 m: " +
             std::string(kRules2012) + " sec. 1.2 'Lines'; 64 segments";
  n.penalty_area = "penalty area 0.6 m x 2.2 m, not in the 2012 rule-book text (figure only): " + team2010 +
                   "xPosOpponentPenaltyArea = 2400, yPosLeftPenaltyArea = 1100";
  n.penalty_mark = "penalty mark 1.8 m from the goal line; the 2012 rules name a penalty mark but give its "
                   "distance only in a figure: " + team2010 + "mark at x = 1200 (also B-Human 2009 field.cfg, "
                   "github.com/alon/bhuman2009fork Config/Locations/Default/field.cfg)";
  n.post = "goal post centre (both goals yellow: " + std::string(kRules2012) +
           " sec. 1.3 'Field Colors'); y = +-0.75 m not confirmed in a rule book: " + team2010 +
           "yPosLeftGoal = 750, xPosOpponentGoalpost = 3050";
  n.carpet = "carpet 7.4 m x 5.4 m, i.e. 0.7 m border strip: " + std::string(kRules2012) + " sec. 1.1 "
             "'Field Construction'";
  return spl_field("RoboCup SPL field, 2012 rules", f, n);
}

/// The current field: 9 m x 6 m with a goal area and a penalty area (figure IDs A to K of the rule book).
VectorMap spl_current() {
  const std::string rules = kRulesCurrent;
  // SplFieldDimensions::spl_current(), by the rule book's figure IDs: field 9 m x 6 m (A, B); goal area
  // 0.6 m x 2.2 m (E, F); penalty area 1.65 m x 4.0 m (G, H); penalty marks at x = +-3.2, the penalty
  // cross 1.3 m from the goal line (I); centre circle 0.75 m (J = 1500 mm, to the line centre); border
  // strip 0.7 m (K). Goal inner width 1.5 m and post diameter 0.1 m (FieldGenerator/field_2020.json of
  // the rules repository) put the post centres at y = +-(0.75 + 0.05); x = 4.525: goal line plus half a
  // line width. Centre mark: "there is a dash at center field".
  const SplFieldDimensions f = SplFieldDimensions::spl_current();
  SplNotes n;
  n.boundary = "field 9000 mm x 6000 mm (A, B), lines 50 mm (C): " + rules;
  n.halfway = "halfway line: " + rules;
  n.circle = "centre circle diameter 1500 mm to the line centre (J): " + rules + "; 64 segments";
  n.goal_box = "goal area 600 mm x 2200 mm (E, F): " + rules;
  n.penalty_area = "penalty area 1650 mm x 4000 mm (G, H): " + rules;
  n.penalty_mark = "penalty cross 1300 mm from the goal line (I), size 100 mm (D): " + rules;
  n.center_mark = "centre dash ('there is a dash at center field'): " + rules;
  n.post = "goal post centre: inner width 1500 mm, post diameter 100 mm (rules repository "
           "FieldGenerator/field_2020.json; text: 'cylinders with a diameter of 100 mm'); x = 4.525 m, the "
           "goal line's outer edge, as in B-Human-format configs ('indoor SPL field 2020', "
           "xPosOpponentGoalPost = 4525); the post placement itself is only in a rule-book figure";
  n.carpet = "carpet 10.4 m x 7.4 m (common/spl_variables.tex TotalLength/TotalWidth), border strip 700 mm "
             "(K): " + rules;
  return spl_field("RoboCup SPL field, current rules (9 m x 6 m)", f, n);
}

// ------------------------------------------------------------------------------------------------
// Synthetic rooms
// ------------------------------------------------------------------------------------------------

/// 8 m x 8 m room, 0.2 m walls, four landmarks on the axes: D4 in its own frame, then rotated by 17°
/// and moved to (2.5, -1.5) so that neither the centre nor the axes are at a special place.
VectorMap square_room() {
  VectorMap m;
  m.name = "square_room";
  m.features.push_back(polygon({centerd_rectangle(4.0, 4.0), reversed(centerd_rectangle(3.8, 3.8))}, "polygon"));
  for (int k = 0; k < 4; ++k) {
    const double a = k * kPi / 2;
    m.features.push_back(point(2.0 * Vec(std::cos(a), std::sin(a)), "point"));
  }
  m = placed(std::move(m), Pose2d(Vec(2.5, -1.5), deg(17)));
  m.comments = {
      "square_room.wkt - generated by reorient_make_maps; do not edit.",
      "8 m x 8 m room (outer wall faces), walls 0.2 m thick, 4 point landmarks 2 m from the centre on the",
      "room's axes; built centred at the origin, then rotated by 17 deg and moved to (2.5, -1.5).",
      "Expected symmetry: D4 - rotation order n = 4 about (2.5, -1.5), 4 mirror axes through it at",
      "17, 62, 107 and 152 deg.",
  };
  return m;
}

/// Regular hexagon (circumradius 5 m, 0.2 m walls) with six pillars at 12° + k·60°: the pillars keep
/// the 60° rotations but break every mirror of the hexagon (its axes lie at multiples of 30°, and a
/// mirror about θ sends 12° to 2θ − 12°, which is 12° + k·60° only for θ ≡ 12° mod 30°).
VectorMap hexagon_arena() {
  constexpr double kCircumradius = 5.0, kWall = 0.2, kPillarRing = 3.0, kPillarRadius = 0.25;
  VectorMap m;
  m.name = "Hexagonal arena with chirally placed pillars (C6, no mirror axis)";
  // The inner wall face is parallel to the outer one at distance kWall: its apothem is kWall shorter,
  // so its circumradius is kWall / cos 30° shorter.
  const double inner = kCircumradius - kWall / std::cos(deg(30));
  m.features.push_back(polygon({regular_polygon(Vec::Zero(), kCircumradius, 6, 0.0),
                                reversed(regular_polygon(Vec::Zero(), inner, 6, 0.0))},
                               "wall",
                               "regular hexagon, circumradius 5 m (vertex at 0 deg in the arena frame), "
                               "walls 0.2 m thick"));
  for (int k = 0; k < 6; ++k) {
    const double a = deg(12 + 60 * k);
    // Each pillar's 16-gon is turned with its own position angle, so the 60° rotation maps pillar k onto
    // pillar k+1 vertex for vertex, not only centre onto centre.
    m.features.push_back(polygon({regular_polygon(kPillarRing * Vec(std::cos(a), std::sin(a)), kPillarRadius, 16, a)},
                                 "pillar",
                                 "round pillar (16-gon, radius 0.25 m) at radius 3 m, angle 12 + " +
                                     std::to_string(60 * k) + " deg from a hexagon vertex"));
  }
  return placed(std::move(m), Pose2d(Vec(1.0, 2.0), deg(5)));
}

/// L-shaped room, 10 m x 6 m with a 4 m x 3 m corner cut away and 0.2 m walls. The arms are 10 m x 3 m
/// and 6 m x 6 m, so no rotation or mirror (not even about a diagonal) maps it onto itself.
VectorMap l_room() {
  VectorMap m;
  m.name = "l_room";
  const Path outer = closed({Vec(0, 0), Vec(10, 0), Vec(10, 3), Vec(6, 3), Vec(6, 6), Vec(0, 6)});
  const Path inner =
      closed({Vec(0.2, 0.2), Vec(9.8, 0.2), Vec(9.8, 2.8), Vec(5.8, 2.8), Vec(5.8, 5.8), Vec(0.2, 5.8)});
  m.features.push_back(polygon({outer, reversed(inner)}, "polygon"));
  m.comments = {
      "l_room.wkt - generated by reorient_make_maps; do not edit.",
      "L-shaped room: outer 10 m x 6 m with the 4 m x 3 m corner at (6..10, 3..6) removed, walls 0.2 m thick.",
      "Expected symmetry: none - rotation order n = 1, no mirror axis.",
  };
  return m;
}

/// 8 m x 8 m square hall drawn as wall centre-line segments with a 1 m door centred in the south wall:
/// the door leaves exactly one mirror axis, the line x = 0 through the door's middle.
VectorMap square_hall_door() {
  constexpr double h = 4.0, door = 1.0;
  VectorMap m;
  m.name = "Square hall, 8 m x 8 m wall centre lines, 1 m door in the south wall (n = 1, one mirror axis x = 0)";
  const std::string note = "wall centre line";
  m.features.push_back(polyline({Vec(door / 2, -h), Vec(h, -h)}, "wall", "south wall, east of the door"));
  m.features.push_back(polyline({Vec(h, -h), Vec(h, h)}, "wall", note));
  m.features.push_back(polyline({Vec(h, h), Vec(-h, h)}, "wall", note));
  m.features.push_back(polyline({Vec(-h, h), Vec(-h, -h)}, "wall", note));
  m.features.push_back(polyline({Vec(-h, -h), Vec(-door / 2, -h)}, "wall", "south wall, west of the door"));
  return m;
}

// ------------------------------------------------------------------------------------------------
// ROS occupancy grid
// ------------------------------------------------------------------------------------------------

/// map_server trinary values: p = (255 − v) / 255 with negate 0, so 0 → 1.0 (occupied, > 0.65),
/// 254 → 0.004 (free, < 0.196) and 205 → 0.196078, just above free_thresh = 0.196 and far below
/// occupied_thresh: unknown.
constexpr unsigned char kOccupied = 0, kFree = 254, kUnknown = 205;

/// 10 m x 10 m hall (outer wall faces), 0.2 m walls, 0.4 m square pillars centred at (±2.5, ±2.5), a
/// 0.5 m band of unknown cells outside, 0.05 m cells.
///
/// The grid is classified in integer units of half a cell (0.025 m) about the hall centre, which lies on
/// a cell corner: cell centres are then the odd integers and every wall or pillar edge an even one, so no
/// centre lies on an edge and the classification is exactly invariant under the 8 symmetries of the
/// square (u, v) ↦ (±u, ±v), (±v, ±u).
cv::Mat ros_room_image() {
  constexpr int kCells = 220;                   // 11 m / 0.05 m
  constexpr int kOuter = 200, kInner = 192;     // 5.0 m and 4.8 m in half cells
  constexpr int kPillarCenter = 100, kPillarHalf = 8;  // 2.5 m and 0.2 m
  auto in_pillar = [](int a) { return std::abs(std::abs(a) - kPillarCenter) < kPillarHalf; };
  cv::Mat img(kCells, kCells, CV_8UC1);
  for (int r = 0; r < kCells; ++r) {
    // Row 0 is the top of the map: its centre is at y = (H − r − 0.5)·res above the bottom edge.
    const int v = 2 * (kCells - r) - 1 - kCells;
    for (int c = 0; c < kCells; ++c) {
      const int u = 2 * c + 1 - kCells;
      const int au = std::abs(u), av = std::abs(v);
      unsigned char value = kFree;
      if (au > kOuter || av > kOuter)
        value = kUnknown;
      else if (au > kInner || av > kInner || (in_pillar(u) && in_pillar(v)))
        value = kOccupied;
      img.at<unsigned char>(r, c) = value;
    }
  }
  return img;
}

/// Origin of the bottom-left corner so that the hall centre (the image centre, 5.5 m from the corner in
/// both directions) is at (1.3, −0.7) in world coordinates.
std::string ros_room_yaml() {
  constexpr double kResolution = 0.05, kHalfExtent = 5.5;
  const Vec center(1.3, -0.7);
  const Vec origin = center - Vec(kHalfExtent, kHalfExtent);
  return "image: ros_room.pgm\n"
         "resolution: " + coord(kResolution) + "\n"
         "origin: [" + coord(origin.x()) + ", " + coord(origin.y()) + ", " + coord(0.0) + "]\n"
         "negate: 0\n"
         "occupied_thresh: 0.65\n"
         "free_thresh: 0.196\n";
}

// ------------------------------------------------------------------------------------------------
// Command line
// ------------------------------------------------------------------------------------------------

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void write_all(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  write_text(dir / "spl_2012.geojson", to_geojson(spl_2012()));
  write_text(dir / "spl_current.geojson", to_geojson(spl_current()));
  write_text(dir / "square_room.wkt", to_wkt(square_room()));
  write_text(dir / "hexagon_arena.geojson", to_geojson(hexagon_arena()));
  write_text(dir / "l_room.wkt", to_wkt(l_room()));
  write_text(dir / "square_hall_door.geojson", to_geojson(square_hall_door()));
  write_text(dir / "ros_room.yaml", ros_room_yaml());
  const std::filesystem::path pgm = dir / "ros_room.pgm";
  if (!cv::imwrite(pgm.string(), ros_room_image(), {cv::IMWRITE_PXM_BINARY, 1}))
    throw std::runtime_error("cannot write " + pgm.string());
}

void usage(std::ostream& out) {
  out << "usage: reorient_make_maps OUTDIR\n"
         "Writes the bundled example maps (spl_2012.geojson, spl_current.geojson, square_room.wkt,\n"
         "hexagon_arena.geojson, l_room.wkt, square_hall_door.geojson, ros_room.yaml, ros_room.pgm)\n"
         "into OUTDIR, creating it if needed. The output is identical on every run.\n";
}

}  // namespace
}  // namespace reorient

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) {
    reorient::usage(std::cout);
    return 0;
  }
  if (args.size() != 1 || args[0].empty() || args[0][0] == '-') {
    std::cerr << "reorient_make_maps: "
              << (args.empty() ? "missing OUTDIR" : args.size() > 1 ? "expected exactly one argument"
                                                                    : "unknown option '" + args[0] + "'")
              << "\n";
    reorient::usage(std::cerr);
    return 2;
  }
  try {
    reorient::write_all(args[0]);
  } catch (const std::exception& e) {
    std::cerr << "reorient_make_maps: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
