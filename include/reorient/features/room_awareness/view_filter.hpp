#pragma once
/// @file
/// ViewDirectionFilter: the particle filter over the camera's view point on the cylinder wall (thesis
/// §3.5, Fig. 3.13): predict with a view motion model (§3.5.3), weight by the distance table (§3.5.2),
/// replace a small fraction of particles per cycle by low-variance resampling and inject a few at the
/// best-scoring tiles (§3.5.4).
///
/// Cycle, exactly:
///  1. predict: every particle moves by the motion model plus noise (view_motion_models.hpp).
///  2. measure: with the distance table d_t (one value per tile), particle i gets
///         w_i ∝ exp(−(d_{t_i} − min_t d_t) / τ),
///     normalised to sum 1 (subtracting the minimum changes nothing after normalisation and keeps exp
///     from underflowing). τ = `temperature`, in the units of d: a particle whose tile scores Δd worse
///     than the best gets e^{−Δd/τ} of its weight. Weights describe the current frame only; the history
///     lives in where the particles are. A frame without perception, or with a flat table (untrained
///     model), carries no information: weights become uniform and step 3 is skipped.
///  3. resample: k = resample_rate·N particles (the fractional part carried over to the next cycle, so
///     the long-run rate is exact) — the k of lowest weight — are replaced by k low-variance (systematic)
///     draws from the weights; then, with injection on, j = injection_rate·N further lowest-weight
///     particles are placed uniformly inside the j best-scoring tiles (the minima of d, §3.5.4). Weights
///     are renormalised.
///
/// The thesis replaces only 2 of 100 particles per cycle (§4.2.5.1, resample rate 0.02) and injects 1
/// (§4.2.5.3): the set changes slowly and resists single bad frames, while the weighted estimate reacts
/// to the current frame at once.
///
/// Estimate: the weighted circular mean of the particles' polar angles (CircularAccumulator), with the
/// weighted mean height and an angular spread √(Σ w_i angle_diff(θ_i, θ̄)²) — eq. 4.4 with weights.
///
/// Every per-frame path (predict, measure, resample, estimate) is allocation-free after construction
/// (and after the first cycle for a given symmetry group order in the twin-aware F^R).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <random>
#include <vector>

#include "reorient/belief/low_variance_resampling.hpp"
#include "reorient/enum_names.hpp"
#include "reorient/error.hpp"
#include "reorient/features/room_awareness/background_model.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/distances.hpp"
#include "reorient/features/room_awareness/view_motion_models.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace reorient {

/// How the particles start (and restart on reset()).
enum class ViewInitialization {
  uniform,  ///< spread evenly over the whole wall (stratified: deterministic, no RNG needed)
  given,    ///< all at (initial_theta, initial_z); the motion noise spreads them from the first cycle
};
template <>
struct EnumNames<ViewInitialization> {
  static constexpr std::array<std::pair<const char*, ViewInitialization>, 2> values{{
    {"uniform", ViewInitialization::uniform},
    {"given", ViewInitialization::given},
  }};
};


template <class Scalar>
struct ViewFilterParams {
  int particles{100};                     ///< N (thesis §4.3: 100)
  ViewDistanceParams<Scalar> distance{};  ///< kind ssd | chi2 | patch (thesis §4.3: ssd)
  ViewMotionParams<Scalar> motion{};      ///< model F^R | F^W | F^S and noise α (thesis §4.3: F^R, 0.02 rad)
  Scalar resample_rate{0.02};             ///< fraction of N replaced per cycle by low-variance resampling (§4.3: 0.02)
  bool injection{true};                   ///< inject at the distance minima (§4.3: on)
  Scalar injection_rate{0.01};            ///< fraction of N injected per cycle (§3.5.4: one percent)
  /// τ, in the units of the distance (per-tile SSD for the default). 0.02: a tile 0.1 worse than the
  /// best — about the SSD between unrelated room histograms — weighs e^{−5} ≈ 0.7 % of the best.
  Scalar temperature{0.02};
  ViewInitialization initialization{ViewInitialization::uniform};
  Scalar initial_theta{0};  ///< rad, start polar angle for initialisation = given
  Scalar initial_z{1};      ///< m, start height for initialisation = given (clamped onto the band)

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(particles >= 1 && particles <= 1000000, "ViewFilterParams: particles must be in [1, 1000000], got ",
                   particles);
    REORIENT_CHECK(isfinite(resample_rate) && resample_rate >= Scalar(0) && resample_rate <= Scalar(1),
                   "ViewFilterParams: resample_rate must be in [0, 1], got ", resample_rate);
    REORIENT_CHECK(isfinite(injection_rate) && injection_rate >= Scalar(0) && injection_rate <= Scalar(1),
                   "ViewFilterParams: injection_rate must be in [0, 1], got ", injection_rate);
    REORIENT_CHECK(resample_rate + (injection ? injection_rate : Scalar(0)) <= Scalar(1),
                   "ViewFilterParams: resample_rate + injection_rate must be <= 1, got ", resample_rate, " + ",
                   injection_rate);
    REORIENT_CHECK(isfinite(temperature) && temperature > Scalar(0),
                   "ViewFilterParams: temperature must be finite and > 0, got ", temperature);
    REORIENT_CHECK(isfinite(initial_theta) && isfinite(initial_z),
                   "ViewFilterParams: initial_theta and initial_z must be finite");
    distance.validate();
    motion.validate();
  }
};

/// The filter's view estimate.
template <class Scalar>
struct ViewEstimate {
  Scalar theta{0};             ///< rad, weighted circular mean of the polar angles
  Scalar z{0};                 ///< m, weighted mean height
  Scalar resultant_length{0};  ///< in [0, 1]: 1 when all weight is on one angle
  Scalar spread{0};            ///< rad, weighted RMS angular deviation from theta (eq. 4.4 with weights)
  bool defined{false};         ///< false when the resultant vanishes (no preferred direction)
};

template <class Scalar>
class ViewDirectionFilter {
 public:
  using Particle = ViewParticle<Scalar>;
  using Particles = std::vector<Particle>;

  explicit ViewDirectionFilter(const Cylinder<Scalar>& cylinder, const ViewFilterParams<Scalar>& params = {})
      : cylinder_(cylinder), params_(params), motion_(cylinder, params.motion) {
    params_.validate();
    distances_.assign(static_cast<std::size_t>(cylinder_.tiles()), Scalar(0));
    tile_order_.resize(distances_.size());
    particles_.resize(static_cast<std::size_t>(params_.particles));
    resize_buffers();
    reset();
  }

  const Cylinder<Scalar>& cylinder() const { return cylinder_; }
  const ViewFilterParams<Scalar>& params() const { return params_; }
  const Particles& particles() const { return particles_; }
  int size() const { return static_cast<int>(particles_.size()); }
  /// The last distance table (one value per tile); meaningful while has_measurement().
  const std::vector<Scalar>& distances() const { return distances_; }
  /// Whether the last cycle carried information (perception and a non-flat table).
  bool has_measurement() const { return has_measurement_; }

  /// Restarts as the params' initialisation says.
  void reset() {
    if (params_.initialization == ViewInitialization::given)
      reset_at(params_.initial_theta, params_.initial_z);
    else
      reset_uniform();
  }

  /// N particles spread evenly: polar angles on a regular grid, heights on a golden-ratio sequence over
  /// the band (so that the rows are covered evenly for any N), equal weights.
  void reset_uniform() {
    using std::floor;
    const std::size_t n = particles_.size();
    const Scalar band = cylinder_.params().z_max - cylinder_.params().z_min;
    const Scalar golden = Scalar(0.6180339887498949);
    for (std::size_t i = 0; i < n; ++i) {
      const Scalar theta = -pi_v<Scalar> + Scalar(2) * pi_v<Scalar> * (Scalar(i) + Scalar(0.5)) / Scalar(n);
      const Scalar u = Scalar(i) * golden + Scalar(0.5);
      particles_[i] = place_view_particle(cylinder_, theta, cylinder_.params().z_min + band * (u - floor(u)),
                                          Scalar(1) / Scalar(n));
    }
    start();
  }

  /// N particles at one wall point (the thesis' "initialised on p_v", §4.2.5), equal weights.
  void reset_at(Scalar theta, Scalar z) {
    const std::size_t n = particles_.size();
    const Particle p = place_view_particle(cylinder_, theta, z, Scalar(1) / Scalar(n));
    std::fill(particles_.begin(), particles_.end(), p);
    start();
  }

  /// A given particle set (any size >= 1); θ wrapped, z clamped, tiles recomputed, weights normalised.
  /// Throws InvalidArgument for an empty set, a non-finite point, a negative or non-finite weight, or
  /// weights that sum to zero.
  void reset(const Particles& particles) {
    using std::isfinite;
    REORIENT_CHECK(!particles.empty(), "ViewDirectionFilter::reset: the particle set is empty");
    Scalar total(0);
    for (std::size_t i = 0; i < particles.size(); ++i) {
      const Particle& p = particles[i];
      REORIENT_CHECK(isfinite(p.theta) && isfinite(p.z), "ViewDirectionFilter::reset: particle ", i,
                     " has a non-finite point (", p.theta, ", ", p.z, ")");
      REORIENT_CHECK(isfinite(p.weight) && p.weight >= Scalar(0), "ViewDirectionFilter::reset: particle ", i,
                     " has weight ", p.weight, "; weights must be finite and >= 0");
      total += p.weight;
    }
    REORIENT_CHECK(total > Scalar(0), "ViewDirectionFilter::reset: the weights sum to 0");
    particles_.resize(particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i)
      particles_[i] = place_view_particle(cylinder_, particles[i].theta, particles[i].z, particles[i].weight / total);
    resize_buffers();
    start();
  }

  /// Step 1: moves every particle by the motion model; `twins` enables the twin-aware F^R
  /// (ViewMotion::apply).
  void predict(const CameraMotion<Scalar>& motion, std::mt19937& rng, const SymmetryGroup<Scalar>* twins = nullptr) {
    motion_.apply(particles_, motion, rng, twins);
  }

  /// Step 2 from perception: computes the distance table (view_distances) and weights the particles.
  void measure(const BackgroundModel<Scalar>& model, const PerceivedTiles<Scalar>& perceived, int view_center_tile) {
    if (perceived.empty()) {
      clear_measurement();
      return;
    }
    view_distances(cylinder_, model, perceived, view_center_tile, params_.distance, distances_);
    weigh();
  }

  /// Step 2 from any distance table with one finite value per tile (e.g. ideal_distances).
  void measure(const std::vector<Scalar>& tile_distances) {
    using std::isfinite;
    REORIENT_CHECK(tile_distances.size() == distances_.size(), "ViewDirectionFilter::measure: got ",
                   tile_distances.size(), " tile distances, the cylinder has ", distances_.size(), " tiles");
    for (std::size_t t = 0; t < tile_distances.size(); ++t)
      REORIENT_CHECK(isfinite(tile_distances[t]), "ViewDirectionFilter::measure: distance of tile ", t,
                     " is not finite (", tile_distances[t], ")");
    std::copy(tile_distances.begin(), tile_distances.end(), distances_.begin());
    weigh();
  }

  /// A cycle without information: uniform weights, no resampling.
  void clear_measurement() {
    has_measurement_ = false;
    const Scalar w = Scalar(1) / Scalar(particles_.size());
    for (auto& p : particles_) p.weight = w;
  }

  /// Step 3: partial low-variance resampling and injection at the best tiles (no-op without information).
  void resample(std::mt19937& rng) {
    using std::exp;
    using std::floor;
    if (!has_measurement_) return;
    const std::size_t n = particles_.size();
    resample_carry_ += params_.resample_rate * Scalar(n);
    std::size_t k = static_cast<std::size_t>(floor(resample_carry_));
    resample_carry_ -= Scalar(k);
    std::size_t j = 0;
    if (params_.injection) {
      injection_carry_ += params_.injection_rate * Scalar(n);
      j = static_cast<std::size_t>(floor(injection_carry_));
      injection_carry_ -= Scalar(j);
    }
    k = std::min(k, n);
    j = std::min(j, n - k);
    if (k + j == 0) return;

    // The k + j lightest particles, ordered by (weight, index) so that the choice is deterministic.
    std::iota(order_.begin(), order_.end(), std::size_t(0));
    const auto lighter = [this](std::size_t a, std::size_t b) {
      return particles_[a].weight < particles_[b].weight || (particles_[a].weight == particles_[b].weight && a < b);
    };
    std::nth_element(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(k + j - 1), order_.end(), lighter);
    std::sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(k + j), lighter);

    if (k > 0) {
      // Systematic draws u_i = (u + i)/k over the cumulative weights; sources copied before any slot is
      // overwritten, since a light particle can itself be drawn.
      const Scalar step = Scalar(1) / Scalar(k);
      low_variance_select(
          n, [this](std::size_t i) { return particles_[i].weight; }, k, step, step * Scalar(detail::unit_open(rng)),
          [this](std::size_t i, std::size_t src) { scratch_[i] = particles_[src]; });
      for (std::size_t i = 0; i < k; ++i) particles_[order_[i]] = scratch_[i];
    }

    if (j > 0) {
      const std::size_t tiles = tile_order_.size();
      const std::size_t best = std::min(j, tiles);
      std::iota(tile_order_.begin(), tile_order_.end(), 0);
      std::partial_sort(tile_order_.begin(), tile_order_.begin() + static_cast<std::ptrdiff_t>(best), tile_order_.end(),
                        [this](int a, int b) {
                          const Scalar da = distances_[static_cast<std::size_t>(a)];
                          const Scalar db = distances_[static_cast<std::size_t>(b)];
                          return da < db || (da == db && a < b);
                        });
      const Scalar width = cylinder_.column_width(), height = cylinder_.row_height();
      for (std::size_t i = 0; i < j; ++i) {
        const int t = tile_order_[i % best];
        const Scalar theta0 = cylinder_.params().first_column_angle + Scalar(cylinder_.column_of(t)) * width;
        const Scalar z0 = cylinder_.params().z_min + Scalar(cylinder_.row_of(t)) * height;
        const Scalar theta = detail::uniform_real(rng, theta0, theta0 + width);
        const Scalar z = detail::uniform_real(rng, z0, z0 + height);
        particles_[order_[k + i]] = place_view_particle(cylinder_, theta, z, weight_of(t) * weight_scale_);
      }
    }
    normalise();
  }

  /// One full cycle: predict, then measure and resample when there is perception.
  void update(const CameraMotion<Scalar>& motion, const BackgroundModel<Scalar>& model,
              const PerceivedTiles<Scalar>& perceived, int view_center_tile, std::mt19937& rng,
              const SymmetryGroup<Scalar>* twins = nullptr) {
    predict(motion, rng, twins);
    measure(model, perceived, view_center_tile);
    resample(rng);
  }

  /// One full cycle with a given distance table (e.g. the ideal measurement).
  void update(const CameraMotion<Scalar>& motion, const std::vector<Scalar>& tile_distances, std::mt19937& rng,
              const SymmetryGroup<Scalar>* twins = nullptr) {
    predict(motion, rng, twins);
    measure(tile_distances);
    resample(rng);
  }

  ViewEstimate<Scalar> estimate() const {
    CircularAccumulator<Scalar> acc;
    Scalar z(0), total(0);
    for (const auto& p : particles_) {
      acc.add(p.theta, p.weight);
      z += p.weight * p.z;
      total += p.weight;
    }
    ViewEstimate<Scalar> e;
    e.resultant_length = acc.resultant_length();
    const auto mean = acc.mean();
    if (!mean || !(total > Scalar(0))) return e;
    e.defined = true;
    e.theta = wrap_angle(*mean);
    e.z = z / total;
    Scalar var(0);
    for (const auto& p : particles_) {
      const Scalar d = angle_diff(p.theta, e.theta);
      var += p.weight * d * d;
    }
    using std::sqrt;
    e.spread = sqrt(var / total);
    return e;
  }

 private:
  void resize_buffers() {
    order_.resize(particles_.size());
    scratch_.resize(particles_.size());
  }

  void start() {
    has_measurement_ = false;
    resample_carry_ = injection_carry_ = Scalar(0);
    min_distance_ = Scalar(0);
    weight_scale_ = Scalar(1);
  }

  Scalar weight_of(int tile) const {
    using std::exp;
    return exp(-(distances_[static_cast<std::size_t>(tile)] - min_distance_) / params_.temperature);
  }

  void weigh() {
    const auto [lo, hi] = std::minmax_element(distances_.begin(), distances_.end());
    // A flat table (nothing trained, or a featureless room) says nothing about the view: treating it as
    // information would inject every cycle at the lowest tile id.
    const Scalar scale = std::max(std::abs(*lo), std::abs(*hi));
    if (!(*hi - *lo > scale * Scalar(16) * Eigen::NumTraits<Scalar>::epsilon())) {
      clear_measurement();
      return;
    }
    min_distance_ = *lo;
    Scalar total(0);
    for (auto& p : particles_) total += (p.weight = weight_of(p.tile));
    // Injected particles get weight_of(t) on the same scale as the normalised set (resample()).
    weight_scale_ = total > Scalar(0) ? Scalar(1) / total : Scalar(1);
    has_measurement_ = true;
    normalise();
  }

  void normalise() {
    Scalar total(0);
    for (const auto& p : particles_) total += p.weight;
    // Only reachable with every weight underflowed to 0; fall back to uniform.
    if (!(total > Scalar(0))) {
      for (auto& p : particles_) p.weight = Scalar(1) / Scalar(particles_.size());
      return;
    }
    for (auto& p : particles_) p.weight /= total;
  }

  Cylinder<Scalar> cylinder_;
  ViewFilterParams<Scalar> params_;
  ViewMotion<Scalar> motion_;
  Particles particles_;
  Particles scratch_;
  std::vector<std::size_t> order_;
  std::vector<int> tile_order_;
  std::vector<Scalar> distances_;
  Scalar min_distance_{0};
  Scalar weight_scale_{1};
  Scalar resample_carry_{0}, injection_carry_{0};
  bool has_measurement_{false};
};

using ViewDirectionFilterd = ViewDirectionFilter<double>;
using ViewDirectionFilterf = ViewDirectionFilter<float>;

}  // namespace reorient
