#pragma once
/// @file
/// LandmarkSensorModel: the likelihood p(z | P) of one frame of range–bearing landmark observations
/// (landmark_percepts.hpp) for a particle pose P, and the poses a frame implies (sensor resetting).
///
/// Association is by class only: an observation of class c is explained by the landmark of class c that
/// fits it best at P. Landmarks of one class are interchangeable, so for a map whose landmarks and floor
/// are mapped onto themselves by a rotation group (the six pillars and corners of a hexagonal arena), a
/// pose and each of its twins g_m·P receive the same likelihood to rounding. Telling them apart is the
/// job of a symmetry-breaking feature through the filter's injection hook, as for SplSensorModel.
///
/// Robust likelihood, per observation (range r, bearing β) against a landmark seen at (r̂, β̂) from P:
///
///     m² = (angle_diff(β, β̂) / σ_β)² + ((r − r̂) / (σ_r + ρ_r · r̂))²,   f = ε + (1 − ε) · exp(−½ m²)
///
/// with m² minimised over the landmarks of the observation's class (∞ if the class has none), and
///
///     log p(z | P) = Σ log f + (P on the floor ? 0 : off_floor_log_likelihood).
///
/// ε (outlier_probability) bounds what a false positive costs; the Gaussian part is unnormalised (peak
/// 1) so that ε is dimensionless, as in SplSensorModel (both use OutlierMixture, outlier_mixture.hpp).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "reorient/belief/mcl/landmark_percepts.hpp"
#include "reorient/belief/mcl/outlier_mixture.hpp"
#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/geometry/two_point_rigid_fit.hpp"
#include "reorient/world/landmark_map.hpp"

namespace reorient {

/// Parameters of LandmarkSensorModel.
template <class Scalar>
struct LandmarkSensorParams {
  /// σ_β, bearing [rad].
  Scalar bearing_sigma{Scalar(0.06)};
  /// Range σ = range_sigma + range_ratio · r̂ [m, m/m], r̂ the predicted range.
  Scalar range_sigma{Scalar(0.1)};
  Scalar range_ratio{Scalar(0.1)};
  /// ε, the uniform outlier floor of each observation's factor, in (0, 1].
  Scalar outlier_probability{Scalar(0.1)};
  /// Log-likelihood added for a pose off the floor polygon, ≤ 0.
  Scalar off_floor_log_likelihood{Scalar(-20)};

  /// Candidate generation: two observations and two map landmarks of the same classes match when their
  /// separations differ by at most pair_distance_tolerance + pair_distance_ratio · (larger range) [m, m/m].
  Scalar pair_distance_tolerance{Scalar(0.2)};
  Scalar pair_distance_ratio{Scalar(0.1)};
  /// Observation pairs closer together than this give an ill-conditioned heading and are skipped [m].
  Scalar min_pair_separation{Scalar(0.5)};
  /// At most this many observation pairs are tried per frame, and at most max_candidates poses appended:
  /// the work per frame is bounded by max_candidate_pairs · L² for L landmarks.
  std::size_t max_candidate_pairs{6};
  std::size_t max_candidates{96};

  /// Throws InvalidArgument naming the first parameter out of its domain.
  void validate() const {
    positive("bearing_sigma", bearing_sigma);
    positive("range_sigma", range_sigma);
    non_negative("range_ratio", range_ratio);
    REORIENT_CHECK(outlier_probability > Scalar(0) && outlier_probability <= Scalar(1),
                   "LandmarkSensorParams: outlier_probability must be in (0, 1], got ", outlier_probability);
    REORIENT_CHECK(off_floor_log_likelihood <= Scalar(0),
                   "LandmarkSensorParams: off_floor_log_likelihood must be <= 0, got ", off_floor_log_likelihood);
    non_negative("pair_distance_tolerance", pair_distance_tolerance);
    non_negative("pair_distance_ratio", pair_distance_ratio);
    non_negative("min_pair_separation", min_pair_separation);
  }

 private:
  static void positive(const char* name, Scalar v) {
    using std::isfinite;
    REORIENT_CHECK(isfinite(v) && v > Scalar(0), "LandmarkSensorParams: ", name, " must be finite and > 0, got ", v);
  }
  static void non_negative(const char* name, Scalar v) {
    using std::isfinite;
    REORIENT_CHECK(isfinite(v) && v >= Scalar(0), "LandmarkSensorParams: ", name, " must be finite and >= 0, got ",
                   v);
  }
};

/// The landmark sensor model, a value type (it owns a copy of the map).
///
/// Interface used by MonteCarloLocalization:
///   - `Scalar log_likelihood(const Pose2<Scalar>&, const LandmarkPercepts<Scalar>&) const`
///   - `void candidate_poses(const LandmarkPercepts<Scalar>&, std::vector<Pose2<Scalar>>& out) const` (appends)
template <class Scalar>
class LandmarkSensorModel {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Pose = Pose2<Scalar>;
  using Percepts = LandmarkPercepts<Scalar>;

  /// Throws InvalidArgument on an empty or invalid map or bad parameters.
  explicit LandmarkSensorModel(LandmarkMap<Scalar> map, const LandmarkSensorParams<Scalar>& params = {})
      : map_(validated(std::move(map))), params_(validated(params)), factor_(params_.outlier_probability) {}

  const LandmarkMap<Scalar>& map() const { return map_; }
  const LandmarkSensorParams<Scalar>& params() const { return params_; }

  /// log p(z | pose) up to a constant common to all poses; finite and ≥ |z| · log ε +
  /// off_floor_log_likelihood for valid percepts. Throws InvalidArgument naming the observation and field
  /// for a negative label, a non-finite or negative range or a non-finite bearing.
  Scalar log_likelihood(const Pose& pose, const Percepts& z) const {
    using std::atan2;
    z.validate();
    Scalar ll = map_.contains(pose.translation()) ? Scalar(0) : params_.off_floor_log_likelihood;
    const Pose inv = pose.inverse();
    for (const auto& o : z.observations) {
      Scalar best = std::numeric_limits<Scalar>::infinity();
      for (const auto& l : map_.landmarks()) {
        if (l.label != o.label) continue;
        const Vector2 r = inv * l.position;
        const Scalar rp = r.norm();
        const Scalar eb = angle_diff(o.bearing, atan2(r.y(), r.x())) / params_.bearing_sigma;
        const Scalar er = (o.range - rp) / (params_.range_sigma + params_.range_ratio * rp);
        const Scalar m2 = eb * eb + er * er;
        if (m2 < best) best = m2;
      }
      ll += factor_(best);
    }
    return ll;
  }

  /// exp(log_likelihood); may underflow for large frames, prefer log_likelihood.
  Scalar likelihood(const Pose& pose, const Percepts& z) const {
    using std::exp;
    return exp(log_likelihood(pose, z));
  }

  /// Appends poses consistent with pairs of observations (Lenser & Veloso's sensor resetting, with two
  /// landmarks because one range–bearing fix of an anonymous landmark leaves the heading free).
  ///
  /// For the first max_candidate_pairs observation pairs (i < j in frame order) at least
  /// min_pair_separation apart, every ordered pair of map landmarks (a, b) with the same classes whose
  /// separation matches (see pair_distance_tolerance) gives the pose that maps the observed pair onto
  /// (a, b): the heading aligns the direction i → j with a → b, the translation the midpoints (the
  /// least-squares rigid fit of two points, two_point_rigid_fit). Poses off the floor are dropped; at most
  /// max_candidates are appended. For a C6-symmetric map every candidate comes with its five twins: the
  /// percepts cannot say which sector the robot is in, and the filter's injection hook chooses.
  void candidate_poses(const Percepts& z, std::vector<Pose>& out) const {
    using std::abs;
    using std::max;
    z.validate();
    const auto& lms = map_.landmarks();
    const std::size_t n = z.observations.size();
    std::size_t pairs = 0, added = 0;
    for (std::size_t i = 0; i < n && pairs < params_.max_candidate_pairs; ++i) {
      for (std::size_t j = i + 1; j < n && pairs < params_.max_candidate_pairs; ++j) {
        const auto& oi = z.observations[i];
        const auto& oj = z.observations[j];
        const Vector2 pi = oi.position(), pj = oj.position();
        const Vector2 dr = pj - pi;
        const Scalar sep = dr.norm();
        if (!(sep >= params_.min_pair_separation) || !(sep > Scalar(0))) continue;
        ++pairs;
        const Scalar tol = params_.pair_distance_tolerance + params_.pair_distance_ratio * max(oi.range, oj.range);
        for (std::size_t a = 0; a < lms.size(); ++a) {
          if (lms[a].label != oi.label) continue;
          for (std::size_t b = 0; b < lms.size(); ++b) {
            if (b == a || lms[b].label != oj.label) continue;
            const Vector2 dw = lms[b].position - lms[a].position;
            if (abs(dw.norm() - sep) > tol) continue;
            const Pose candidate = two_point_rigid_fit(pi, pj, lms[a].position, lms[b].position);
            if (!map_.contains(candidate.translation())) continue;
            if (added >= params_.max_candidates) return;
            out.push_back(candidate);
            ++added;
          }
        }
      }
    }
  }

 private:
  static LandmarkMap<Scalar> validated(LandmarkMap<Scalar> map) {
    map.validate();
    return map;
  }
  static const LandmarkSensorParams<Scalar>& validated(const LandmarkSensorParams<Scalar>& params) {
    params.validate();
    return params;
  }

  LandmarkMap<Scalar> map_;
  LandmarkSensorParams<Scalar> params_;
  /// log(ε + (1 − ε) exp(−½ m²)) of one observation's squared normalised residual m².
  OutlierMixture<Scalar> factor_;
};

}  // namespace reorient
