#pragma once
/// @file
/// SplFieldModel: the landmarks a NAO perceives on a RoboCup SPL field, built from the field dimensions.
///
/// Frame: origin at the field centre, x along the long axis (towards one goal), y to the left of +x,
/// metres, all dimensions to the centre of the lines — the frame and figures of
/// examples/maps/spl_2012.geojson and spl_current.geojson (sources in examples/maps/README.md).
///
/// The field is 2-fold symmetric about its centre: every landmark L has a twin −L of the same kind, the
/// two goals carry the same label, and symmetry_group() returns C_2 about the origin. Landmarks are
/// generated in ± pairs from the same magnitudes, so the symmetry is exact in floating point: this is
/// what lets the sensor model give a pose and its twin the same likelihood to rounding.

#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "reorient/enum_names.hpp"
#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace reorient {

/// A box drawn against each goal line (the goal area, the penalty area): depth into the field along x
/// and width along y, both to line centres [m].
struct SplBoxDimensions {
  double depth{0};
  double width{0};
};

/// Dimensions of an SPL field [m], to the centre of the lines.
struct SplFieldDimensions {
  double field_length{6.0};          ///< between the goal lines
  double field_width{4.0};           ///< between the side lines
  double line_width{0.05};           ///< painted line width (for the percept simulator's detectability only)
  double center_circle_radius{0.6};  ///< to the line centre
  double penalty_mark_x{1.2};        ///< |x| of the penalty marks (on y = 0)
  double goal_post_x{3.05};          ///< |x| of the goal post centres
  double goal_post_y{0.75};          ///< |y| of the goal post centres
  double border_strip{0.7};          ///< carpet beyond the lines on every side
  SplBoxDimensions penalty_area{0.6, 2.2};
  std::optional<SplBoxDimensions> goal_area;  ///< the small box of the current rules; absent in 2012
  bool center_mark{false};                    ///< a mark at the centre (current rules)

  /// The 2012 field of the thesis: 6 m × 4 m, one 0.6 m × 2.2 m box (then called the penalty area),
  /// penalty marks 1.8 m from the goal line, centre circle radius 0.6 m, posts at (±3.05, ±0.75).
  static SplFieldDimensions spl_2012() { return SplFieldDimensions{}; }

  /// The current field: 9 m × 6 m, goal area 0.6 × 2.2, penalty area 1.65 × 4.0, penalty marks at ±3.2,
  /// centre circle radius 0.75, centre mark, posts at (±4.525, ±0.8).
  static SplFieldDimensions spl_current() {
    SplFieldDimensions d;
    d.field_length = 9.0;
    d.field_width = 6.0;
    d.center_circle_radius = 0.75;
    d.penalty_mark_x = 3.2;
    d.goal_post_x = 4.525;
    d.goal_post_y = 0.8;
    d.border_strip = 0.7;
    d.penalty_area = {1.65, 4.0};
    d.goal_area = SplBoxDimensions{0.6, 2.2};
    d.center_mark = true;
    return d;
  }

  /// Throws InvalidArgument naming the first dimension that is not finite, not positive, or does not fit.
  void validate() const {
    positive("field_length", field_length);
    positive("field_width", field_width);
    positive("line_width", line_width);
    positive("center_circle_radius", center_circle_radius);
    positive("penalty_mark_x", penalty_mark_x);
    positive("goal_post_x", goal_post_x);
    positive("goal_post_y", goal_post_y);
    REORIENT_CHECK(std::isfinite(border_strip) && border_strip >= 0,
                   "SplFieldDimensions: border_strip must be finite and >= 0, got ", border_strip);
    REORIENT_CHECK(center_circle_radius < field_width / 2 && center_circle_radius < field_length / 2,
                   "SplFieldDimensions: center_circle_radius must fit in the field, got ", center_circle_radius);
    REORIENT_CHECK(penalty_mark_x < field_length / 2,
                   "SplFieldDimensions: penalty_mark_x must lie inside the field, got ", penalty_mark_x);
    REORIENT_CHECK(goal_post_y < field_width / 2,
                   "SplFieldDimensions: goal_post_y must be less than half the field width, got ", goal_post_y);
    box("penalty_area", penalty_area);
    if (goal_area) {
      box("goal_area", *goal_area);
      REORIENT_CHECK(goal_area->depth < penalty_area.depth && goal_area->width < penalty_area.width,
                     "SplFieldDimensions: goal_area must lie inside penalty_area, got ", goal_area->depth, " x ",
                     goal_area->width);
    }
  }

 private:
  static void positive(const char* name, double v) {
    REORIENT_CHECK(std::isfinite(v) && v > 0, "SplFieldDimensions: ", name, " must be finite and > 0, got ", v);
  }
  void box(const char* name, const SplBoxDimensions& b) const {
    positive(name, b.depth);
    positive(name, b.width);
    REORIENT_CHECK(b.depth < field_length / 2 && b.width < field_width, "SplFieldDimensions: ", name,
                   " must fit in one half of the field, got ", b.depth, " x ", b.width);
  }
};

/// Kind of a line intersection, named by its shape.
enum class IntersectionType { l, t, x };

template <>
struct EnumNames<IntersectionType> {
  static constexpr std::array<std::pair<const char*, IntersectionType>, 3> values{{
    {"L", IntersectionType::l},
    {"T", IntersectionType::t},
    {"X", IntersectionType::x},
  }};
};

/// The angular period of an intersection's orientation: an L or a T looks the same only after a full
/// turn, an X after a quarter turn.
template <class Scalar>
Scalar intersection_period(IntersectionType t) {
  return t == IntersectionType::x ? pi_v<Scalar> / Scalar(2) : Scalar(2) * pi_v<Scalar>;
}

/// Difference a − b of two intersection orientations modulo the type's period, in [−period/2, period/2).
template <class Scalar>
Scalar intersection_orientation_diff(IntersectionType t, Scalar a, Scalar b) {
  using std::floor;
  const Scalar period = intersection_period<Scalar>(t);
  if (t != IntersectionType::x) return angle_diff(a, b);
  const Scalar d = a - b;
  return d - period * floor(d / period + Scalar(0.5));
}

template <class Scalar>
struct LineSegment {
  Eigen::Matrix<Scalar, 2, 1> a, b;
};

/// A line intersection. Orientation convention (map frame, radians):
///  - L: the bisector of the two arms, pointing into the corner (along the arms);
///  - T: the stem, pointing from the bar along the stem;
///  - X: one of the arms (defined modulo π/2).
template <class Scalar>
struct LineIntersection {
  Eigen::Matrix<Scalar, 2, 1> position;
  IntersectionType type;
  Scalar orientation;
};

template <class Scalar>
struct Circle {
  Eigen::Matrix<Scalar, 2, 1> center;
  Scalar radius;
};

/// Distance from p to the segment [a, b].
template <class Scalar>
Scalar distance_to_segment(const Eigen::Matrix<Scalar, 2, 1>& p, const LineSegment<Scalar>& s) {
  const Eigen::Matrix<Scalar, 2, 1> ab = s.b - s.a;
  const Scalar len2 = ab.squaredNorm();
  Scalar u = len2 > Scalar(0) ? (p - s.a).dot(ab) / len2 : Scalar(0);
  u = u < Scalar(0) ? Scalar(0) : (u > Scalar(1) ? Scalar(1) : u);
  return (p - (s.a + u * ab)).norm();
}

template <class Scalar>
class SplFieldModel {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Segment = LineSegment<Scalar>;
  using Intersection = LineIntersection<Scalar>;

  /// Builds the landmarks; throws InvalidArgument (from SplFieldDimensions::validate) on bad dimensions.
  explicit SplFieldModel(const SplFieldDimensions& dims = SplFieldDimensions::spl_2012()) : dims_(dims) {
    dims_.validate();
    build();
  }

  const SplFieldDimensions& dimensions() const { return dims_; }
  Scalar half_length() const { return Scalar(dims_.field_length / 2); }
  Scalar half_width() const { return Scalar(dims_.field_width / 2); }
  /// Half extents of the carpet (field plus border strip).
  Vector2 carpet_half_extent() const {
    return Vector2(Scalar(dims_.field_length / 2 + dims_.border_strip),
                   Scalar(dims_.field_width / 2 + dims_.border_strip));
  }
  bool on_carpet(const Vector2& p) const {
    using std::abs;
    const Vector2 h = carpet_half_extent();
    return abs(p.x()) <= h.x() && abs(p.y()) <= h.y();
  }

  /// The four goal posts. One label for all: the goals are indistinguishable.
  const std::vector<Vector2>& goal_posts() const { return posts_; }
  /// Straight field lines (boundary, halfway line, boxes); the centre circle is separate.
  const std::vector<Segment>& lines() const { return lines_; }
  const std::vector<Intersection>& intersections() const { return intersections_; }
  const Circle<Scalar>& center_circle() const { return circle_; }
  const std::vector<Vector2>& penalty_marks() const { return marks_; }
  bool has_center_mark() const { return dims_.center_mark; }

  /// Distance from a map point to the nearest painted line, the centre circle included.
  Scalar distance_to_nearest_line(const Vector2& p) const {
    using std::abs;
    Scalar best = abs((p - circle_.center).norm() - circle_.radius);
    for (const auto& s : lines_) {
      const Scalar d = distance_to_segment(p, s);
      if (d < best) best = d;
    }
    return best;
  }

  /// The rotational symmetry of the field: C_2 about its centre (thesis §3.2, eq. 3.15).
  SymmetryGroup<Scalar> symmetry_group() const { return SymmetryGroup<Scalar>(2, Vector2::Zero()); }

 private:
  void add_line(double ax, double ay, double bx, double by) {
    lines_.push_back(Segment{Vector2(Scalar(ax), Scalar(ay)), Vector2(Scalar(bx), Scalar(by))});
  }
  // Adds an intersection and its twin (−p, orientation + π); the orientation is atan2 of a direction
  // given as (dx, dy) so that the twin's is computed from (−dx, −dy) with the same rounding.
  void add_intersection_pair(IntersectionType t, double x, double y, double dx, double dy) {
    using std::atan2;
    intersections_.push_back(Intersection{Vector2(Scalar(x), Scalar(y)), t, Scalar(atan2(dy, dx))});
    intersections_.push_back(Intersection{Vector2(Scalar(-x), Scalar(-y)), t, Scalar(atan2(-dy, -dx))});
  }

  void build() {
    const double hl = dims_.field_length / 2, hw = dims_.field_width / 2;
    // Goal posts, both goals, same label.
    for (const double s : {1.0, -1.0})
      for (const double t : {1.0, -1.0})
        posts_.emplace_back(Scalar(s * dims_.goal_post_x), Scalar(t * dims_.goal_post_y));
    // Boundary and halfway line.
    add_line(-hl, -hw, hl, -hw);
    add_line(hl, -hw, hl, hw);
    add_line(hl, hw, -hl, hw);
    add_line(-hl, hw, -hl, -hw);
    add_line(0, -hw, 0, hw);
    // Corners: L, pointing into the field.
    add_intersection_pair(IntersectionType::l, hl, hw, -1, -1);
    add_intersection_pair(IntersectionType::l, hl, -hw, -1, 1);
    // Halfway line on the side lines: T, stem into the field.
    add_intersection_pair(IntersectionType::t, 0, hw, 0, -1);
    // Centre circle crossing the halfway line: X (arms along the line and the circle's tangent).
    add_intersection_pair(IntersectionType::x, 0, dims_.center_circle_radius, 1, 0);
    // The boxes against both goal lines.
    std::vector<SplBoxDimensions> boxes{dims_.penalty_area};
    if (dims_.goal_area) boxes.push_back(*dims_.goal_area);
    for (const auto& b : boxes) {
      const double fx = hl - b.depth, by = b.width / 2;
      for (const double s : {1.0, -1.0}) {
        add_line(s * hl, s * by, s * fx, s * by);
        add_line(s * fx, s * by, s * fx, -s * by);
        add_line(s * fx, -s * by, s * hl, -s * by);
      }
      // Where the box meets the goal line: T, stem into the field (−x at the +x goal).
      add_intersection_pair(IntersectionType::t, hl, by, -1, 0);
      add_intersection_pair(IntersectionType::t, hl, -by, -1, 0);
      // Front corners of the box: L, arms towards the goal line and towards y = 0.
      add_intersection_pair(IntersectionType::l, fx, by, 1, -1);
      add_intersection_pair(IntersectionType::l, fx, -by, 1, 1);
    }
    circle_ = Circle<Scalar>{Vector2::Zero(), Scalar(dims_.center_circle_radius)};
    marks_.emplace_back(Scalar(dims_.penalty_mark_x), Scalar(0));
    marks_.emplace_back(Scalar(-dims_.penalty_mark_x), Scalar(0));
  }

  SplFieldDimensions dims_;
  std::vector<Vector2> posts_;
  std::vector<Segment> lines_;
  std::vector<Intersection> intersections_;
  Circle<Scalar> circle_{Vector2::Zero(), Scalar(0)};
  std::vector<Vector2> marks_;
};

}  // namespace reorient
