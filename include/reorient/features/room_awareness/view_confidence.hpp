#pragma once
/// @file
/// View confidences and goal confidences (thesis §3.6): how much of the view filter's belief agrees with
/// where each twin of the pose estimate would look, and how much of it lies on labelled wall regions.
///
/// View confidence (§3.6.1). The estimate P̂ and its camera give an expected view point θ₀ on the wall
/// (expected_view_point). The twin g_m·P̂ carries its camera along the rotation about the cylinder centre,
/// so its expected view point is θ_m = θ₀ + 2πm/n — the column shift m·columns/n of Cylinder::rotate_column,
/// which is why the column count must be a multiple of n. The raw confidence r_m is the fraction of the
/// particles' weight within ±window of θ_m (`measure: weights`), or the fraction of the particles there
/// (`measure: counts`, the thesis' "counting particles", §3.6). The two differ in what they remember:
/// after the measurement the weights describe this frame only (view_filter.hpp), while the particles
/// themselves change by the resample and injection rates per frame (2 % + 1 % in §4.3), so counts carry
/// the filter's memory and weights follow the current frame. The window is clamped to π/n so that no particle counts for
/// two twins; the r_m then sum to at most 1, the rest being weight that agrees with no twin.
///
/// Smoothing and hysteresis (§3.6.1, Fig. 3.23). The confidence c_m is the moving average of r_m over
/// the last `average_cycles` cycles. reset() — called by the behaviour after it acted on the
/// confidences (flip or purge) — fills the history with zeros, so every c_m restarts from 0 and needs
/// about a full window of agreeing cycles before it can trigger again: the hysteresis that keeps the
/// robot from oscillating between twins. A fresh ViewConfidence starts the same way.
///
/// Goal confidences (§3.6.2). For labelled regions of wall columns (e.g. the two goals), the fraction of
/// the particles' weight in each region, unsmoothed: it answers "which goal is in view now", which the
/// self-localization needs at the moment it injects a hypothesis from a goal sighting.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "reorient/enum_names.hpp"
#include "reorient/error.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace reorient {

/// What the raw view confidence r_m measures (file comment).
enum class ConfidenceMeasure {
  weights,  ///< the fraction of this frame's particle weight
  counts,   ///< the fraction of the particles (§3.6)
};
template <>
struct EnumNames<ConfidenceMeasure> {
  static constexpr std::array<std::pair<const char*, ConfidenceMeasure>, 2> values{{
      {"weights", ConfidenceMeasure::weights},
      {"counts", ConfidenceMeasure::counts},
  }};
};

template <class Scalar>
struct ViewConfidenceParams {
  /// rad, half-width of the window about each twin's expected view point (clamped to π/n). 0.3 rad
  /// (≈ 17°, about one column of 26 on either side) absorbs the view error of a pose estimate off by
  /// ~0.3 m and ~10° while keeping the twins of a 6-fold room apart.
  Scalar window{0.3};
  int average_cycles{10};  ///< cycles in the moving average (≈ 0.3 s at 30 fps)
  ConfidenceMeasure measure{ConfidenceMeasure::weights};

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(window) && window > Scalar(0), "ViewConfidenceParams: window must be > 0 rad, got ",
                   window);
    REORIENT_CHECK(average_cycles >= 1 && average_cycles <= 100000,
                   "ViewConfidenceParams: average_cycles must be in [1, 100000], got ", average_cycles);
  }
};

/// Raw view confidences r_m (see the file comment), m = 0 … n−1, written into `out` (resized to n);
/// each particle counts with its weight, or with 1 for ConfidenceMeasure::counts.
template <class Scalar>
void view_weight_fractions(const std::vector<ViewParticle<Scalar>>& particles, Scalar expected_theta, int order,
                           Scalar window, std::vector<Scalar>& out,
                           ConfidenceMeasure measure = ConfidenceMeasure::weights) {
  using std::abs;
  using std::floor;
  using std::isfinite;
  REORIENT_CHECK(order >= 1, "view_weight_fractions: order n must be >= 1, got ", order);
  REORIENT_CHECK(isfinite(expected_theta), "view_weight_fractions: expected view angle must be finite, got ",
                 expected_theta);
  const Scalar step = Scalar(2) * pi_v<Scalar> / Scalar(order);
  const Scalar half = std::min(window, step / Scalar(2));
  out.assign(static_cast<std::size_t>(order), Scalar(0));
  Scalar total(0);
  for (const auto& p : particles) {
    const Scalar w = measure == ConfidenceMeasure::counts ? Scalar(1) : p.weight;
    total += w;
    // Nearest twin by rounding the offset to whole steps; one comparison instead of n.
    const Scalar d = angle_diff(p.theta, expected_theta);
    const int m = static_cast<int>(floor(d / step + Scalar(0.5)));
    if (abs(d - Scalar(m) * step) <= half) out[static_cast<std::size_t>(((m % order) + order) % order)] += w;
  }
  if (total > Scalar(0))
    for (auto& v : out) v /= total;
}

/// Smoothed view confidences with the hysteresis reset of §3.6.1.
template <class Scalar>
class ViewConfidence {
 public:
  /// Throws InvalidArgument when the cylinder's columns are not a multiple of the order n.
  ViewConfidence(const Cylinder<Scalar>& cylinder, int order, const ViewConfidenceParams<Scalar>& params = {})
      : order_(order), params_(params) {
    params_.validate();
    REORIENT_CHECK(order >= 1, "ViewConfidence: order n must be >= 1, got ", order);
    REORIENT_CHECK(cylinder.columns() % order == 0, "ViewConfidence: ", cylinder.columns(),
                   " cylinder columns cannot follow a ", order, "-fold rotation; choose a multiple of ", order);
    history_.assign(static_cast<std::size_t>(order_ * params_.average_cycles), Scalar(0));
    raw_.assign(static_cast<std::size_t>(order_), Scalar(0));
    smoothed_.assign(static_cast<std::size_t>(order_), Scalar(0));
    stored_.assign(static_cast<std::size_t>(order_), Scalar(0));
  }

  int order() const { return order_; }
  const ViewConfidenceParams<Scalar>& params() const { return params_; }
  /// The window actually used: min(window, π/n).
  Scalar window() const { return std::min(params_.window, pi_v<Scalar> / Scalar(order_)); }

  /// Pushes this cycle's raw confidences for the estimate whose expected view point is `expected_theta`.
  void update(const std::vector<ViewParticle<Scalar>>& particles, Scalar expected_theta) {
    view_weight_fractions(particles, expected_theta, order_, params_.window, raw_, params_.measure);
    const std::size_t n = static_cast<std::size_t>(order_);
    // The history is kept per twin of a reference estimate; offset_ maps the current estimate's twin m
    // to it (relabel).
    for (std::size_t m = 0; m < n; ++m) history_[head_ * n + slot(m)] = raw_[m];
    head_ = (head_ + 1) % static_cast<std::size_t>(params_.average_cycles);
    refresh();
  }

  /// The estimate moved to its own k-th twin (e.g. the self-localization switched clusters or flipped):
  /// the new estimate's twin m is the old one's twin m + k, so the history is re-indexed, not lost.
  void relabel(int k) {
    offset_ = ((offset_ + k) % order_ + order_) % order_;
    refresh();
  }

  /// Zeroes the history (hysteresis, §3.6.1): call after acting on the confidences.
  void reset() {
    std::fill(history_.begin(), history_.end(), Scalar(0));
    std::fill(smoothed_.begin(), smoothed_.end(), Scalar(0));
  }

  /// c_m, m = 0 … n−1 (m = 0: the estimate itself).
  const std::vector<Scalar>& confidences() const { return smoothed_; }
  /// r_m of the last update.
  const std::vector<Scalar>& raw() const { return raw_; }

 private:
  std::size_t slot(std::size_t m) const {
    return (m + static_cast<std::size_t>(offset_)) % static_cast<std::size_t>(order_);
  }

  void refresh() {
    const std::size_t n = static_cast<std::size_t>(order_), w = static_cast<std::size_t>(params_.average_cycles);
    // Summed afresh from the window every time: no drift from incremental updates over long runs.
    std::fill(stored_.begin(), stored_.end(), Scalar(0));
    for (std::size_t c = 0; c < w; ++c)
      for (std::size_t s = 0; s < n; ++s) stored_[s] += history_[c * n + s];
    for (std::size_t m = 0; m < n; ++m) smoothed_[m] = stored_[slot(m)] / Scalar(w);
  }

  int order_;
  ViewConfidenceParams<Scalar> params_;
  std::vector<Scalar> history_;  ///< average_cycles × n, ring buffer of raw values by reference twin
  std::vector<Scalar> raw_, smoothed_, stored_;
  std::size_t head_{0};
  int offset_{0};
};

/// A labelled run of wall columns: `columns` columns starting at `first_column`, wrapping past the last.
struct ViewRegion {
  std::string label;  ///< e.g. "goal A"
  int first_column{0};
  int columns{1};
};

/// The region of the columns whose centres lie within `half_width` rad of polar angle `theta` (at least
/// the column at theta), e.g. a goal seen from the symmetry centre.
template <class Scalar>
ViewRegion view_region_about(const Cylinder<Scalar>& cylinder, std::string label, Scalar theta, Scalar half_width) {
  using std::isfinite;
  REORIENT_CHECK(isfinite(theta) && isfinite(half_width) && half_width >= Scalar(0),
                 "view_region_about: theta and half_width must be finite, half_width >= 0; got ", theta, ", ",
                 half_width);
  const int center = cylinder.column_at(theta);
  int reach = 0;
  while (reach < cylinder.columns() / 2 &&
         std::abs(angle_diff(cylinder.column_angle(center + reach + 1), theta)) <= half_width)
    ++reach;
  int back = 0;
  while (back < cylinder.columns() / 2 &&
         std::abs(angle_diff(cylinder.column_angle(center - back - 1), theta)) <= half_width)
    ++back;
  return ViewRegion{std::move(label), cylinder.wrap_column(center - back), std::min(cylinder.columns(), back + reach + 1)};
}

/// Throws InvalidArgument unless every region lies on the cylinder and has a label.
template <class Scalar>
void check_regions(const Cylinder<Scalar>& cylinder, const std::vector<ViewRegion>& regions) {
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const ViewRegion& r = regions[i];
    REORIENT_CHECK(!r.label.empty(), "view region ", i, ": label must not be empty");
    REORIENT_CHECK(r.first_column >= 0 && r.first_column < cylinder.columns(), "view region '", r.label,
                   "': first_column ", r.first_column, " outside [0, ", cylinder.columns(), ")");
    REORIENT_CHECK(r.columns >= 1 && r.columns <= cylinder.columns(), "view region '", r.label, "': columns ",
                   r.columns, " outside [1, ", cylinder.columns(), "]");
  }
}

/// Whether wall column `column` is in the region.
template <class Scalar>
bool in_region(const Cylinder<Scalar>& cylinder, const ViewRegion& region, int column) {
  return cylinder.wrap_column(column - region.first_column) < region.columns;
}

/// Goal confidences (§3.6.2): the fraction of the particles' weight in each region, into `out`.
template <class Scalar>
void region_fractions(const Cylinder<Scalar>& cylinder, const std::vector<ViewParticle<Scalar>>& particles,
                      const std::vector<ViewRegion>& regions, std::vector<Scalar>& out) {
  out.assign(regions.size(), Scalar(0));
  Scalar total(0);
  for (const auto& p : particles) {
    total += p.weight;
    const int column = cylinder.column_of(p.tile);
    for (std::size_t i = 0; i < regions.size(); ++i)
      if (in_region(cylinder, regions[i], column)) out[i] += p.weight;
  }
  if (total > Scalar(0))
    for (auto& v : out) v /= total;
}

/// Which reflection of a self-localization hypothesis agrees with the goal confidences (§3.6.2): the
/// twin g_m·H whose camera looks into the region holding the most weight, when that fraction is at least
/// `min_fraction` and strictly larger than the fraction any other twin looks into; nullopt otherwise
/// (then the hypothesis should not be injected). `camera` is the camera view of H itself.
template <class Scalar>
std::optional<int> twin_by_regions(const Cylinder<Scalar>& cylinder, const SymmetryGroup<Scalar>& group,
                                         const CameraView<Scalar>& camera, const std::vector<ViewRegion>& regions,
                                         const std::vector<Scalar>& fractions, Scalar min_fraction) {
  REORIENT_CHECK(fractions.size() == regions.size(), "twin_by_regions: ", fractions.size(), " fractions for ",
                 regions.size(), " regions");
  const auto view = expected_view_point(cylinder, camera);
  if (!view) return std::nullopt;
  int best = -1;
  Scalar best_f(-1), second_f(-1);
  for (int m = 0; m < group.order(); ++m) {
    // The twin camera's view point is the hypothesis' rotated about the centre (cylinder and group share it).
    const int column = cylinder.column_at(view->theta + group.angle(m));
    Scalar f(0);
    for (std::size_t i = 0; i < regions.size(); ++i)
      if (in_region(cylinder, regions[i], column)) f = std::max(f, fractions[i]);
    if (f > best_f) {
      second_f = best_f;
      best_f = f;
      best = m;
    } else if (f > second_f) {
      second_f = f;
    }
  }
  if (best < 0 || best_f < min_fraction || !(best_f > second_f)) return std::nullopt;
  return best;
}

}  // namespace reorient
