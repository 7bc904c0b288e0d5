// The symmetry group is a property of the map's geometry, not of how it is written down: the same
// answer whatever the vertex order, ring start, polyline direction, subdivision, repeated vertices,
// label names, element order and (proper or improper) rigid motion; centre hypotheses that survive a
// stutter or a doubled wall; and an answer that is always a group (no mirror axes or exactly n).
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cmath>

#include "map_builders.hpp"
#include "reorient/map/analyze.hpp"
#include "support/generators.hpp"

using namespace reorient;
using reorient::testing::regular_polygon;
using reorient::testing::replicated_wedge;
using reorient::testing::scalar_in;
using reorient::testing::WedgeSpec;

namespace {

constexpr double kEps = 0.05;

/// A hall: an n-gon wall ring (outer and inner ring, a polygon with a hole) about the origin and a
/// replicated wedge of landmarks and segments inside it, C_n or D_n.
Map hall(const WedgeSpec& spec) {
  Map m = replicated_wedge(spec);
  const double r = spec.radius * 1.3;
  // A half turn's hall is a rectangle (a 2-gon is no ring).
  const auto ring = [&](double s) {
    if (spec.n > 2) return regular_polygon(spec.n, s);
    return std::vector<Eigen::Vector2d>{{-s, -0.6 * s}, {s, -0.6 * s}, {s, 0.6 * s}, {-s, 0.6 * s}};
  };
  m.add_polygon({ring(r), {ring(0.92 * r)}}, "wall");
  return m;
}

WedgeSpec random_spec() {
  WedgeSpec spec;
  spec.n = *rc::gen::inRange(2, 9);
  spec.dihedral = *rc::gen::arbitrary<bool>();
  spec.seed = *rc::gen::inRange(1u, 1000000u);
  spec.points = *rc::gen::inRange(1, 5);
  spec.segments = *rc::gen::inRange(1, 4);
  spec.labels = *rc::gen::inRange(1, 4);
  spec.radius = *scalar_in(3.0, 12.0);
  return spec;
}

void require_same_group(const MapSymmetry& a, const MapSymmetry& b, const Eigen::Vector2d& b_centre_expected) {
  RC_ASSERT(a.group.order() == b.group.order());
  RC_ASSERT(a.group.mirror_axes().size() == b.group.mirror_axes().size());
  if (a.group.order() > 1) RC_ASSERT((b.group.center() - b_centre_expected).norm() < kEps / 5);
}

/// Axes of D_n are n directions spaced π/n.
bool spaced(const SymmetryGroupd& g, double tol) {
  const auto& axes = g.mirror_axes();
  for (const auto& a : axes) {
    const double k = std::remainder(a.angle - axes.front().angle, pi_v<double>) / (pi_v<double> / g.order());
    if (std::abs(k - std::round(k)) * (pi_v<double> / g.order()) > tol) return false;
  }
  return true;
}

/// A square hall of side `side` as ONE closed line string, as a hand-drawn map might have it.
Map square_line_string(double side) {
  const double h = side / 2;
  Map m;
  m.add_polyline({{-h, -h}, {h, -h}, {h, h}, {-h, h}, {-h, -h}}, "wall");
  return m;
}

}  // namespace

TEST_CASE("the group does not depend on how the map is written down", "[analyze][property]") {
  rc::prop("reversed, ring starts moved, subdivided, stuttered, renamed and shuffled, mirrored", [] {
    const WedgeSpec spec = random_spec();
    const Map map = hall(spec);
    const MapSymmetry a = analyze(map, AnalyzeParams{kEps});
    RC_ASSERT(a.group.order() == spec.n);
    const Eigen::Vector2d c = a.group.center();
    require_same_group(a, analyze(testing::reversed(map), AnalyzeParams{kEps}), c);
    require_same_group(a, analyze(testing::ring_starts_moved(map, *rc::gen::inRange(1, 9)), AnalyzeParams{kEps}), c);
    require_same_group(a, analyze(testing::subdivided(map), AnalyzeParams{kEps}), c);
    require_same_group(a, analyze(testing::stuttered(map, *rc::gen::inRange(1, 41), spec.seed), AnalyzeParams{kEps}), c);
    require_same_group(a, analyze(testing::renamed_and_shuffled(map, spec.seed), AnalyzeParams{kEps}), c);
    // An improper motion: the mirror image, turned and moved.
    const double angle = *scalar_in(-pi_v<double>, pi_v<double>);
    const Eigen::Vector2d t(*scalar_in(-50.0, 50.0), *scalar_in(-50.0, 50.0));
    const Eigen::Vector2d mirrored_c(c.x(), -c.y());
    require_same_group(a, analyze(transformed(testing::mirrored(map), angle, t), AnalyzeParams{kEps}),
                       Eigen::Rotation2Dd(angle) * mirrored_c + t);
  });
}

TEST_CASE("the answer is a group: no mirror axes or exactly n, spaced pi/n", "[analyze][property]") {
  rc::prop("jittered halls close to the tolerance", [] {
    const WedgeSpec spec = random_spec();
    // Noise up to 0.95 ε: some elements of the group pass by a hair, others fail by one.
    const double noise = *scalar_in(0.3, 0.95) * kEps;
    const MapSymmetry s = analyze(testing::jittered(hall(spec), noise, spec.seed + 1), AnalyzeParams{kEps});
    const std::size_t axes = s.group.mirror_axes().size();
    RC_ASSERT(axes == 0 || axes == static_cast<std::size_t>(s.group.order()));
    RC_ASSERT(spaced(s.group, 0.01));
    for (const auto& a : s.group.mirror_axes()) RC_ASSERT((a.point - s.group.center()).norm() < 1e-9);
  });
}

TEST_CASE("a square hall drawn as one line string with a corner repeated 40 times is D_4", "[analyze]") {
  Map m = square_line_string(10.0);
  m.elements[0].vertices.insert(m.elements[0].vertices.begin() + 1, 40, m.elements[0].vertices[1]);
  const MapSymmetry s = analyze(m, AnalyzeParams{0.05});
  CHECK(s.group.order() == 4);
  CHECK(s.group.mirror_axes().size() == 4);
  CHECK(s.group.center().norm() < 1e-6);
}

TEST_CASE("a wall drawn twice does not move the centre the analysis finds", "[analyze]") {
  // The doubled east wall pulls the length centroid 1 m east, beyond the coarse test; the enclosing
  // circle and the bounding box stay put.
  Map m = square_line_string(10.0);
  m.add_polyline({{5, -5}, {5, 5}}, "wall");
  const MapSymmetry s = analyze(m, AnalyzeParams{0.05});
  CHECK(s.group.order() == 4);
  CHECK(s.group.mirror_axes().size() == 4);
  CHECK(s.group.center().norm() < 1e-6);
}

TEST_CASE("a nearly square rectangle reports C_2 with its mirrors and the missed quarter turn", "[analyze]") {
  Map m;
  m.add_polygon({{{-5.0, -5.15}, {5.0, -5.15}, {5.0, 5.15}, {-5.0, 5.15}}, {}}, "wall");
  const MapSymmetry s = analyze(m, AnalyzeParams{0.1});
  CHECK(s.group.order() == 2);
  CHECK(s.group.mirror_axes().size() == 2);
  REQUIRE(s.nearest_miss);
  CHECK(s.nearest_miss->order == 4);
  CHECK(s.nearest_miss->residual > 0.1);
  CHECK(s.nearest_miss->residual < 0.3);
  bool listed = false;
  for (const NearestMiss& miss : s.nearest_misses)
    listed = listed || (miss.kind == NearestMiss::Kind::rotation && miss.order == 4);
  CHECK(listed);
}

TEST_CASE("partial symmetry: a desk in a square hall is reported as the part that does not match", "[analyze]") {
  Map m = square_line_string(10.0);
  m.add_polygon({{{2.0, 1.2}, {3.0, 1.2}, {3.0, 1.8}, {2.0, 1.8}}, {}}, "wall");  // 3.2 m of 43.2 m drawn
  const MapSymmetry strict = analyze(m, AnalyzeParams{0.05});
  CHECK(strict.group.order() == 1);
  for (const ElementMatch& e : strict.element_matches) {
    CHECK(e.coverage == 1);
    CHECK(e.mismatches.empty());
  }
  AnalyzeParams partial{0.05};
  partial.coverage = 0.85;
  const MapSymmetry s = analyze(m, partial);
  CHECK(s.group.order() == 4);
  CHECK(s.group.mirror_axes().size() == 4);
  CHECK(s.group.center().norm() < 0.05);
  REQUIRE(s.element_matches.size() == 3 + 4);
  for (const ElementMatch& e : s.element_matches) {
    CHECK(e.coverage > 0.85);
    CHECK(e.coverage < 0.95);
    REQUIRE_FALSE(e.mismatches.empty());
    const Mismatch& desk = e.mismatches.front();
    CHECK((desk.center - Eigen::Vector2d(2.5, 1.5)).norm() < 0.2);
    CHECK(desk.extent_m == Approx(std::hypot(1.0, 0.6)).margin(0.05));
    CHECK(desk.fraction == Approx(3.2 / 43.2).margin(0.01));
  }
  // Asking for more coverage than the hall has gives the strict answer back.
  partial.coverage = 0.95;
  CHECK(analyze(m, partial).group.order() == 1);
  partial.coverage = 0;
  CHECK_THROWS_WITH(analyze(m, partial), Catch::Contains("coverage"));
}

TEST_CASE("corners give the centre and the axes where clutter moves every centroid", "[analyze]") {
  // A 10 m square hall with a 9 m line of one label running out of it: the centroids, the bounding box
  // and the enclosing circle all move by metres, and the line's far half dominates the angular
  // histogram. The hall's four corners (one kind: 90°) imply its centre as the midpoint of either
  // diagonal pair, and the axes through them and through their pairs' midpoints.
  Map m = square_line_string(10.0);
  m.add_polyline({{5, 2}, {8, 2.6}, {11, 2.2}, {14, 3.1}}, "wall");
  AnalyzeParams partial{0.05};
  partial.coverage = 0.8;
  const MapSymmetry s = analyze(m, partial);
  CHECK(s.group.order() == 4);
  CHECK(s.group.mirror_axes().size() == 4);
  CHECK(s.group.center().norm() < 0.01);
  // The same with the hall moved and mirrored.
  const MapSymmetry moved = analyze(transformed(testing::mirrored(m), 0.4, Eigen::Vector2d(-7, 3)), partial);
  CHECK(moved.group.order() == 4);
  CHECK(moved.group.mirror_axes().size() == 4);
  CHECK((moved.group.center() - Eigen::Vector2d(-7, 3)).norm() < 0.01);
}

TEST_CASE("at coverage 1 every element found matches the whole map", "[analyze][property]") {
  rc::prop("element_matches: coverage 1, no mismatches, one per element", [] {
    const WedgeSpec spec = random_spec();
    const MapSymmetry s = analyze(hall(spec), AnalyzeParams{kEps});
    RC_ASSERT(s.element_matches.size() == static_cast<std::size_t>(s.group.order() - 1) + s.group.mirror_axes().size());
    for (const ElementMatch& e : s.element_matches) {
      RC_ASSERT(e.coverage == 1.0);
      RC_ASSERT(e.mismatches.empty());
    }
  });
}
