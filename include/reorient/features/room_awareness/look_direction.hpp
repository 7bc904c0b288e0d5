#pragma once
/// @file
/// Where to look next (beyond the thesis, which sweeps the head; its §3.7 behaviour walks to a place to
/// look from): the head yaw whose expected view best tells apart the two twins the evidence finds most
/// likely, from the trained model alone.
///
/// With the perceived tiles labelled by the estimate's projection, a camera at head yaw y would see, if
/// the robot is at twin m, the model tiles rotate_tile(t, m) for the tiles t about the estimate's view
/// point at y. Twins a and b then predict different histograms exactly where their model tiles differ:
///
///     S(y) = mean over the tiles t of the view at y with both twins' tiles trained of f_ssd(μ_rot(t,a), μ_rot(t,b))
///
/// (eq. 3.21), the separation of a view. The suggestion is the yaw in [yaw_min, yaw_max] (the robot's
/// head limits) of the largest S, among `candidates` evenly spaced yaws. When no candidate reaches
/// `min_separation` and some view has tiles one twin's model lacks, the model cannot separate the twins
/// from here: `train_here` is set (keep sweeping, so the training fills the wall), and the yaw is the
/// one whose view has the most such tiles. Ties go to the yaw nearest the current one, so the head does
/// not wander between equal views.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/background_model.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/distances.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"
#include "reorient/geometry/camera_mount.hpp"
#include "reorient/geometry/pose2.hpp"

namespace reorient {

template <class Scalar>
struct LookParams {
  Scalar yaw_min{Scalar(-2.0857)};  ///< rad: the NAO's HeadYaw range (±119.5°)
  Scalar yaw_max{Scalar(2.0857)};   ///< rad
  int candidates{25};               ///< yaws tried, ≥ 2, evenly spaced from yaw_min to yaw_max
  int half_columns{1};              ///< columns either side of the view point's column in a view, ≥ 0
  Scalar min_separation{Scalar(0.05)};  ///< SSD units, ≥ 0: below, the view cannot tell the twins apart

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(yaw_min) && isfinite(yaw_max) && yaw_min <= yaw_max,
                   "LookParams: need finite yaw_min <= yaw_max, got ", yaw_min, ", ", yaw_max);
    REORIENT_CHECK(candidates >= 2 && candidates <= 10000, "LookParams: candidates must be in [2, 10000], got ",
                   candidates);
    REORIENT_CHECK(half_columns >= 0 && half_columns <= 1000, "LookParams: half_columns must be in [0, 1000], got ",
                   half_columns);
    REORIENT_CHECK(isfinite(min_separation) && min_separation >= Scalar(0),
                   "LookParams: min_separation must be finite and >= 0, got ", min_separation);
  }
};

template <class Scalar>
struct LookSuggestion {
  Scalar head_yaw{0};    ///< rad, where to look
  Scalar separation{0};  ///< S at that yaw (SSD units)
  bool train_here{false};  ///< the model lacks the tiles that would separate the twins (file comment)
  int twin_a{0}, twin_b{1};  ///< the two twins it separates (m of the estimate)
};

/// The two most likely twins of `evidence` (a the most, b the second; ties: the smaller m); for
/// unavailable evidence the estimate and its first twin.
template <class Scalar>
std::pair<int, int> two_most_likely(const SymmetryEvidence<Scalar>& evidence) {
  const int n = evidence.order();
  if (n < 2 || !evidence.available) return {0, n < 2 ? 0 : 1};
  int a = evidence.most_confident(), b = a == 0 ? 1 : 0;
  for (int m = 0; m < n; ++m)
    if (m != a && evidence.confidence[static_cast<std::size_t>(m)] > evidence.confidence[static_cast<std::size_t>(b)])
      b = m;
  return {a, b};
}

/// The suggestion for a robot whose estimate is `estimate`, head at `current_yaw` and `head_pitch`
/// (file comment). `n` is the group's order; the cylinder must be centred on the symmetry centre.
template <class Scalar>
LookSuggestion<Scalar> suggest_look(const Cylinder<Scalar>& cylinder, const BackgroundModel<Scalar>& model, int n,
                                    const SymmetryEvidence<Scalar>& evidence, const Pose2<Scalar>& estimate,
                                    Scalar current_yaw, Scalar head_pitch, const CameraMount<Scalar>& mount = {},
                                    const LookParams<Scalar>& p = {}) {
  using std::abs;
  p.validate();
  check_model(cylinder, model);
  REORIENT_CHECK(n >= 1 && evidence.order() == n, "suggest_look: evidence of order ", evidence.order(),
                 " for a group of order ", n);
  LookSuggestion<Scalar> out;
  const auto [a, b] = two_most_likely(evidence);
  out.twin_a = a;
  out.twin_b = b;
  out.head_yaw = std::clamp(current_yaw, p.yaw_min, p.yaw_max);
  if (n < 2) return out;
  Scalar best = -1, best_gap = -1;
  int most_missing = -1;
  Scalar missing_yaw = out.head_yaw;
  for (int i = 0; i < p.candidates; ++i) {
    const Scalar yaw = p.yaw_min + (p.yaw_max - p.yaw_min) * Scalar(i) / Scalar(p.candidates - 1);
    const auto view = expected_view_point(cylinder, camera_view(estimate, yaw, head_pitch, mount));
    if (!view) continue;
    const int column = cylinder.column_at(view->theta);
    Scalar sum(0);
    int pairs = 0, missing = 0;
    for (int dc = -p.half_columns; dc <= p.half_columns; ++dc)
      for (int r = 0; r < cylinder.rows(); ++r) {
        const int t = cylinder.tile(r, column + dc);
        const int ta = cylinder.rotate_tile(t, a, n), tb = cylinder.rotate_tile(t, b, n);
        if (model.seen(ta) && model.seen(tb)) {
          sum += ssd_distance(model.mean(ta), model.mean(tb));
          ++pairs;
        } else {
          ++missing;
        }
      }
    const Scalar s = pairs > 0 ? sum / Scalar(pairs) : Scalar(0);
    const Scalar gap = abs(yaw - current_yaw);
    if (s > best || (s == best && gap < best_gap)) {
      best = s;
      best_gap = gap;
      out.head_yaw = yaw;
    }
    if (missing > most_missing || (missing == most_missing && gap < abs(missing_yaw - current_yaw))) {
      most_missing = missing;
      missing_yaw = yaw;
    }
  }
  out.separation = std::max(best, Scalar(0));
  if (out.separation < p.min_separation && most_missing > 0) {
    out.train_here = true;
    out.head_yaw = missing_yaw;
  }
  return out;
}

}  // namespace reorient
