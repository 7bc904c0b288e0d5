#include "reorient/calibration/confidence_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/ceres.h>

#include "reorient/error.hpp"

namespace reorient::calibration {

namespace {

/// The n residuals p_m − y_m of one sample under log T and log floor: the Brier score's terms.
struct BrierResidual {
  const std::vector<double>* confidence;
  int true_twin;

  template <class T>
  bool operator()(const T* const log_t, const T* const log_floor, T* residual) const {
    std::vector<T> p;
    calibrated_probabilities(*confidence, ceres::exp(log_t[0]), ceres::exp(log_floor[0]), p);
    for (std::size_t m = 0; m < p.size(); ++m)
      residual[m] = p[m] - T(static_cast<int>(m) == true_twin ? 1.0 : 0.0);
    return true;
  }
};

// Bounds of log T: beyond e^±6 (T ≈ 0.0025 or 400) the evidence is a hard switch or pure noise, and the
// data that would ask for it say so more plainly than a number would.
constexpr double kLogTemperatureBound = 6.0;
// log floor ≥ log 1e-9: a floor far below every confidence a feature reports changes nothing.
constexpr double kLogFloorMin = -9.0 * 2.302585092994046;
constexpr double kLogFloorMax = 3.0 * 2.302585092994046;  // floor ≤ 1000, ConfidenceCalibrationParams' domain

}  // namespace

void ConfidenceFitParams::validate() const {
  REORIENT_CHECK(min_samples >= 1, "ConfidenceFitParams: min_samples must be >= 1, got ", min_samples);
  REORIENT_CHECK(max_iterations >= 1, "ConfidenceFitParams: max_iterations must be >= 1, got ", max_iterations);
  initial.validate();
}

std::vector<double> probabilities_as_recorded(const std::vector<double>& c) {
  const double n = static_cast<double>(c.size());
  const double u = unassigned_share(c);
  std::vector<double> p(c.size());
  double total = 0;
  for (std::size_t m = 0; m < c.size(); ++m) total += (p[m] = c[m] + u);
  for (double& v : p) v = total > 0 ? v / total : 1.0 / n;
  return p;
}

int check_confidence_samples(const std::vector<ConfidenceSample>& samples) {
  if (samples.empty()) return 0;
  const int n = static_cast<int>(samples.front().confidence.size());
  REORIENT_CHECK(n >= 2, "confidence calibration: sample 0 has ", n,
                 " confidences; calibration needs at least 2 twins (a map with a symmetry)");
  std::size_t first = samples.size(), bad = 0;
  const auto count_bad = [&](auto&& is_bad) {
    first = samples.size();
    bad = 0;
    for (std::size_t i = 0; i < samples.size(); ++i)
      if (is_bad(samples[i])) {
        if (bad++ == 0) first = i;
      }
  };
  count_bad([n](const ConfidenceSample& s) { return static_cast<int>(s.confidence.size()) != n; });
  REORIENT_CHECK(bad == 0, "confidence calibration: ", bad, " of ", samples.size(), " samples do not have ", n,
                 " confidences (the first: sample ", first, " with ", samples[first].confidence.size(), ")");
  count_bad([n](const ConfidenceSample& s) { return s.true_twin < 0 || s.true_twin >= n; });
  REORIENT_CHECK(bad == 0, "confidence calibration: ", bad, " of ", samples.size(),
                 " samples have no ground truth (true twin in [0, ", n, ")); the first: sample ", first,
                 " with true twin ", samples[first].true_twin);
  count_bad([](const ConfidenceSample& s) {
    return std::any_of(s.confidence.begin(), s.confidence.end(), [](double c) { return !std::isfinite(c) || c < 0; });
  });
  if (bad > 0) {
    const auto& c = samples[first].confidence;
    const std::size_t m = static_cast<std::size_t>(
        std::find_if(c.begin(), c.end(), [](double v) { return !std::isfinite(v) || v < 0; }) - c.begin());
    throw InvalidArgument(detail::concat("confidence calibration: ", bad, " of ", samples.size(),
                                         " samples have a non-finite or negative confidence (the first: sample ",
                                         first, ", twin ", m, ": ", c[m], ")"));
  }
  return n;
}

CalibrationScores score_confidences(const std::vector<ConfidenceSample>& samples,
                                    const std::optional<ConfidenceCalibrationParams<double>>& mapping) {
  check_confidence_samples(samples);
  if (mapping) mapping->validate();
  CalibrationScores out;
  out.samples = samples.size();
  out.bins.resize(kEceBins);
  for (int b = 0; b < kEceBins; ++b) {
    out.bins[static_cast<std::size_t>(b)].lower = static_cast<double>(b) / kEceBins;
    out.bins[static_cast<std::size_t>(b)].upper = static_cast<double>(b + 1) / kEceBins;
  }
  if (samples.empty()) return out;
  std::vector<double> hits(kEceBins, 0.0), p;
  std::size_t predictions = 0;
  for (const ConfidenceSample& s : samples) {
    if (mapping)
      calibrated_probabilities(s.confidence, mapping->temperature, mapping->floor, p);
    else
      p = probabilities_as_recorded(s.confidence);
    for (std::size_t m = 0; m < p.size(); ++m) {
      const double y = static_cast<int>(m) == s.true_twin ? 1.0 : 0.0;
      out.brier += (p[m] - y) * (p[m] - y);
      const int b = std::clamp(static_cast<int>(std::floor(p[m] * kEceBins)), 0, kEceBins - 1);
      ReliabilityBin& bin = out.bins[static_cast<std::size_t>(b)];
      ++bin.count;
      bin.mean_predicted += p[m];
      hits[static_cast<std::size_t>(b)] += y;
      ++predictions;
    }
    out.log_loss -= std::log(std::max(p[static_cast<std::size_t>(s.true_twin)], 1e-300));
  }
  const double total = static_cast<double>(samples.size());
  out.brier /= total;
  out.log_loss /= total;
  for (int b = 0; b < kEceBins; ++b) {
    ReliabilityBin& bin = out.bins[static_cast<std::size_t>(b)];
    if (bin.count == 0) continue;
    const double count = static_cast<double>(bin.count);
    bin.mean_predicted /= count;
    bin.frequency = hits[static_cast<std::size_t>(b)] / count;
    out.ece += count / static_cast<double>(predictions) * std::abs(bin.mean_predicted - bin.frequency);
  }
  return out;
}

ConfidenceFit fit_confidence_calibration(const std::vector<ConfidenceSample>& samples,
                                         const ConfidenceFitParams& params) {
  params.validate();
  const int n = check_confidence_samples(samples);
  if (samples.size() < params.min_samples)
    throw CalibrationError(detail::concat("confidence calibration: ", samples.size(),
                                          " samples with ground truth, need at least ", params.min_samples));
  std::vector<std::size_t> per_twin(static_cast<std::size_t>(n), 0);
  for (const ConfidenceSample& s : samples) ++per_twin[static_cast<std::size_t>(s.true_twin)];
  const auto only = std::find(per_twin.begin(), per_twin.end(), samples.size());
  if (only != per_twin.end())
    throw CalibrationError(detail::concat(
        "confidence calibration: all ", samples.size(), " samples have twin ", only - per_twin.begin(),
        " as the true one; a temperature cannot be told apart from that twin's base rate (record frames where "
        "the estimate is on a wrong twin too, e.g. wrong-side starts)"));

  double log_t = std::log(params.initial.temperature), log_floor = std::log(params.initial.floor);
  ceres::Problem problem;
  for (const ConfidenceSample& s : samples)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<BrierResidual, ceres::DYNAMIC, 1, 1>(
                                 new BrierResidual{&s.confidence, s.true_twin}, n),
                             nullptr, &log_t, &log_floor);
  problem.SetParameterLowerBound(&log_t, 0, -kLogTemperatureBound);
  problem.SetParameterUpperBound(&log_t, 0, kLogTemperatureBound);
  problem.SetParameterLowerBound(&log_floor, 0, kLogFloorMin);
  problem.SetParameterUpperBound(&log_floor, 0, kLogFloorMax);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = params.max_iterations;
  options.num_threads = 1;
  // The Brier score is not convex in (log T, log floor): evidence that is sometimes confidently wrong
  // has one basin where a large floor caps the certainty and another where a large T flattens every
  // reading. Solving from the given start and from a large floor and keeping the lower cost finds the
  // better of the two.
  ceres::Solver::Summary summary;
  double best_t = log_t, best_floor = log_floor;
  bool solved = false;
  for (const double start_floor : {params.initial.floor, 0.3, 3.0}) {
    log_t = std::log(params.initial.temperature);
    log_floor = std::log(start_floor);
    ceres::Solver::Summary s;
    ceres::Solve(options, &problem, &s);
    if (!s.IsSolutionUsable() || s.termination_type != ceres::CONVERGENCE) {
      if (!solved) summary = s;
      continue;
    }
    if (!solved || s.final_cost < summary.final_cost) {
      summary = s;
      best_t = log_t;
      best_floor = log_floor;
    }
    solved = true;
  }
  if (!solved)
    throw CalibrationError("confidence calibration: the solve did not converge: " + summary.BriefReport());
  log_t = best_t;
  log_floor = best_floor;

  ConfidenceFit out;
  out.params.temperature = std::exp(log_t);
  out.params.floor = std::min(1000.0, std::exp(log_floor));
  out.iterations = static_cast<int>(summary.iterations.size());
  out.summary = summary.BriefReport();
  out.temperature_std = out.floor_std = std::numeric_limits<double>::quiet_NaN();
  // Ceres takes the residuals as unit-variance; the Brier terms are not, so scale by their variance.
  const double s2 = 2.0 * summary.final_cost / std::max(1.0, static_cast<double>(samples.size()) * n - 2.0);
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  double var_t = 0, var_floor = 0;
  // The floor is undetermined when it sits at its lower bound or trades off exactly against the
  // temperature (no confidence comes near it): J^T J of the two parameters is then (near) singular, which
  // is checked here rather than left to ceres::Covariance to report.
  bool floor_free = log_floor > kLogFloorMin + 1e-6;
  if (floor_free) {
    ceres::CRSMatrix jacobian;
    problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &jacobian);
    double a = 0, b = 0, c = 0;  // J^T J = [a b; b c]
    for (int row = 0; row < jacobian.num_rows; ++row) {
      double j[2] = {0, 0};
      for (int k = jacobian.rows[row]; k < jacobian.rows[row + 1]; ++k) j[jacobian.cols[k]] = jacobian.values[k];
      a += j[0] * j[0];
      b += j[0] * j[1];
      c += j[1] * j[1];
    }
    const double trace = a + c, det = a * c - b * b;
    floor_free = trace > 0 && det > 1e-10 * trace * trace;
  }
  ceres::Covariance joint(co);
  using Blocks = std::vector<std::pair<const double*, const double*>>;
  if (floor_free && joint.Compute(Blocks{{&log_t, &log_t}, {&log_floor, &log_floor}}, &problem) &&
      joint.GetCovarianceBlock(&log_t, &log_t, &var_t) && joint.GetCovarianceBlock(&log_floor, &log_floor, &var_floor)) {
    out.temperature_std = out.params.temperature * std::sqrt(std::max(0.0, var_t * s2));
    out.floor_std = out.params.floor * std::sqrt(std::max(0.0, var_floor * s2));
  } else {
    // The floor undetermined: the temperature's uncertainty with the floor held, the floor's left NaN.
    problem.SetParameterBlockConstant(&log_floor);
    ceres::Covariance alone(co);
    if (alone.Compute(Blocks{{&log_t, &log_t}}, &problem) && alone.GetCovarianceBlock(&log_t, &log_t, &var_t))
      out.temperature_std = out.params.temperature * std::sqrt(std::max(0.0, var_t * s2));
  }
  out.before = score_confidences(samples, std::nullopt);
  out.after = score_confidences(samples, out.params);
  return out;
}

}  // namespace reorient::calibration
