#pragma once
/// @file
/// MonteCarloLocalization: a reference particle filter on SE(2) for symmetric maps, templated on the
/// scalar type, the motion model and the sensor model.
///
/// Cycle (step()): predict with odometry → weight by the percepts → low-variance resampling when the
/// effective sample size drops → sensor resetting (inject particles at poses the percepts imply). On top
/// of the textbook filter it has the two channels a symmetry-breaking feature needs:
///
///  - the injection hook (thesis §3.6.2): every injected hypothesis is shown to a callable that returns
///    which twin m it should be moved to (g_m·pose), or nullopt to veto it. Percept-derived
///    hypotheses of a symmetric field come in twin sets, so without a hook half of them land on the wrong
///    half; the thesis gates injection on its goal confidence for exactly this reason;
///  - the reorientation commands (thesis §3.3) flip(m), purge() and reset_orientation(), forwarded to
///    the free functions of reorient/belief/reorientation.hpp with the filter's SymmetryGroup and its
///    current estimate.
///
/// Model interfaces (duck-typed, value types):
///  - MotionModel:  `template <class Rng> Pose2<S> sample(const Pose2<S>& pose, const Pose2<S>& delta, Rng&) const`
///  - SensorModel:  `S log_likelihood(const Pose2<S>& pose, const Percepts&) const`, optionally
///                  `void log_likelihoods(std::size_t n, PoseAt pose_at, const Percepts&, S* out) const`
///                  (the same for n poses at once, used by update() when present), and optionally
///                  `void candidate_poses(const Percepts&, std::vector<Pose2<S>>& out) const` (appends)
///                  for sensor resetting; without it inject() does nothing.
/// OdometryMotionModel and SplSensorModel are the reference models.
///
/// Determinism: every random draw comes from the generator passed in, in a fixed order; the same seed
/// gives the same run (with the same standard library, whose distributions are implementation-defined).
/// No global state. The per-cycle paths reuse member buffers and do not allocate once they have grown
/// (the std::function hook and the models' own code aside). Not thread-safe: estimate() and clusters()
/// write the clustering buffers.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <iterator>
#include <limits>
#include <optional>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "reorient/belief/low_variance_resampling.hpp"
#include "reorient/belief/particle_traits.hpp"
#include "reorient/belief/reorientation.hpp"
#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/geometry/pose_metric.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace reorient {

/// Parameters of MonteCarloLocalization.
template <class Scalar>
struct MclParams {
  /// Number of particles after initialisation and after every resampling.
  std::size_t particle_count{300};
  /// Resample when the effective sample size 1/Σw² falls below this fraction of the particle count,
  /// in [0, 1]; 1 resamples after every update that leaves the weights unequal, 0 never.
  Scalar resample_ess_fraction{Scalar(0.5)};
  /// Fraction of the particles replaced per cycle by hypotheses derived from the percepts, in [0, 1]
  /// (thesis §3.5.4 uses about 1 %).
  Scalar injection_fraction{Scalar(0.02)};
  /// Gaussian jitter of an injected hypothesis around its candidate pose [m per axis, rad].
  Scalar injection_sigma_xy{Scalar(0.1)};
  Scalar injection_sigma_theta{Scalar(0.05)};
  /// Clustering: a particle joins the cluster of a seed within this distance [m] and heading
  /// difference [rad] (headings compared with angle_diff).
  Scalar cluster_radius{Scalar(0.5)};
  Scalar cluster_heading_radius{Scalar(0.5)};
  /// Metric of the reorientation commands' cluster split (see docs/reorientation.md).
  PoseMetric<Scalar> metric{};

  /// Throws InvalidArgument naming the first parameter out of its domain.
  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(particle_count >= 1, "MclParams: particle_count must be >= 1, got ", particle_count);
    unit("resample_ess_fraction", resample_ess_fraction);
    unit("injection_fraction", injection_fraction);
    REORIENT_CHECK(isfinite(injection_sigma_xy) && injection_sigma_xy >= Scalar(0),
                   "MclParams: injection_sigma_xy must be finite and >= 0, got ", injection_sigma_xy);
    REORIENT_CHECK(isfinite(injection_sigma_theta) && injection_sigma_theta >= Scalar(0),
                   "MclParams: injection_sigma_theta must be finite and >= 0, got ", injection_sigma_theta);
    REORIENT_CHECK(isfinite(cluster_radius) && cluster_radius > Scalar(0),
                   "MclParams: cluster_radius must be finite and > 0, got ", cluster_radius);
    REORIENT_CHECK(cluster_heading_radius > Scalar(0) && cluster_heading_radius <= pi_v<Scalar>,
                   "MclParams: cluster_heading_radius must be in (0, pi], got ", cluster_heading_radius);
  }

 private:
  static void unit(const char* name, Scalar v) {
    REORIENT_CHECK(v >= Scalar(0) && v <= Scalar(1), "MclParams: ", name, " must be in [0, 1], got ", v);
  }
};

/// What update() did.
template <class Scalar>
struct UpdateStatus {
  /// True when no particle had a positive, finite posterior weight (every likelihood zero or invalid):
  /// the weights were reset to uniform instead of dividing by zero. The particles are kept.
  bool recovered{false};
  /// Number of particles whose log-likelihood was NaN or +∞ (treated as zero likelihood).
  std::size_t invalid_likelihoods{0};
  /// 1 / Σ w² after the update, in [1, N].
  Scalar effective_sample_size{0};
  /// Largest log-likelihood of the frame (−∞ if none was finite).
  Scalar max_log_likelihood{-std::numeric_limits<Scalar>::infinity()};
};

/// What inject() did.
struct InjectionStatus {
  std::size_t candidates{0};  ///< candidate poses the sensor model derived from the percepts
  std::size_t injected{0};    ///< particles replaced
  std::size_t vetoed{0};      ///< hypotheses the hook refused
};

/// What step() did.
template <class Scalar>
struct StepStatus {
  UpdateStatus<Scalar> update;
  bool resampled{false};
  InjectionStatus injection;
};

/// A cluster of particles: weighted mean pose (heading by circular mean), total weight, covariance of
/// (x, y, θ) with heading deviations wrapped by angle_diff, and number of particles.
template <class Scalar>
struct ParticleCluster {
  Pose2<Scalar> pose;
  Scalar weight{0};
  Eigen::Matrix<Scalar, 3, 3> covariance{Eigen::Matrix<Scalar, 3, 3>::Zero()};
  std::size_t particle_count{0};
};

/// Reusable buffers of cluster_particles().
template <class Scalar>
struct ClusterWorkspace {
  std::vector<std::size_t> order;
  std::vector<std::size_t> assignment;
  std::vector<Pose2<Scalar>> seeds;
  std::vector<CircularAccumulator<Scalar>> headings;
  std::vector<Eigen::Matrix<Scalar, 2, 1>> position_sums;
};

/// Greedy clustering of a belief in (x, y, θ), into `out` sorted by total weight, heaviest first.
///
/// Particles are visited in order of decreasing weight (ties by index, so the result is deterministic);
/// each joins the nearest existing seed within `radius` [m] and `heading_radius` [rad], or becomes the
/// seed of a new cluster. Headings are compared with angle_diff and averaged with CircularAccumulator,
/// and the covariance uses wrapped heading deviations: a cluster around θ = π whose particles straddle
/// the ±π cut is one cluster, with its mean at π and a small heading variance. (AMCL bins raw headings,
/// floor(θ / bin), in its k-d tree and never wraps the bin index, so such a cluster falls apart into a
/// +π half and a −π half of half the weight each, and the "best" cluster is half a hypothesis.)
/// Zero-weight particles are clustered like any other but add nothing.
template <class Belief, class Scalar>
void cluster_particles(const Belief& belief, Scalar radius, Scalar heading_radius,
                       std::vector<ParticleCluster<Scalar>>& out, ClusterWorkspace<Scalar>& ws) {
  using Traits = traits_of<Belief>;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using std::abs;
  static_assert(std::is_same<Scalar, scalar_of<Belief>>::value, "cluster_particles: scalar types differ");
  const std::size_t n = static_cast<std::size_t>(std::distance(std::begin(belief), std::end(belief)));
  const auto at = [&](std::size_t i) -> const auto& { return *(std::begin(belief) + static_cast<std::ptrdiff_t>(i)); };
  out.clear();
  ws.order.resize(n);
  ws.assignment.resize(n);
  ws.seeds.clear();
  ws.headings.clear();
  ws.position_sums.clear();
  for (std::size_t i = 0; i < n; ++i) ws.order[i] = i;
  std::sort(ws.order.begin(), ws.order.end(), [&](std::size_t a, std::size_t b) {
    const Scalar wa = Traits::weight(at(a)), wb = Traits::weight(at(b));
    return wa > wb || (wa == wb && a < b);
  });
  const Scalar r2 = radius * radius;
  for (const std::size_t i : ws.order) {
    const Pose2<Scalar> p = Traits::pose(at(i));
    std::size_t best = ws.seeds.size();
    Scalar best_d = std::numeric_limits<Scalar>::infinity();
    for (std::size_t c = 0; c < ws.seeds.size(); ++c) {
      const Scalar d2 = (p.translation() - ws.seeds[c].translation()).squaredNorm();
      const Scalar dth = angle_diff(p.heading(), ws.seeds[c].heading());
      if (d2 > r2 || abs(dth) > heading_radius) continue;
      const Scalar d = d2 / r2 + (dth * dth) / (heading_radius * heading_radius);
      if (d < best_d) {
        best_d = d;
        best = c;
      }
    }
    if (best == ws.seeds.size()) {
      ws.seeds.push_back(p);
      ws.headings.emplace_back();
      ws.position_sums.push_back(Vector2::Zero());
      out.emplace_back();
    }
    const Scalar w = Traits::weight(at(i));
    ws.assignment[i] = best;
    ws.headings[best].add(p.heading(), w);
    ws.position_sums[best] += w * p.translation();
    out[best].weight += w;
    ++out[best].particle_count;
  }
  for (std::size_t c = 0; c < out.size(); ++c) {
    const Scalar w = out[c].weight;
    const Vector2 mean = w > Scalar(0) ? Vector2(ws.position_sums[c] / w) : ws.seeds[c].translation();
    // A cluster spans less than 2·heading_radius ≤ 2π; its circular mean exists unless all its weight is 0.
    const Scalar heading = ws.headings[c].mean().value_or(ws.seeds[c].heading());
    out[c].pose = Pose2<Scalar>(mean, heading);
  }
  for (std::size_t i = 0; i < n; ++i) {
    auto& cl = out[ws.assignment[i]];
    if (!(cl.weight > Scalar(0))) continue;
    const Pose2<Scalar> p = Traits::pose(at(i));
    const Eigen::Matrix<Scalar, 3, 1> d(p.x() - cl.pose.x(), p.y() - cl.pose.y(),
                                        angle_diff(p.heading(), cl.pose.heading()));
    cl.covariance += (Traits::weight(at(i)) / cl.weight) * d * d.transpose();
  }
  std::stable_sort(out.begin(), out.end(), [](const ParticleCluster<Scalar>& a, const ParticleCluster<Scalar>& b) {
    return a.weight > b.weight;
  });
}

namespace detail {
template <class Sensor, class Percepts, class Pose, class = void>
struct HasCandidatePoses : std::false_type {};
template <class Sensor, class Percepts, class Pose>
struct HasCandidatePoses<Sensor, Percepts, Pose,
                         std::void_t<decltype(std::declval<const Sensor&>().candidate_poses(
                             std::declval<const Percepts&>(), std::declval<std::vector<Pose>&>()))>> : std::true_type {
};
/// Whether the sensor model weighs a whole belief at once (`log_likelihoods(n, pose_at, z, out)`).
template <class Sensor, class Percepts, class Scalar, class = void>
struct HasBatchLogLikelihood : std::false_type {};
template <class Sensor, class Percepts, class Scalar>
struct HasBatchLogLikelihood<Sensor, Percepts, Scalar,
                             std::void_t<decltype(std::declval<const Sensor&>().log_likelihoods(
                                 std::size_t(0), std::declval<const Pose2<Scalar>& (*)(std::size_t)>(),
                                 std::declval<const Percepts&>(), std::declval<Scalar*>()))>>
    : std::true_type {};
}  // namespace detail

template <class Scalar, class MotionModel, class SensorModel>
class MonteCarloLocalization {
 public:
  using Pose = Pose2<Scalar>;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using ParticleType = Particle<Scalar>;
  using Belief = std::vector<ParticleType>;
  /// The injection hook: for an injected hypothesis, the reflection index m ∈ [0, n) to move it to
  /// (0 keeps it, m replaces it by g_m·pose), or nullopt to veto it.
  using InjectionHook = std::function<std::optional<int>(const Pose&)>;

  MonteCarloLocalization(MotionModel motion, SensorModel sensor, SymmetryGroup<Scalar> group,
                         const MclParams<Scalar>& params = {})
      : motion_(std::move(motion)), sensor_(std::move(sensor)), group_(std::move(group)), params_(params) {
    params_.validate();
  }

  const MotionModel& motion_model() const { return motion_; }
  const SensorModel& sensor_model() const { return sensor_; }
  const SymmetryGroup<Scalar>& symmetry_group() const { return group_; }
  const MclParams<Scalar>& params() const { return params_; }
  const Belief& particles() const { return particles_; }

  /// Replaces the particle set (weights need not be normalised; they must be finite, ≥ 0 and not all 0).
  void set_particles(Belief particles) {
    REORIENT_CHECK(!particles.empty(), "MonteCarloLocalization::set_particles: particles must not be empty");
    normalize_weights(particles);
    particles_ = std::move(particles);
  }

  void set_injection_hook(InjectionHook hook) { hook_ = std::move(hook); }
  void clear_injection_hook() { hook_ = nullptr; }

  /// particle_count particles uniform over the rectangle [lo, hi] with uniform headings, equal weights.
  template <class Rng>
  void initialize_uniform(const Vector2& lo, const Vector2& hi, Rng& rng) {
    REORIENT_CHECK(lo.allFinite() && hi.allFinite() && lo.x() < hi.x() && lo.y() < hi.y(),
                   "MonteCarloLocalization::initialize_uniform: need finite lo < hi, got lo = (", lo.x(), ", ", lo.y(),
                   "), hi = (", hi.x(), ", ", hi.y(), ")");
    std::uniform_real_distribution<Scalar> ux(lo.x(), hi.x()), uy(lo.y(), hi.y()), uth(-pi_v<Scalar>, pi_v<Scalar>);
    particles_.resize(params_.particle_count);
    const Scalar w = Scalar(1) / Scalar(particles_.size());
    for (auto& p : particles_) {
      const Scalar x = ux(rng), y = uy(rng), th = uth(rng);
      p = ParticleType{Pose(x, y, th), w};
    }
  }

  /// particle_count particles Gaussian around `mean`: σ_xy [m] per axis, σ_θ [rad]; equal weights.
  template <class Rng>
  void initialize_around(const Pose& mean, Scalar sigma_xy, Scalar sigma_theta, Rng& rng) {
    initialize_around(std::vector<Pose>{mean}, sigma_xy, sigma_theta, rng);
  }

  /// The same around several poses, particle i around means[i mod |means|]: e.g. every pose the rules
  /// allow after a re-placement, which on a symmetric field come as twins.
  template <class Rng>
  void initialize_around(const std::vector<Pose>& means, Scalar sigma_xy, Scalar sigma_theta, Rng& rng) {
    using std::isfinite;
    REORIENT_CHECK(!means.empty(), "MonteCarloLocalization::initialize_around: means must not be empty");
    REORIENT_CHECK(isfinite(sigma_xy) && sigma_xy >= Scalar(0),
                   "MonteCarloLocalization::initialize_around: sigma_xy must be finite and >= 0, got ", sigma_xy);
    REORIENT_CHECK(isfinite(sigma_theta) && sigma_theta >= Scalar(0),
                   "MonteCarloLocalization::initialize_around: sigma_theta must be finite and >= 0, got ", sigma_theta);
    particles_.resize(params_.particle_count);
    const Scalar w = Scalar(1) / Scalar(particles_.size());
    for (std::size_t i = 0; i < particles_.size(); ++i)
      particles_[i] = ParticleType{jitter(means[i % means.size()], sigma_xy, sigma_theta, rng), w};
  }

  /// Moves every particle by a motion-model sample of the odometry increment `delta` (robot frame).
  template <class Rng>
  void predict(const Pose& delta, Rng& rng) {
    for (auto& p : particles_) p.pose = motion_.sample(p.pose, delta, rng);
  }

  /// Multiplies every weight by the likelihood of the percepts and normalises, in the log domain
  /// (w_i ← w_i·exp(ℓ_i − max_j(log w_j + ℓ_j)), so large frames cannot underflow).
  ///
  /// Defined recovery: a NaN or +∞ log-likelihood counts as zero likelihood (and is reported in
  /// invalid_likelihoods); if no particle keeps a positive finite weight, the weights are reset to uniform
  /// and `recovered` is set. The weights are never NaN and always sum to 1 afterwards.
  template <class Percepts>
  UpdateStatus<Scalar> update(const Percepts& z) {
    using std::exp;
    using std::isfinite;
    using std::log;
    require_particles("update");
    UpdateStatus<Scalar> status;
    log_weights_.resize(particles_.size());
    const Scalar neg_inf = -std::numeric_limits<Scalar>::infinity();
    Scalar best = neg_inf;
    // The log-likelihoods first, into log_weights_.
    log_likelihoods_of(
        particles_.size(), [this](std::size_t i) -> const Pose& { return particles_[i].pose; }, z, log_weights_.data());
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      Scalar ll = log_weights_[i];
      if (std::isnan(ll) || ll == std::numeric_limits<Scalar>::infinity()) {
        ++status.invalid_likelihoods;
        ll = neg_inf;
      }
      if (ll > status.max_log_likelihood) status.max_log_likelihood = ll;
      const Scalar w = particles_[i].weight;
      const Scalar lw = (isfinite(w) && w > Scalar(0) && ll > neg_inf) ? log(w) + ll : neg_inf;
      log_weights_[i] = lw;
      if (lw > best) best = lw;
    }
    Scalar total(0);
    if (best > neg_inf) {
      for (std::size_t i = 0; i < particles_.size(); ++i) {
        particles_[i].weight = log_weights_[i] > neg_inf ? exp(log_weights_[i] - best) : Scalar(0);
        total += particles_[i].weight;
      }
    }
    if (!(total > Scalar(0)) || !isfinite(total)) {
      status.recovered = true;
      const Scalar w = Scalar(1) / Scalar(particles_.size());
      for (auto& p : particles_) p.weight = w;
    } else {
      for (auto& p : particles_) p.weight /= total;
    }
    status.effective_sample_size = effective_sample_size();
    return status;
  }

  /// 1 / Σ w² of the current (normalised) weights.
  Scalar effective_sample_size() const {
    Scalar s(0);
    for (const auto& p : particles_) s += p.weight * p.weight;
    return s > Scalar(0) ? Scalar(1) / s : Scalar(0);
  }

  /// Low-variance (systematic) resampling, thesis §3.5.4 / Probabilistic Robotics Table 4.4: one random
  /// offset u ∈ [0, W/N), then the particles at cumulative weights u + k·W/N, k = 0 … N−1, with
  /// N = particle_count. A particle of weight w gets ⌊N·w⌋ or ⌈N·w⌉ copies; zero-weight particles none.
  /// Restores the particle count after purge(). Weights are 1/N afterwards. Uses one random number.
  template <class Rng>
  void resample(Rng& rng) {
    require_particles("resample");
    const std::size_t count = params_.particle_count;
    Scalar total(0);
    for (const auto& p : particles_) total += p.weight;
    REORIENT_CHECK(total > Scalar(0) && std::isfinite(total),
                   "MonteCarloLocalization::resample: total weight must be finite and > 0, got ", total);
    const Scalar step = total / Scalar(count);
    const Scalar u = std::uniform_real_distribution<Scalar>(Scalar(0), step)(rng);
    resampled_.resize(count);
    const Scalar w = Scalar(1) / Scalar(count);
    low_variance_select(
        particles_.size(), [this](std::size_t i) { return particles_[i].weight; }, count, step, u,
        [&](std::size_t k, std::size_t i) { resampled_[k] = ParticleType{particles_[i].pose, w}; });
    particles_.swap(resampled_);
  }

  /// Sensor resetting: replaces round(injection_fraction · N) random particles by hypotheses drawn from
  /// the sensor model's candidate poses for `z`, each candidate chosen with probability proportional to
  /// its likelihood under the whole frame, jittered by injection_sigma_xy / _theta, and then passed to
  /// the injection hook (thesis §3.6.2): m → the hypothesis is replaced by g_m·hypothesis, nullopt → it is
  /// dropped (the particle it would have replaced stays). Injected particles get weight 1/N, then all
  /// weights are renormalised. Throws InvalidArgument if the hook returns an m outside [0, n).
  template <class Percepts, class Rng>
  InjectionStatus inject(const Percepts& z, Rng& rng) {
    using std::exp;
    using std::lround;
    InjectionStatus status;
    require_particles("inject");
    if constexpr (detail::HasCandidatePoses<SensorModel, Percepts, Pose>::value) {
      const auto count = static_cast<std::size_t>(lround(params_.injection_fraction * Scalar(particles_.size())));
      if (count == 0) return status;
      candidates_.clear();
      sensor_.candidate_poses(z, candidates_);
      status.candidates = candidates_.size();
      if (candidates_.empty()) return status;
      cumulative_.resize(candidates_.size());
      log_likelihoods_of(
          candidates_.size(), [this](std::size_t c) -> const Pose& { return candidates_[c]; }, z, cumulative_.data());
      Scalar best = -std::numeric_limits<Scalar>::infinity();
      for (const Scalar s : cumulative_)
        if (s > best) best = s;
      Scalar sum(0);
      for (auto& s : cumulative_) {
        sum += std::isfinite(s) ? exp(s - best) : Scalar(0);
        s = sum;
      }
      if (!(sum > Scalar(0)) || !std::isfinite(sum)) return status;
      std::uniform_real_distribution<Scalar> pick(Scalar(0), sum);
      std::uniform_int_distribution<std::size_t> victim(0, particles_.size() - 1);
      const Scalar w = Scalar(1) / Scalar(particles_.size());
      for (std::size_t k = 0; k < count; ++k) {
        const Scalar r = pick(rng);
        auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), r);
        if (it == cumulative_.end()) --it;
        Pose h = jitter(candidates_[static_cast<std::size_t>(it - cumulative_.begin())], params_.injection_sigma_xy,
                        params_.injection_sigma_theta, rng);
        const std::size_t target = victim(rng);
        if (hook_) {
          const std::optional<int> m = hook_(h);
          if (!m) {
            ++status.vetoed;
            continue;
          }
          REORIENT_CHECK(*m >= 0 && *m < group_.order(),
                         "MonteCarloLocalization::inject: the injection hook returned m = ", *m, ", must be in [0, ",
                         group_.order(), ")");
          h = group_.apply(*m, h);
        }
        particles_[target] = ParticleType{h, w};
        ++status.injected;
      }
      if (status.injected > 0) normalize_weights(particles_);
    } else {
      (void)z;
      (void)rng;
    }
    return status;
  }

  /// One filter cycle: predict(delta), update(z), resample if ESS < resample_ess_fraction · N, inject(z).
  template <class Percepts, class Rng>
  StepStatus<Scalar> step(const Pose& delta, const Percepts& z, Rng& rng) {
    StepStatus<Scalar> status;
    predict(delta, rng);
    status.update = update(z);
    if (status.update.effective_sample_size < params_.resample_ess_fraction * Scalar(params_.particle_count) ||
        particles_.size() != params_.particle_count) {
      resample(rng);
      status.resampled = true;
    }
    status.injection = inject(z, rng);
    return status;
  }

  /// All clusters of the current belief, heaviest first (see cluster_particles). The reference stays
  /// valid until the next call of clusters() or estimate().
  const std::vector<ParticleCluster<Scalar>>& clusters() const {
    require_particles("clusters");
    cluster_particles(particles_, params_.cluster_radius, params_.cluster_heading_radius, clusters_, workspace_);
    return clusters_;
  }

  /// The pose estimate: the heaviest cluster (its weighted mean pose, total weight, covariance).
  ParticleCluster<Scalar> estimate() const { return clusters().front(); }

  /// Reorientation command "flip pose" (thesis §3.3): moves the estimate's twin cluster by g_m.
  /// Returns g_m·estimate.
  Pose flip(int m) {
    REORIENT_CHECK(m >= 0 && m < group_.order(), "MonteCarloLocalization::flip: m must be in [0, ", group_.order(),
                   "), got ", m);
    const Pose e = estimate().pose;
    return reorient::flip(particles_, group_, m, e, params_.metric);
  }

  /// Reorientation command "purge reflection" (thesis §3.3): keeps only the particles nearest to the
  /// estimate's twin `keep` (0 = the estimate itself) and renormalises. The particle count drops
  /// until the next resampling restores it.
  void purge(int keep = 0) {
    REORIENT_CHECK(keep >= 0 && keep < group_.order(), "MonteCarloLocalization::purge: keep must be in [0, ",
                   group_.order(), "), got ", keep);
    const Pose e = estimate().pose;
    reorient::purge(particles_, group_, e, params_.metric, keep);
  }

  /// Reorientation command "reset orientation" (thesis §3.3): positions and weights kept, headings uniform.
  template <class Rng>
  void reset_orientation(Rng& rng) {
    reorient::reset_orientation(particles_, rng);
  }

 private:
  /// log p(z | pose_at(i)) into out[i], i < n: at once where the sensor model weighs many poses at once
  /// (what it computes per frame, it then computes once), else pose by pose.
  template <class Percepts, class PoseAt>
  void log_likelihoods_of(std::size_t n, PoseAt&& pose_at, const Percepts& z, Scalar* out) const {
    if constexpr (detail::HasBatchLogLikelihood<SensorModel, Percepts, Scalar>::value)
      sensor_.log_likelihoods(n, pose_at, z, out);
    else
      for (std::size_t i = 0; i < n; ++i) out[i] = sensor_.log_likelihood(pose_at(i), z);
  }

  void require_particles(const char* where) const {
    REORIENT_CHECK(!particles_.empty(), "MonteCarloLocalization::", where,
                   ": no particles; call initialize_uniform, initialize_around or set_particles first");
  }

  template <class Rng>
  static Pose jitter(const Pose& mean, Scalar sigma_xy, Scalar sigma_theta, Rng& rng) {
    std::normal_distribution<Scalar> normal(Scalar(0), Scalar(1));
    const Scalar dx = sigma_xy * normal(rng), dy = sigma_xy * normal(rng), dth = sigma_theta * normal(rng);
    return Pose(mean.translation() + Vector2(dx, dy), mean.heading() + dth);
  }

  MotionModel motion_;
  SensorModel sensor_;
  SymmetryGroup<Scalar> group_;
  MclParams<Scalar> params_;
  InjectionHook hook_;
  Belief particles_;
  Belief resampled_;
  std::vector<Scalar> log_weights_;
  std::vector<Pose> candidates_;
  std::vector<Scalar> cumulative_;
  mutable std::vector<ParticleCluster<Scalar>> clusters_;
  mutable ClusterWorkspace<Scalar> workspace_;
};

}  // namespace reorient
