#include "reorient/map/landmarks.hpp"

#include <algorithm>
#include <cmath>

#include "reorient/error.hpp"

namespace reorient {
namespace {

double signed_area(const Ring& r) {
  double a = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto& p = r[i];
    const auto& q = r[(i + 1) % r.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a / 2;
}

/// Area centroid of a ring; the vertex mean when the area vanishes.
Eigen::Vector2d centroid(const Ring& r) {
  const double a = signed_area(r);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : r) mean += p;
  mean /= double(r.size());
  if (std::abs(a) < 1e-12) return mean;
  // Relative to the vertex mean, for accuracy far from the origin.
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Eigen::Vector2d p = r[i] - mean, q = r[(i + 1) % r.size()] - mean;
    const double cross = p.x() * q.y() - q.x() * p.y();
    c += (p + q) * cross;
  }
  return mean + c / (6 * a);
}

std::string where(const Map& map) { return map.source.empty() ? std::string("<map>") : map.source; }

}  // namespace

Ring floor_ring(const Map& map, const std::string& floor_label) {
  REORIENT_CHECK(!floor_label.empty(), "floor_ring: floor_label must not be empty");
  const MapElement* found = nullptr;
  for (const auto& e : map.elements) {
    if (e.label != floor_label || e.kind != MapElement::Kind::Polygon) continue;
    if (found)
      throw InputError(detail::concat(where(map), ": more than one polygon labelled '", floor_label, "' (",
                                      found->source, ", ", e.source, "); the floor must be one polygon"));
    found = &e;
  }
  if (!found) throw InputError(detail::concat(where(map), ": no polygon labelled '", floor_label, "' for the floor"));
  Ring ring = found->polygon.outer;
  double best = -1;
  for (const auto& h : found->polygon.holes) {
    const double a = std::abs(signed_area(h));
    if (a > best) best = a, ring = h;
  }
  if (ring.size() >= 2 && (ring.front() - ring.back()).norm() == 0) ring.pop_back();
  if (signed_area(ring) < 0) std::reverse(ring.begin(), ring.end());
  return ring;
}

LandmarkMap<double> landmark_map(const Map& map, const LandmarkMapOptions& options) {
  for (const auto& l : options.centroid_labels)
    REORIENT_CHECK(!l.empty(), "landmark_map: centroid_labels must not contain an empty label");
  std::vector<Landmark<double>> lms;
  std::vector<std::string> names = options.centroid_labels;
  for (std::size_t k = 0; k < options.centroid_labels.size(); ++k) {
    for (const auto& e : map.elements) {
      if (e.label != options.centroid_labels[k]) continue;
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      if (e.kind == MapElement::Kind::Polygon) {
        c = centroid(e.polygon.outer);
      } else {
        for (const auto& v : e.vertices) c += v;
        c /= double(std::max<std::size_t>(1, e.vertices.size()));
      }
      lms.push_back(Landmark<double>{c, static_cast<int>(k)});
    }
  }
  const Ring floor = floor_ring(map, options.floor_label);
  if (options.floor_corners) {
    names.push_back(options.corner_class_name);
    for (const auto& v : floor) lms.push_back(Landmark<double>{v, static_cast<int>(options.centroid_labels.size())});
  }
  if (lms.empty()) throw InputError(detail::concat(where(map), ": no landmark for the given labels"));
  return LandmarkMap<double>(std::move(lms), floor, std::move(names));
}

}  // namespace reorient
