#include "analysis/centre_candidates.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <utility>
#include <tuple>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Min_circle_2.h>
#include <CGAL/Min_circle_2_traits_2.h>
#include <CGAL/Random.h>
#include <CGAL/convex_hull_2.h>
#include <Eigen/Geometry>

#include "reorient/geometry/angle.hpp"

namespace reorient::analysis {

namespace {

/// Kinds of feature (a label's points, its line ends, its corners of one angle) with at most this many
/// members are "rare": each pair of them may be twins.
constexpr std::size_t kRarePoints = 6;
/// Rotation orders whose centre a pair of twin points implies (beyond the half turn's midpoint).
constexpr int kPairOrders = 8;

/// The centre of the smallest circle holding every vertex: fixed by every isometry of the map, and moved
/// only by what changes the map's outline (not by anything inside it). Computed on the convex hull
/// (robust predicates), the circle itself with exact constructions.
Eigen::Vector2d enclosing_circle_centre(const LabelledGeometry& g) {
  using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
  std::vector<Epick::Point_2> vertices, hull;
  for (const LabelGeometry& l : g.labels) {
    for (const Segment& s : l.segments) {
      vertices.emplace_back(s.a.x(), s.a.y());
      vertices.emplace_back(s.b.x(), s.b.y());
    }
    for (const Eigen::Vector2d& p : l.points) vertices.emplace_back(p.x(), p.y());
  }
  CGAL::convex_hull_2(vertices.begin(), vertices.end(), std::back_inserter(hull));
  std::vector<Epeck::Point_2> exact;
  for (const auto& p : hull) exact.emplace_back(p.x(), p.y());
  // Sorted, and a fixed generator: the same outline gives the same circle whatever the vertex order.
  std::sort(exact.begin(), exact.end(), [](const Epeck::Point_2& a, const Epeck::Point_2& b) {
    return CGAL::compare_xy(a, b) == CGAL::SMALLER;
  });
  CGAL::Random random(12345);
  const CGAL::Min_circle_2<CGAL::Min_circle_2_traits_2<Epeck>> circle(exact.begin(), exact.end(), true, random);
  const auto c = circle.circle().center();
  return {CGAL::to_double(c.x()), CGAL::to_double(c.y())};
}

/// The centres c for which the rotation by `angle` about c takes p to q.
Eigen::Vector2d rotation_centre(const Eigen::Vector2d& p, const Eigen::Vector2d& q, double angle) {
  // q − c = R(p − c)  ⇔  (I − R) c = q − R p; I − R is invertible for angle ≠ 0.
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(angle).toRotationMatrix();
  return (Eigen::Matrix2d::Identity() - r).inverse() * (q - r * p);
}

bool lex_less(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::make_tuple(a.x(), a.y()) < std::make_tuple(b.x(), b.y());
}

/// The centres a pair of twin features implies: their midpoint for a half turn, and the two apexes for
/// turns by ±2π/k, k = 3 … kPairOrders.
void pair_centres(const Eigen::Vector2d& p, const Eigen::Vector2d& q, std::vector<Eigen::Vector2d>& out) {
  out.push_back(0.5 * (p + q));
  for (int n = 3; n <= kPairOrders; ++n) {
    out.push_back(rotation_centre(p, q, 2 * pi_v<double> / n));
    out.push_back(rotation_centre(p, q, -2 * pi_v<double> / n));
  }
}

/// Salient places of a label's drawing, by kind: the open ends of its lines (door jambs, the ends of a
/// free-standing wall) and its corners, binned by the angle between their two edges (15° bins; a joint
/// of a split edge turns by nothing and is no corner). Every isometry maps a kind onto itself, and
/// neither the order, direction nor subdivision of the drawing changes what is found.
std::map<int, std::vector<Eigen::Vector2d>> salient_places(const LabelGeometry& l) {
  std::map<std::pair<double, double>, std::vector<Eigen::Vector2d>> edges;  // per vertex: unit directions away from it
  for (const Segment& s : l.segments) {
    const Eigen::Vector2d d = (s.b - s.a).normalized();
    edges[{s.a.x(), s.a.y()}].push_back(d);
    edges[{s.b.x(), s.b.y()}].push_back(-d);
  }
  constexpr int kEnd = -1;
  std::map<int, std::vector<Eigen::Vector2d>> out;
  for (const auto& [v, directions] : edges) {
    const Eigen::Vector2d p(v.first, v.second);
    if (directions.size() == 1) out[kEnd].push_back(p);
    if (directions.size() != 2) continue;
    const double between = std::acos(std::clamp(directions[0].dot(directions[1]), -1.0, 1.0));
    const int bin = static_cast<int>(std::floor(between / (pi_v<double> / 12)));
    if (bin < 11) out[bin].push_back(p);  // below 165°: a corner
  }
  return out;
}

}  // namespace

std::vector<std::vector<Eigen::Vector2d>> rare_features(const LabelledGeometry& g) {
  std::vector<std::vector<Eigen::Vector2d>> out;
  for (const LabelGeometry& l : g.labels) {
    std::vector<std::vector<Eigen::Vector2d>> kinds{l.points};
    for (auto& [bin, places] : salient_places(l)) kinds.push_back(std::move(places));
    for (std::vector<Eigen::Vector2d>& kind : kinds)
      if (!kind.empty() && kind.size() <= kRarePoints) out.push_back(std::move(kind));
  }
  return out;
}

std::vector<Eigen::Vector2d> centre_candidates(const LabelledGeometry& g,
                                               const std::vector<std::vector<Eigen::Vector2d>>& features,
                                               double merge_distance) {
  std::vector<Eigen::Vector2d> ordered{g.centroid, enclosing_circle_centre(g)};
  if (g.area_centroid) ordered.push_back(*g.area_centroid);

  // Per label, and from the rare labels' point pairs: in coordinate order, so that neither the labels'
  // names nor the elements' order decide which of two equally good candidates is tried first.
  std::vector<Eigen::Vector2d> labelled, pairs;
  for (const LabelGeometry& l : g.labels) {
    if (g.labels.size() > 1) {
      const CentroidMoment m = centroid_moment(l);
      if (m.weight() > 0) labelled.push_back(m.sum / m.weight());
    }
  }
  for (const std::vector<Eigen::Vector2d>& kind : features) {
    if (kind.size() < 2) continue;
    for (std::size_t i = 0; i < kind.size(); ++i)
      for (std::size_t j = i + 1; j < kind.size(); ++j)
        if ((kind[j] - kind[i]).norm() > merge_distance) pair_centres(kind[i], kind[j], pairs);
  }
  std::sort(labelled.begin(), labelled.end(), lex_less);
  std::sort(pairs.begin(), pairs.end(), lex_less);
  ordered.insert(ordered.end(), labelled.begin(), labelled.end());
  // The bounding box's centre is a symmetry centre for even orders only (a triangle's box is not
  // centred on it), so it comes after every source that holds for all orders.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Sample& s : g.samples) {
    lo = lo.cwiseMin(s.p);
    hi = hi.cwiseMax(s.p);
  }
  ordered.push_back(0.5 * (lo + hi));
  ordered.insert(ordered.end(), pairs.begin(), pairs.end());

  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector2d& c : ordered) {
    if (!c.allFinite()) continue;
    if (std::none_of(out.begin(), out.end(), [&](const Eigen::Vector2d& o) { return (o - c).norm() <= merge_distance; }))
      out.push_back(c);
  }
  return out;
}

}  // namespace reorient::analysis
