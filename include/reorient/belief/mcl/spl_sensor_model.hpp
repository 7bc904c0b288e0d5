#pragma once
/// @file
/// SplSensorModel: the measurement likelihood p(z | P) of one frame of SPL percepts for a particle pose P,
/// and the candidate poses a frame of percepts implies (for sensor resetting).
///
/// Association is by known label: every percept is matched to the landmark of its own kind that
/// explains it best at P (smallest normalised residual) — goal posts to the nearest post, line points to
/// the nearest line (straight or circle), intersections to the nearest intersection of the same type,
/// the centre circle to the circle, penalty marks to the nearest mark. The two goals share one label,
/// so nothing here can tell the two halves of the field apart: a pose and its twin (−x, −y, θ + π)
/// receive the same likelihood to rounding. Breaking that tie is the job of a symmetry-breaking feature
/// (thesis §3.4–3.6), through the filter's injection hook and reorientation commands, not of this model.
///
/// Robust likelihood: each percept contributes a factor
///
///     f = ε + (1 − ε) · exp(−½ m²)
///
/// where m² is its squared normalised residual and ε (outlier_probability) is the floor of a mixture with
/// a uniform outlier density (OutlierMixture, outlier_mixture.hpp). Without the floor one false positive
/// can drive every particle's weight to zero; with it a percept that no landmark explains costs a bounded
/// factor ε. The Gaussian part is left unnormalised (peak 1) so that ε is dimensionless and the same for
/// every kind of percept.
///
/// The model returns log-likelihoods: a frame holds tens of percepts, and a product of factors ≥ ε
/// underflows single precision within a few dozen of them. The filter normalises in the log domain.
///
/// Line points dominate the cost (tens per frame, each against every line). With the optional component
/// `line_distance_grid` the distance to the nearest line is read from a DistanceGrid sampled once
/// (distance_grid.hpp) and the factor from an OutlierMixtureTable; log_likelihoods() then also computes
/// each point's σ once per frame instead of once per particle. The grid's answer is the distance at the
/// centre of the cell that holds the point, within resolution/√2 of the exact one.

#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "reorient/belief/mcl/camera_deviation.hpp"
#include "reorient/belief/mcl/outlier_mixture.hpp"
#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/geometry/two_point_rigid_fit.hpp"
#include "reorient/world/distance_grid.hpp"
#include "reorient/world/spl_field.hpp"

namespace reorient {

/// Parameters of SplSensorModel. σ of a range-dependent residual is `sigma + ratio · range`, range being
/// the percept's distance from the robot (ground-plane errors grow with distance); with the component
/// `camera_deviation` the variance of the camera's tilt per frame is added to it (camera_deviation.hpp).
template <class Scalar>
struct SplSensorParams {
  /// Goal post bearing σ [rad].
  Scalar goal_post_bearing_sigma{Scalar(0.06)};
  /// Goal post distance σ = goal_post_distance_sigma + goal_post_distance_ratio · d [m, m/m].
  Scalar goal_post_distance_sigma{Scalar(0.1)};
  Scalar goal_post_distance_ratio{Scalar(0.15)};
  /// Line point: σ of the distance to the nearest line [m, m/m].
  Scalar line_point_sigma{Scalar(0.08)};
  Scalar line_point_ratio{Scalar(0.05)};
  /// Intersections, centre circle and penalty marks: σ of the position error [m, m/m].
  Scalar point_sigma{Scalar(0.15)};
  Scalar point_ratio{Scalar(0.08)};
  /// Intersection orientation σ [rad] (modulo π/2 for X).
  Scalar intersection_orientation_sigma{Scalar(0.25)};
  /// ε, the weight of the uniform outlier floor in each percept's factor, in (0, 1].
  Scalar outlier_probability{Scalar(0.1)};
  /// Exponent applied to each line point's factor, in (0, 1]. Line points of one frame are strongly
  /// correlated (they come from few lines), so counting each as independent makes the posterior
  /// overconfident and depletes the particle set; 0.5 halves their log-likelihood.
  Scalar line_point_weight{Scalar(0.5)};
  /// Log-likelihood added for a pose off the carpet (field plus border strip), ≤ 0.
  Scalar off_carpet_log_likelihood{Scalar(-20)};
  /// Line points weighed against the distance sampled on a grid around the carpet instead of the exact
  /// distance to every line (see the file comment). Absent, the distance is exact.
  std::optional<DistanceGridParams<Scalar>> line_distance_grid;
  /// The camera tilted per frame from where the percepts were projected (a walking torso's sway,
  /// camera_deviation.hpp): its pitch integrated out of each frame's likelihood over evenly spaced nodes
  /// (every percept of the frame moved as that pitch moves it), and what is not integrated out (the roll;
  /// with pitch_nodes 1 the pitch too) added to each percept's variance — a goal post's distance and
  /// bearing the variance along and across its ray, a line point's distance to a line and a point's
  /// position the mean over directions, half the trace, since the line's direction at a particle is not
  /// known per frame. Absent, σ is `sigma + ratio · range` alone.
  std::optional<CameraDeviationParams<Scalar>> camera_deviation;

  /// Candidate generation (sensor resetting): headings tried around a centre circle percept (even, so
  /// that every candidate's twin is also a candidate), the tolerance on the apparent goal width for a
  /// pair of post percepts [m], and at most this many intersection percepts used per frame.
  int circle_candidate_headings{24};
  Scalar goal_width_tolerance{Scalar(0.5)};
  std::size_t max_candidate_intersections{3};

  /// Throws InvalidArgument naming the first parameter out of its domain.
  void validate() const {
    positive("goal_post_bearing_sigma", goal_post_bearing_sigma);
    positive("goal_post_distance_sigma", goal_post_distance_sigma);
    non_negative("goal_post_distance_ratio", goal_post_distance_ratio);
    positive("line_point_sigma", line_point_sigma);
    non_negative("line_point_ratio", line_point_ratio);
    positive("point_sigma", point_sigma);
    non_negative("point_ratio", point_ratio);
    positive("intersection_orientation_sigma", intersection_orientation_sigma);
    REORIENT_CHECK(outlier_probability > Scalar(0) && outlier_probability <= Scalar(1),
                   "SplSensorParams: outlier_probability must be in (0, 1], got ", outlier_probability);
    REORIENT_CHECK(line_point_weight > Scalar(0) && line_point_weight <= Scalar(1),
                   "SplSensorParams: line_point_weight must be in (0, 1], got ", line_point_weight);
    REORIENT_CHECK(off_carpet_log_likelihood <= Scalar(0),
                   "SplSensorParams: off_carpet_log_likelihood must be <= 0, got ", off_carpet_log_likelihood);
    REORIENT_CHECK(circle_candidate_headings >= 0 && circle_candidate_headings % 2 == 0,
                   "SplSensorParams: circle_candidate_headings must be even and >= 0, got ", circle_candidate_headings);
    non_negative("goal_width_tolerance", goal_width_tolerance);
    if (line_distance_grid) line_distance_grid->validate();
    if (camera_deviation) camera_deviation->validate();
  }

 private:
  static void positive(const char* name, Scalar v) {
    using std::isfinite;
    REORIENT_CHECK(isfinite(v) && v > Scalar(0), "SplSensorParams: ", name, " must be finite and > 0, got ", v);
  }
  static void non_negative(const char* name, Scalar v) {
    using std::isfinite;
    REORIENT_CHECK(isfinite(v) && v >= Scalar(0), "SplSensorParams: ", name, " must be finite and >= 0, got ", v);
  }
};

/// The SPL sensor model, a value type (it owns a copy of the field).
///
/// Interface used by MonteCarloLocalization:
///   - `Scalar log_likelihood(const Pose2<Scalar>&, const SplPercepts<Scalar>&) const`
///   - `void log_likelihoods(std::size_t n, PoseAt pose_at, const SplPercepts<Scalar>&, Scalar* out) const`
///     (the same for the poses pose_at(0) … pose_at(n − 1), equal to n calls of log_likelihood)
///   - `void candidate_poses(const SplPercepts<Scalar>&, std::vector<Pose2<Scalar>>& out) const` (appends)
template <class Scalar>
class SplSensorModel {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Pose = Pose2<Scalar>;
  using Percepts = SplPercepts<Scalar>;

  explicit SplSensorModel(SplFieldModel<Scalar> field, const SplSensorParams<Scalar>& params = {})
      : field_(std::move(field)), params_(validated(params)), factor_(params_.outlier_probability) {
    if (params_.line_distance_grid) {
      // Shared: the model stays a cheap value type, and the grid never changes after construction.
      grid_ = std::make_shared<const DistanceGrid<Scalar>>(
          field_.carpet_half_extent(), *params_.line_distance_grid,
          [this](const Vector2& p) { return field_.distance_to_nearest_line(p); });
      table_.emplace(params_.outlier_probability);
    }
    if (marginalises_pitch()) {
      const CameraDeviationParams<Scalar>& dev = *params_.camera_deviation;
      Scalar nodes[kMaxNodes], weights[kMaxNodes];
      pitch_quadrature(dev.pitch_nodes, nodes, weights);
      for (int k = 0; k < dev.pitch_nodes; ++k) {
        using std::log;
        pitches_.push_back(nodes[k] * dev.pitch_sigma);
        pitch_log_weights_.push_back(log(weights[k]));
      }
    }
  }

  const SplFieldModel<Scalar>& field() const { return field_; }
  const SplSensorParams<Scalar>& params() const { return params_; }

  /// log p(z | pose), up to a constant common to all poses. Never NaN for finite percepts; every
  /// percept contributes at least log ε, so the result is finite and bounded below by
  /// |z| · log ε + off_carpet_log_likelihood.
  Scalar log_likelihood(const Pose& pose, const Percepts& z) const {
    if (!marginalises_pitch()) return frame_log_likelihood(pose, z);
    const std::vector<Percepts> frames = pitched_frames(z);
    Scalar terms[kMaxNodes] = {};
    for (std::size_t k = 0; k < frames.size(); ++k)
      terms[k] = pitch_log_weights_[k] + frame_log_likelihood(pose, frames[k]);
    return log_sum_exp(terms, static_cast<int>(frames.size()));
  }

  /// log_likelihood of pose_at(i) into out[i], i < n; with the line distance grid the per-point terms
  /// are computed once for all poses, and with camera_deviation the pitched frames once for all poses.
  template <class PoseAt>
  void log_likelihoods(std::size_t n, PoseAt&& pose_at, const Percepts& z, Scalar* out) const {
    if (!marginalises_pitch()) {
      frame_log_likelihoods(n, pose_at, z, out);
      return;
    }
    const std::vector<Percepts> frames = pitched_frames(z);
    const std::size_t nodes = frames.size();
    std::vector<Scalar> per_node(n * nodes);
    for (std::size_t k = 0; k < nodes; ++k) frame_log_likelihoods(n, pose_at, frames[k], per_node.data() + k * n);
    Scalar terms[kMaxNodes] = {};
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < nodes; ++k) terms[k] = pitch_log_weights_[k] + per_node[k * n + i];
      out[i] = log_sum_exp(terms, static_cast<int>(nodes));
    }
  }

  /// exp(log_likelihood): may underflow to 0 for large frames in float; prefer log_likelihood.
  Scalar likelihood(const Pose& pose, const Percepts& z) const {
    using std::exp;
    return exp(log_likelihood(pose, z));
  }

  /// Appends to `out` poses consistent with single percepts of the frame, for sensor resetting
  /// (Lenser & Veloso 2000): from a pair of goal posts one pose per goal, from an intersection one pose
  /// per field intersection of the same type (four per X, whose orientation is defined modulo π/2), from
  /// the centre circle `circle_candidate_headings` poses around it. Only poses on the carpet are kept.
  ///
  /// The field being symmetric, every candidate's twin is a candidate too: percepts alone cannot say on
  /// which half the robot stands. The filter asks its injection hook (thesis §3.6.2) which twin to use.
  void candidate_poses(const Percepts& z, std::vector<Pose>& out) const {
    using std::abs;
    using std::cos;
    using std::sin;
    const auto push = [&](const Vector2& world_point, const Vector2& robot_point, Scalar heading) {
      const Pose rotation(Vector2::Zero(), heading);
      const Vector2 t = world_point - rotation * robot_point;
      if (field_.on_carpet(t)) out.emplace_back(t, heading);
    };

    // Goal post pairs whose separation matches the goal width. Seen from the field, the left post
    // (larger bearing) of the +x goal is at +y, that of the −x goal at −y.
    const Scalar goal_width = Scalar(2) * field_.goal_posts().front().y();
    const std::size_t n_posts = z.goal_posts.size();
    for (std::size_t i = 0; i < n_posts; ++i) {
      for (std::size_t j = i + 1; j < n_posts; ++j) {
        Vector2 left = z.goal_posts[i].position(), right = z.goal_posts[j].position();
        if (abs((left - right).norm() - abs(goal_width)) > params_.goal_width_tolerance) continue;
        if (angle_diff(z.goal_posts[i].bearing, z.goal_posts[j].bearing) < Scalar(0)) std::swap(left, right);
        const Scalar px = field_.goal_posts().front().x(), py = abs(field_.goal_posts().front().y());
        for (const Scalar s : {Scalar(1), Scalar(-1)}) {
          const Vector2 wl(s * abs(px), s * py), wr(s * abs(px), -s * py);
          const Pose candidate = two_point_rigid_fit(left, right, wl, wr);
          if (field_.on_carpet(candidate.translation())) out.push_back(candidate);
        }
      }
    }

    std::size_t used = 0;
    for (const auto& ip : z.intersections) {
      if (used++ >= params_.max_candidate_intersections) break;
      const int turns = ip.type == IntersectionType::x ? 4 : 1;
      for (const auto& x : field_.intersections()) {
        if (x.type != ip.type) continue;
        for (int k = 0; k < turns; ++k)
          push(x.position, ip.position,
               wrap_angle(x.orientation - ip.orientation + Scalar(k) * intersection_period<Scalar>(x.type)));
      }
    }

    if (z.center_circle && params_.circle_candidate_headings > 0) {
      const int n = params_.circle_candidate_headings;
      for (int k = 0; k < n; ++k)
        push(field_.center_circle().center, z.center_circle->center,
             wrap_angle(-pi_v<Scalar> + Scalar(2) * pi_v<Scalar> * Scalar(k) / Scalar(n)));
    }
  }

 private:
  static Scalar min_of(Scalar a, Scalar b) { return b < a ? b : a; }

  /// The likelihood of one frame as its percepts say, without integrating over the camera's pitch.
  Scalar frame_log_likelihood(const Pose& pose, const Percepts& z) const {
    Scalar ll = log_likelihood_before_line_points(pose, z);
    if (grid_) {
      const GridFrame frame(pose);
      for (const auto& lp : z.line_points) ll += gridded_line_point(frame, line_point_term(lp));
    } else {
      for (const auto& lp : z.line_points) {
        const Scalar s = line_point_sigma(lp);
        const Scalar e = field_.distance_to_nearest_line(pose * lp.position) / s;
        ll += params_.line_point_weight * factor_(e * e);
      }
    }
    return add_after_line_points(pose, z, ll);
  }

  /// frame_log_likelihood of pose_at(i) into out[i], i < n (with the grid, the per-point terms once).
  template <class PoseAt>
  void frame_log_likelihoods(std::size_t n, PoseAt&& pose_at, const Percepts& z, Scalar* out) const {
    if (!grid_) {
      for (std::size_t i = 0; i < n; ++i) out[i] = frame_log_likelihood(pose_at(i), z);
      return;
    }
    std::vector<LinePointTerm> terms;
    terms.reserve(z.line_points.size());
    for (const auto& lp : z.line_points) terms.push_back(line_point_term(lp));
    for (std::size_t i = 0; i < n; ++i) {
      const Pose& pose = pose_at(i);
      Scalar ll = log_likelihood_before_line_points(pose, z);
      const GridFrame frame(pose);
      for (const LinePointTerm& t : terms) ll += gridded_line_point(frame, t);
      out[i] = add_after_line_points(pose, z, ll);
    }
  }

  static constexpr int kMaxNodes = CameraDeviationParams<Scalar>::kMaxPitchNodes;

  bool marginalises_pitch() const { return params_.camera_deviation && params_.camera_deviation->pitch_nodes > 1; }

  /// The frame as seen through a camera pitched by each node of the pitch's quadrature (pitches_).
  std::vector<Percepts> pitched_frames(const Percepts& z) const {
    using std::atan2;
    const Scalar h = params_.camera_deviation->camera_height;
    std::vector<Percepts> out(pitches_.size(), z);
    for (std::size_t k = 0; k < pitches_.size(); ++k) {
      const Scalar delta = pitches_[k];
      const auto move = [&](const Vector2& p) { return pitched_ground_point(p, delta, h); };
      Percepts& zk = out[k];
      for (auto& gp : zk.goal_posts) {
        const Vector2 q = move(gp.position());
        gp.bearing = atan2(q.y(), q.x());
        gp.distance = q.norm();
      }
      for (auto& lp : zk.line_points) lp.position = move(lp.position);
      for (auto& ip : zk.intersections) ip.position = move(ip.position);
      if (zk.center_circle) zk.center_circle->center = move(zk.center_circle->center);
      for (auto& pm : zk.penalty_marks) pm.position = move(pm.position);
    }
    return out;
  }

  static Scalar log_sum_exp(const Scalar* v, int n) {
    using std::exp;
    using std::log;
    Scalar m = v[0];
    for (int k = 1; k < n; ++k) m = v[k] > m ? v[k] : m;
    if (!(m > -std::numeric_limits<Scalar>::infinity())) return m;
    Scalar s = 0;
    for (int k = 0; k < n; ++k) s += exp(v[k] - m);
    return m + log(s);
  }

  // The terms are summed in the order of the percept kinds — off the carpet, goal posts, line points,
  // intersections, centre circle, penalty marks — in both paths, so that the exact model's sums are the
  // same to the last bit as they were before the grid existed (recorded streams replay exactly).
  Scalar log_likelihood_before_line_points(const Pose& pose, const Percepts& z) const {
    using std::atan2;
    Scalar ll = field_.on_carpet(pose.translation()) ? Scalar(0) : params_.off_carpet_log_likelihood;
    const Pose inv = pose.inverse();

    for (const auto& gp : z.goal_posts) {
      Scalar best = std::numeric_limits<Scalar>::infinity();
      if (!params_.camera_deviation) {
        for (const Vector2& post : field_.goal_posts()) {
          const Vector2 r = inv * post;
          const Scalar dp = r.norm();
          const Scalar eb = angle_diff(gp.bearing, atan2(r.y(), r.x())) / params_.goal_post_bearing_sigma;
          const Scalar ed =
              (gp.distance - dp) / (params_.goal_post_distance_sigma + params_.goal_post_distance_ratio * dp);
          best = min_of(best, eb * eb + ed * ed);
        }
      } else {
        const GoalPostDeviation dev = goal_post_deviation(gp);
        const Scalar bearing_variance =
            params_.goal_post_bearing_sigma * params_.goal_post_bearing_sigma + dev.bearing_variance;
        for (const Vector2& post : field_.goal_posts()) {
          const Vector2 r = inv * post;
          const Scalar dp = r.norm();
          const Scalar base = params_.goal_post_distance_sigma + params_.goal_post_distance_ratio * dp;
          const Scalar eb = angle_diff(gp.bearing, atan2(r.y(), r.x()));
          const Scalar ed = gp.distance - dp;
          best = min_of(best, eb * eb / bearing_variance + ed * ed / (base * base + dev.distance_variance));
        }
      }
      ll += factor_(best);
    }
    return ll;
  }

  Scalar add_after_line_points(const Pose& pose, const Percepts& z, Scalar ll) const {
    for (const auto& ip : z.intersections) {
      const Vector2 w = pose * ip.position;
      const Scalar s = point_sigma(ip.position);
      const Scalar heading = pose.heading() + ip.orientation;
      Scalar best = std::numeric_limits<Scalar>::infinity();
      for (const auto& x : field_.intersections()) {
        if (x.type != ip.type) continue;
        const Scalar eo =
            intersection_orientation_diff(x.type, heading, x.orientation) / params_.intersection_orientation_sigma;
        best = min_of(best, (w - x.position).squaredNorm() / (s * s) + eo * eo);
      }
      ll += factor_(best);
    }

    if (z.center_circle) {
      const Vector2& c = z.center_circle->center;
      const Scalar s = point_sigma(c);
      ll += factor_((pose * c - field_.center_circle().center).squaredNorm() / (s * s));
    }

    for (const auto& pm : z.penalty_marks) {
      const Vector2 w = pose * pm.position;
      const Scalar s = point_sigma(pm.position);
      Scalar best = std::numeric_limits<Scalar>::infinity();
      for (const Vector2& m : field_.penalty_marks()) best = min_of(best, (w - m).squaredNorm() / (s * s));
      ll += factor_(best);
    }
    return ll;
  }

  /// A line point's σ of the distance to the nearest line: it grows with the point's range.
  Scalar line_point_sigma(const LinePointPercept<Scalar>& lp) const {
    return with_deviation(params_.line_point_sigma + params_.line_point_ratio * lp.position.norm(), lp.position);
  }

  /// σ of an intersection's, the centre circle's or a penalty mark's position at `position`.
  Scalar point_sigma(const Vector2& position) const {
    return with_deviation(params_.point_sigma + params_.point_ratio * position.norm(), position);
  }

  /// `base` with the camera tilt's variance at `position` added, averaged over directions (half the
  /// trace); `base` itself without camera_deviation.
  Scalar with_deviation(Scalar base, const Vector2& position) const {
    using std::sqrt;
    if (!params_.camera_deviation) return base;
    return sqrt(base * base + Scalar(0.5) * deviation_covariance(position).trace());
  }

  /// The covariance of the tilt that is not integrated out, at `position` (camera_deviation only).
  Eigen::Matrix<Scalar, 2, 2> deviation_covariance(const Vector2& position) const {
    const CameraDeviationParams<Scalar>& dev = *params_.camera_deviation;
    return camera_deviation_covariance(position, dev.roll_sigma, marginalises_pitch() ? Scalar(0) : dev.pitch_sigma,
                                       dev.camera_height);
  }

  /// A goal post percept's variance from the camera tilt along its ray (distance, m²) and across it
  /// (bearing, rad²).
  struct GoalPostDeviation {
    Scalar distance_variance, bearing_variance;
  };
  GoalPostDeviation goal_post_deviation(const GoalPostPercept<Scalar>& gp) const {
    const Vector2 p = gp.position();
    const Scalar d = p.norm();
    if (!(d > Scalar(0))) return {Scalar(0), Scalar(0)};
    const Vector2 u = p / d, v(-u.y(), u.x());
    const Eigen::Matrix<Scalar, 2, 2> cov = deviation_covariance(p);
    return {u.dot(cov * u), v.dot(cov * v) / (d * d)};
  }

  /// What the gridded factor of one line point needs, independent of the pose.
  struct LinePointTerm {
    Scalar x, y, inverse_variance;
  };
  LinePointTerm line_point_term(const LinePointPercept<Scalar>& lp) const {
    const Scalar s = line_point_sigma(lp);
    return LinePointTerm{lp.position.x(), lp.position.y(), Scalar(1) / (s * s)};
  }

  /// A pose's rotation and translation, computed once for all its line points.
  struct GridFrame {
    explicit GridFrame(const Pose& pose) {
      using std::cos;
      using std::sin;
      c = cos(pose.heading());
      s = sin(pose.heading());
      tx = pose.x();
      ty = pose.y();
    }
    Scalar c, s, tx, ty;
  };
  Scalar gridded_line_point(const GridFrame& f, const LinePointTerm& t) const {
    const Scalar d2 = grid_->squared_distance(f.c * t.x - f.s * t.y + f.tx, f.s * t.x + f.c * t.y + f.ty);
    return params_.line_point_weight * (*table_)(d2 * t.inverse_variance);
  }

  static const SplSensorParams<Scalar>& validated(const SplSensorParams<Scalar>& params) {
    params.validate();
    return params;
  }

  SplFieldModel<Scalar> field_;
  SplSensorParams<Scalar> params_;
  /// log(ε + (1 − ε) exp(−½ m²)) of one percept's squared normalised residual m².
  OutlierMixture<Scalar> factor_;
  /// With line_distance_grid: the sampled distance and the tabulated factor.
  std::shared_ptr<const DistanceGrid<Scalar>> grid_;
  std::optional<OutlierMixtureTable<Scalar>> table_;
  /// With camera_deviation and pitch_nodes > 1: the pitches each frame is weighed at [rad] and their
  /// quadrature weights' logs, fixed at construction.
  std::vector<Scalar> pitches_, pitch_log_weights_;
};

}  // namespace reorient
