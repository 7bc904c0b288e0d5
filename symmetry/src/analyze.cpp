#include "reorient/map/analyze.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "analysis/centre_candidates.hpp"
#include "analysis/labelled_geometry.hpp"
#include "analysis/nearest_geometry.hpp"
#include "analysis/refine.hpp"
#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"

namespace reorient {

using analysis::NearestGeometry;
using analysis::PlaneIsometry;
using analysis::SymmetryEstimate;

namespace {

constexpr double kPi = pi_v<double>;
/// Angular bins of the mirror-candidate histogram.
constexpr int kBins = 4096;
/// Generic rotation angles (fractions of a turn far from every p/q with small q): a map symmetric under
/// both within ε has no finite order worth naming. Large angles, so that a small map with a generous ε
/// does not pass merely because a small rotation moves it little.
constexpr double kGenericTurns[] = {0.3819660112501051, 0.2763932022500210};
constexpr double kGenericFraction = 0.6180339887498949;

/// Candidate mirror directions through `center`: peaks of the angular self-convolution of the map's
/// samples. A mirror across direction β sends polar angle φ to 2β − φ, so the histogram h satisfies
/// h(b) = h(k − b) with k = 2β·B/2π, and Σ_b h(b) h(k − b) reaches its maximum Σ h² there
/// (Cauchy–Schwarz). Samples are weighted by radius: far geometry pins the direction down.
std::vector<double> mirror_candidates(const analysis::LabelledGeometry& g, const Eigen::Vector2d& center,
                                      std::size_t max_candidates) {
  std::vector<double> h(kBins, 0.0);
  for (const analysis::Sample& s : g.samples) {
    const Eigen::Vector2d d = s.p - center;
    const double r = d.norm();
    if (r <= 0) continue;
    const double x = wrap_angle_positive(std::atan2(d.y(), d.x())) / (2 * kPi) * kBins;
    const int b0 = static_cast<int>(std::floor(x)) % kBins;
    const double f = x - std::floor(x);
    h[static_cast<std::size_t>(b0)] += r * (1 - f);
    h[static_cast<std::size_t>((b0 + 1) % kBins)] += r * f;
  }
  // The circular self-convolution through the DFT: O(B log B) instead of B² per hypothesis.
  cv::Mat spectrum, product, convolved;
  cv::dft(cv::Mat(1, kBins, CV_64F, h.data()), spectrum, cv::DFT_COMPLEX_OUTPUT);
  cv::mulSpectrums(spectrum, spectrum, product, 0);
  cv::idft(product, convolved, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  const std::vector<double> conv(convolved.begin<double>(), convolved.end<double>());
  const double top = *std::max_element(conv.begin(), conv.end());
  std::vector<std::pair<double, int>> peaks;
  for (int k = 0; k < kBins; ++k) {
    const double v = conv[static_cast<std::size_t>(k)];
    if (v < 0.5 * top || v <= 0) continue;
    if (v < conv[static_cast<std::size_t>((k + 1) % kBins)] || v < conv[static_cast<std::size_t>((k + kBins - 1) % kBins)]) continue;
    peaks.emplace_back(v, k);
  }
  std::sort(peaks.begin(), peaks.end(), [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
  if (peaks.size() > max_candidates) peaks.resize(max_candidates);
  std::vector<double> out;
  for (const auto& [v, k] : peaks) out.push_back(kPi * k / kBins);  // β = k·π/B ∈ [0, π)
  return out;
}

/// Largest residual over the isometries of an estimate. residual(T) already covers T⁻¹, so of each pair of
/// mutually inverse rotations g_m, g_{n−m} only one is evaluated.
double estimate_residual(const NearestGeometry& nearest, const SymmetryEstimate& e, double give_up) {
  double worst = 0;
  for (int m = 1; m <= e.order / 2 && worst <= give_up; ++m)
    worst = std::max(worst, nearest.residual(PlaneIsometry::rotation(e.center, 2 * kPi * m / e.order), give_up));
  for (double b : e.mirror_angles) {
    if (worst > give_up) break;
    worst = std::max(worst, nearest.residual(PlaneIsometry::reflection(e.center, b), give_up));
  }
  return worst;
}

/// Refines a candidate and returns it with its residual: least squares first, then, for a near miss
/// (least squares leaves it in (ε, 2ε]), a near-minimax polish — the definition of symmetry bounds the
/// largest residual, and for one displaced vertex the best transform can halve what least squares leaves.
/// A returned residual above 2ε is only a lower bound (the evaluation stops there).
std::pair<SymmetryEstimate, double> polished(const NearestGeometry& nearest, const SymmetryEstimate& candidate,
                                             double eps, double match_radius) {
  SymmetryEstimate e = analysis::refine(nearest, candidate, eps, match_radius);
  double r = estimate_residual(nearest, e, 2 * eps);
  if (nearest.measures_cells() && r <= 2 * eps) {
    // A grid's residuals are measured on its cells: matching cells from here can do better, or worse
    // (least squares is not the largest residual) — the smaller is kept.
    const SymmetryEstimate c =
        analysis::refine(nearest, e, eps, match_radius, analysis::Objective::LeastSquares, analysis::Matches::OccupiedCells);
    const double rc = estimate_residual(nearest, c, 2 * eps);
    if (rc < r) {
      e = c;
      r = rc;
    }
  }
  if (r <= eps || r > 2 * eps) return {e, r};
  const SymmetryEstimate m = analysis::refine(nearest, e, eps, match_radius, analysis::Objective::NearMinimax);
  const double rm = estimate_residual(nearest, m, 2 * eps);
  return rm < r ? std::make_pair(m, rm) : std::make_pair(e, r);
}

/// The samples without a counterpart clustered on a grid of `cell` metres (8-connected cells), the
/// largest five regions first; fractions of `total` samples.
std::vector<Mismatch> mismatch_regions(const std::vector<Eigen::Vector2d>& unmatched, double cell, std::size_t total) {
  struct Cell {
    std::size_t count{0};
    Eigen::Vector2d sum{Eigen::Vector2d::Zero()}, lo{Eigen::Vector2d::Constant(1e300)}, hi{Eigen::Vector2d::Constant(-1e300)};
    int region{-1};
  };
  std::map<std::pair<long long, long long>, Cell> cells;
  for (const Eigen::Vector2d& p : unmatched) {
    Cell& c = cells[{static_cast<long long>(std::floor(p.x() / cell)), static_cast<long long>(std::floor(p.y() / cell))}];
    ++c.count;
    c.sum += p;
    c.lo = c.lo.cwiseMin(p);
    c.hi = c.hi.cwiseMax(p);
  }
  std::vector<Cell> regions;
  for (auto& [key, start] : cells) {
    if (start.region >= 0) continue;
    Cell region;
    std::vector<std::pair<long long, long long>> stack{key};
    start.region = static_cast<int>(regions.size());
    while (!stack.empty()) {
      const auto k = stack.back();
      stack.pop_back();
      const Cell& c = cells.at(k);
      region.count += c.count;
      region.sum += c.sum;
      region.lo = region.lo.cwiseMin(c.lo);
      region.hi = region.hi.cwiseMax(c.hi);
      for (long long dx = -1; dx <= 1; ++dx)
        for (long long dy = -1; dy <= 1; ++dy) {
          const auto n = cells.find({k.first + dx, k.second + dy});
          if (n == cells.end() || n->second.region >= 0) continue;
          n->second.region = start.region;
          stack.push_back(n->first);
        }
    }
    regions.push_back(region);
  }
  std::stable_sort(regions.begin(), regions.end(), [](const Cell& a, const Cell& b) { return a.count > b.count; });
  std::vector<Mismatch> out;
  for (std::size_t i = 0; i < regions.size() && i < 5; ++i) {
    const Cell& r = regions[i];
    out.push_back(Mismatch{r.sum / static_cast<double>(r.count), (r.hi - r.lo).norm(),
                           static_cast<double>(r.count) / static_cast<double>(2 * total)});
  }
  return out;
}

bool same_axis(double a, double b, double tol) { return std::abs(std::remainder(a - b, kPi)) <= tol; }

/// An axis direction in [0, π).
double axis_angle(double a) {
  const double r = std::fmod(a, kPi);
  return r < 0 ? r + kPi : r;
}

struct MirrorSearch {
  std::optional<SymmetryEstimate> estimate;  ///< the rotations with their n axes, when D_n holds
  double residual{0};                        ///< the estimate's (complete: it is within ε)
  std::vector<NearestMiss> misses;           ///< otherwise the axes that did not hold (for n ≥ 2)
};

/// The mirror axes about `center` that, with the rotations of `rotations` (C_n), make a group: none or
/// exactly n, spaced π/n (a D_n has no other). Candidates from the angular histogram are polished one by
/// one; the first that holds fixes the closure b + kπ/n, which is then polished jointly with the
/// rotations and accepted only as a whole. For n = 1 the best single axis is kept, the others missed.
MirrorSearch mirror_group(const NearestGeometry& nearest, const analysis::LabelledGeometry& geometry,
                          const std::vector<std::vector<Eigen::Vector2d>>& features,
                          const SymmetryEstimate& rotations, const Eigen::Vector2d& center, double eps,
                          double match_radius, double radius) {
  const int n = rotations.order;
  const double angular_tol = std::max(eps / std::max(radius, eps), kPi / kBins);
  MirrorSearch out;
  struct Axis {
    SymmetryEstimate estimate;  // order 1, the axis polished on its own
    double residual;
    double angle() const { return estimate.mirror_angles.front(); }
  };
  std::vector<Axis> axes;  // the axes holding on their own
  std::vector<double> candidates = mirror_candidates(geometry, center, static_cast<std::size_t>(4 * std::max(n, 2) + 8));
  // Then the directions rare features give: an axis passes through each feature it maps onto itself and
  // through the midpoint of each pair it swaps — found even where clutter dominates the histogram.
  const auto through = [&](const Eigen::Vector2d& p) {
    if ((p - center).norm() > eps) candidates.push_back(axis_angle(std::atan2(p.y() - center.y(), p.x() - center.x())));
  };
  for (const auto& kind : features)
    for (std::size_t i = 0; i < kind.size(); ++i) {
      through(kind[i]);
      for (std::size_t j = i + 1; j < kind.size(); ++j) through(0.5 * (kind[i] + kind[j]));
    }
  for (double beta : candidates) {
    if (std::any_of(axes.begin(), axes.end(), [&](const Axis& a) { return same_axis(a.angle(), beta, 2 * angular_tol); })) continue;
    if (nearest.residual(PlaneIsometry::reflection(center, beta), match_radius) > match_radius) continue;
    // Polished on its own with a free point on it: with noise, the centre fitted to the rotations can
    // leave a true axis just outside ε; the joint polish below reconciles both.
    const auto [single, r] = polished(nearest, {center, 1, {beta}}, eps, match_radius);
    if (r > eps) continue;
    if (std::none_of(axes.begin(), axes.end(), [&](const Axis& a) { return same_axis(a.angle(), single.mirror_angles.front(), angular_tol); }))
      axes.push_back(Axis{single, r});
    if (n > 1 || axes.size() >= 4) break;  // n ≥ 2: one axis fixes the closure
  }
  if (axes.empty()) return out;

  if (n == 1) {
    // Two axes would compose to a rotation, which the rotation search rejected: the best one is kept,
    // the others are misses.
    const auto best = std::min_element(axes.begin(), axes.end(), [](const Axis& a, const Axis& b) { return a.residual < b.residual; });
    out.estimate = best->estimate;
    out.estimate->mirror_angles.front() = axis_angle(best->angle());
    out.residual = best->residual;
    for (auto it = axes.begin(); it != axes.end(); ++it)
      if (it != best) out.misses.push_back(NearestMiss{NearestMiss::Kind::mirror, 0, axis_angle(it->angle()),
                                                         it->estimate.center, it->residual, 0.0, {}});
    return out;
  }

  SymmetryEstimate closure{rotations.center, n, {}};
  for (int k = 0; k < n; ++k) closure.mirror_angles.push_back(axes.front().angle() + kPi * k / n);
  const auto [joint, r] = polished(nearest, closure, eps, match_radius);
  if (r <= eps) {
    // Spaced exactly π/n about the joint fit's mean direction, when that still holds.
    double offset = 0;
    for (int k = 0; k < n; ++k)
      offset += std::remainder(joint.mirror_angles[static_cast<std::size_t>(k)] - kPi * k / n - joint.mirror_angles[0], kPi);
    SymmetryEstimate spaced{joint.center, n, {}};
    for (int k = 0; k < n; ++k) spaced.mirror_angles.push_back(axis_angle(joint.mirror_angles[0] + offset / n + kPi * k / n));
    const double rs = estimate_residual(nearest, spaced, eps);
    SymmetryEstimate kept = rs <= eps ? spaced : joint;
    for (double& b : kept.mirror_angles) b = axis_angle(b);
    out.estimate = kept;
    out.residual = rs <= eps ? rs : r;
    return out;
  }
  for (double b : closure.mirror_angles)
    out.misses.push_back(NearestMiss{NearestMiss::Kind::mirror, 0, axis_angle(b), rotations.center,
                                     nearest.residual(PlaneIsometry::reflection(rotations.center, b),
                                                      std::numeric_limits<double>::infinity()),
                                     0.0, {}});
  std::sort(out.misses.begin(), out.misses.end(), [](const NearestMiss& a, const NearestMiss& b) { return a.angle < b.angle; });
  return out;
}

}  // namespace

void AnalyzeParams::validate() const {
  if (tolerance)
    REORIENT_CHECK(std::isfinite(*tolerance) && *tolerance > 0, "analyze: tolerance must be a positive number of metres, got ",
                   *tolerance);
  REORIENT_CHECK(max_order >= 2 && max_order <= 4096, "analyze: max_order must be in [2, 4096], got ", max_order);
  REORIENT_CHECK(std::isfinite(sample_spacing_fraction) && sample_spacing_fraction > 0 && sample_spacing_fraction <= 1,
                 "analyze: sample_spacing_fraction must be in (0, 1], got ", sample_spacing_fraction);
  REORIENT_CHECK(max_samples >= 16, "analyze: max_samples must be >= 16, got ", max_samples);
  REORIENT_CHECK(std::isfinite(coverage) && coverage > 0 && coverage <= 1, "analyze: coverage must be in (0, 1], got ",
                 coverage);
}

double default_tolerance(const Map& map) {
  const auto [lo, hi] = bounding_box(map);
  return std::max({0.005 * (hi - lo).norm(), 2 * map.resolution, 1e-6});
}

MapSymmetry analyze(const Map& map, const AnalyzeParams& params) {
  params.validate();
  REORIENT_CHECK(!map.empty(), "analyze: the map", map.source.empty() ? "" : " '" + map.source + "'",
                 " has no elements");
  validate(map);

  MapSymmetry result;
  result.elements = map.size();
  const double eps = params.tolerance ? *params.tolerance : default_tolerance(map);
  result.tolerance = eps;
  {
    // A tolerance as wide as the map lets every isometry about the map pass: nothing would be measured.
    const auto [lo, hi] = bounding_box(map);
    const double extent = (hi - lo).norm();
    REORIENT_CHECK(!params.tolerance || extent == 0 || eps < extent, "analyze: tolerance ", eps,
                   " m is not smaller than the map", map.source.empty() ? "" : " '" + map.source + "'",
                   " (bounding-box diagonal ", extent, " m)");
  }

  const analysis::LabelledGeometry geometry =
      analysis::make_labelled_geometry(map, params.sample_spacing_fraction * eps, params.max_samples);
  result.sample_spacing = geometry.sample_spacing;
  NearestGeometry::Options options;
  options.unknown = map.unknown ? &*map.unknown : nullptr;
  options.tolerance = eps;
  options.coverage = params.coverage;
  options.occupied = map.occupied ? &*map.occupied : nullptr;
  const NearestGeometry nearest(geometry, options);
  const Eigen::Vector2d c0 = geometry.centroid;
  const double radius = geometry.radius;
  // A hypothesis is only as good as the map's symmetry; coarse tests allow for its error and for the
  // histogram's angular quantisation before refinement tightens everything to ε.
  const double coarse = 3 * eps;
  const std::vector<std::vector<Eigen::Vector2d>> features = analysis::rare_features(geometry);
  const std::vector<Eigen::Vector2d> centres = analysis::centre_candidates(geometry, features, 0.25 * eps);
  // The map's extent about a hypothesis bounds how far a small turn of an axis moves it.
  const auto match_radius_about = [&](const Eigen::Vector2d& c) {
    return coarse + 2 * (radius + (c - c0).norm()) * kPi / kBins;
  };

  SymmetryEstimate found{c0, 1, {}};
  // Every residual below ε was evaluated to the end (the evaluation only stops beyond its give-up), so
  // the accepted estimate's needs no second pass.
  double found_residual = 0;
  const int max_order = params.max_order;
  auto generic_residual = [&](const Eigen::Vector2d& c, double give_up) {
    double r = 0;
    for (double turns : kGenericTurns) r = std::max(r, nearest.residual(PlaneIsometry::rotation(c, 2 * kPi * turns), give_up));
    return r;
  };

  if (radius <= eps) {
    result.continuous = true;
    found.order = max_order;
  } else {
    for (const Eigen::Vector2d& c : centres) {
      if (generic_residual(c, coarse) > coarse) continue;
      SymmetryEstimate e = analysis::refine(nearest, {c, max_order, {}}, eps, match_radius_about(c));
      if (generic_residual(e.center, eps) <= eps) {
        result.continuous = true;
        found = e;
        break;
      }
    }
  }

  if (!result.continuous) {
    // The highest order about any hypothesis; a hypothesis within the coarse test of the centre already
    // found only repeats it. Per rejected order, its closest estimate.
    std::vector<std::pair<SymmetryEstimate, double>> misses;
    for (const Eigen::Vector2d& c : centres) {
      if (found.order > 1 && (c - found.center).norm() <= coarse) continue;
      for (int n = max_order; n > found.order; --n) {
        if (nearest.residual(PlaneIsometry::rotation(c, 2 * kPi / n), coarse) > coarse) continue;
        const auto [e, r] = polished(nearest, {c, n, {}}, eps, match_radius_about(c));
        if (r <= eps) {
          found = e;
          found_residual = r;
          break;
        }
        const auto same = std::find_if(misses.begin(), misses.end(), [&](const auto& m) { return m.first.order == n; });
        if (same == misses.end()) misses.emplace_back(e, r);
        else if (r < same->second) *same = std::make_pair(e, r);
      }
    }
    misses.erase(std::remove_if(misses.begin(), misses.end(), [&](const auto& m) { return m.first.order <= found.order; }),
                 misses.end());
    std::sort(misses.begin(), misses.end(), [](const auto& a, const auto& b) { return a.first.order > b.first.order; });
    for (const auto& [e, r] : misses) {
      const double full = estimate_residual(nearest, e, std::numeric_limits<double>::infinity());
      // A turn by 2π/n moves the outermost geometry by 2ρ·sin(π/n); a miss no closer than that says only
      // that the map is roundish (a hexagonal hall "misses" C_40), not that it nearly has order n.
      if (full >= 2 * (radius + (e.center - c0).norm()) * std::sin(kPi / e.order)) continue;
      result.nearest_misses.push_back(NearestMiss{NearestMiss::Kind::rotation, e.order, 0.0, e.center, full, 0.0, {}});
      if (!result.nearest_miss || full < result.nearest_miss->residual) result.nearest_miss = RejectedSymmetry{e.order, full};
    }
  }

  // Mirror axes pass through the rotation centre (for n = 1 through some hypothesis). A continuous map
  // has a continuum of them if any: one generic reflection tells which.
  if (result.continuous) {
    result.continuous_mirror =
        nearest.residual(PlaneIsometry::reflection(found.center, kGenericFraction), eps) <= eps;
  } else {
    const std::vector<Eigen::Vector2d> about = found.order > 1 ? std::vector<Eigen::Vector2d>{found.center} : centres;
    for (const Eigen::Vector2d& c : about) {
      const MirrorSearch m =
          mirror_group(nearest, geometry, features, found, c, eps, match_radius_about(c), radius + (c - c0).norm());
      if (m.estimate) {
        found = *m.estimate;
        found_residual = m.residual;
        result.nearest_misses.insert(result.nearest_misses.end(), m.misses.begin(), m.misses.end());
        break;
      }
      // For n ≥ 2 the centre is fixed and its misses are the answer; for n = 1 a hypothesis without any
      // axis says nothing.
      if (found.order > 1) result.nearest_misses.insert(result.nearest_misses.end(), m.misses.begin(), m.misses.end());
    }
  }
  std::sort(found.mirror_angles.begin(), found.mirror_angles.end());

  result.residual = result.continuous ? generic_residual(found.center, std::numeric_limits<double>::infinity())
                                      : found_residual;
  // How each element matches, measured where it can differ from "all of it": below coverage 1, or
  // with unknown cells (how much lands on them); at coverage 1 every known sample is within ε. And what
  // each miss left without a counterpart.
  const std::size_t total = geometry.samples.size();
  if (!result.continuous) {
    const std::vector<PlaneIsometry> elements = analysis::isometries(found);
    const auto rotations = static_cast<std::size_t>(found.order - 1);
    for (std::size_t i = 0; i < elements.size(); ++i) {
      ElementMatch e;
      if (i < rotations) e.m = static_cast<int>(i) + 1;
      else {
        e.kind = NearestMiss::Kind::mirror;
        e.angle = found.mirror_angles[i - rotations];
      }
      if (params.coverage < 1 || map.unknown) {
        const NearestGeometry::MatchReport r = nearest.match_report(elements[i], eps);
        e.coverage = r.coverage;
        e.mismatches = mismatch_regions(r.unmatched, 5 * eps, total);
        result.unknown_fraction = std::max(result.unknown_fraction, r.unknown_share);
      }
      result.element_matches.push_back(std::move(e));
    }
    for (NearestMiss& miss : result.nearest_misses) {
      const PlaneIsometry t = miss.kind == NearestMiss::Kind::rotation
                                  ? PlaneIsometry::rotation(miss.center, 2 * kPi / miss.order)
                                  : PlaneIsometry::reflection(miss.center, miss.angle);
      const NearestGeometry::MatchReport r = nearest.match_report(t, eps);
      miss.coverage = r.coverage;
      miss.mismatches = mismatch_regions(r.unmatched, 5 * eps, total);
    }
  }
  std::vector<MirrorAxisd> mirror_axes;
  for (double b : found.mirror_angles) mirror_axes.emplace_back(found.center, b);
  result.group = SymmetryGroupd(found.order, found.center, std::move(mirror_axes));
  return result;
}

}  // namespace reorient
