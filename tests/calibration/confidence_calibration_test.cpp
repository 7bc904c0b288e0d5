// The confidence calibration: the mapping's laws (core), the scores, the Ceres fit on data drawn from a
// known model, the refusals, and the controller reading calibrated evidence.
#include <catch2/catch.hpp>
#include <rapidcheck.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "reorient/behaviour/reorientation_controller.hpp"
#include "reorient/calibration/confidence_calibration.hpp"
#include "reorient/features/confidence_calibration.hpp"
#include "support/generators.hpp"

using namespace reorient;
using namespace reorient::calibration;
using Catch::Matchers::Contains;
using reorient::testing::scalar_in;

namespace {

/// A point on the simplex of n twins (flat Dirichlet), with a share `unassigned` left to no twin.
std::vector<double> draw_confidences(int n, double unassigned, std::mt19937& rng) {
  std::exponential_distribution<double> e(1.0);
  std::vector<double> c(static_cast<std::size_t>(n));
  double sum = 0;
  for (double& v : c) sum += (v = e(rng));
  for (double& v : c) v *= (1.0 - unassigned) / sum;
  return c;
}

int draw_twin(const std::vector<double>& p, std::mt19937& rng) {
  std::discrete_distribution<int> d(p.begin(), p.end());
  return d(rng);
}

/// Samples whose true twin is drawn from p = calibrated_probabilities(c, T, floor): the known model.
std::vector<ConfidenceSample> samples_from_model(int n, double temperature, double floor, std::size_t count,
                                                 unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<ConfidenceSample> out(count);
  std::vector<double> p;
  for (auto& s : out) {
    s.confidence = draw_confidences(n, 0.0, rng);
    calibrated_probabilities(s.confidence, temperature, floor, p);
    s.true_twin = draw_twin(p, rng);
  }
  return out;
}

template <class Scalar>
void check_mapping_laws() {
  const bool ok = rc::check("p sums to 1, lies in (0, 1), keeps the order of c and is equivariant", [] {
    const int n = *rc::gen::inRange(2, 7);
    const Scalar temperature = *scalar_in<Scalar>(Scalar(0.2), Scalar(5));
    const Scalar floor = *scalar_in<Scalar>(Scalar(1e-3), Scalar(0.5));
    std::vector<Scalar> c(static_cast<std::size_t>(n));
    for (auto& v : c) v = *scalar_in<Scalar>(Scalar(0), Scalar(1) / Scalar(n));
    std::vector<Scalar> p;
    calibrated_probabilities(c, temperature, floor, p);
    RC_ASSERT(static_cast<int>(p.size()) == n);
    Scalar sum(0);
    for (const Scalar v : p) {
      RC_ASSERT(v > Scalar(0));
      RC_ASSERT(v < Scalar(1));
      sum += v;
    }
    RC_ASSERT(std::abs(sum - Scalar(1)) < Scalar(1e-5));
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        if (c[static_cast<std::size_t>(a)] < c[static_cast<std::size_t>(b)])
          RC_ASSERT(p[static_cast<std::size_t>(a)] < p[static_cast<std::size_t>(b)]);
    // Monotone: raising one twin's confidence (within the unassigned share) raises its probability.
    const int k = *rc::gen::inRange(0, n);
    std::vector<Scalar> raised = c, q;
    raised[static_cast<std::size_t>(k)] += Scalar(0.5) / Scalar(n);
    calibrated_probabilities(raised, temperature, floor, q);
    RC_ASSERT(q[static_cast<std::size_t>(k)] > p[static_cast<std::size_t>(k)]);
    // Relabelling the twins relabels the probabilities.
    const int shift = *rc::gen::inRange(0, n);
    std::vector<Scalar> rotated = c, r;
    reindex_to_twin(rotated, shift);
    calibrated_probabilities(rotated, temperature, floor, r);
    reindex_to_twin(p, shift);
    for (int m = 0; m < n; ++m)
      RC_ASSERT(std::abs(r[static_cast<std::size_t>(m)] - p[static_cast<std::size_t>(m)]) < Scalar(1e-5));
  });
  CHECK(ok);
}

}  // namespace

TEST_CASE("calibrated_probabilities: a distribution over the twins, monotone, equivariant", "[calibration][confidence]") {
  check_mapping_laws<double>();
  check_mapping_laws<float>();
}

TEST_CASE("ConfidenceCalibration: T = 1 with a vanishing floor keeps normalised evidence", "[calibration][confidence]") {
  const ConfidenceCalibrationd identity({1.0, 1e-12});
  SymmetryEvidence<double> e(3);
  e.confidence = {0.1, 0.6, 0.3};
  e.available = true;
  const auto out = identity(e);
  REQUIRE(out.available);
  for (std::size_t m = 0; m < 3; ++m) CHECK(out.confidence[m] == Approx(e.confidence[m]).margin(1e-9));
  // Unavailable evidence passes unchanged; a strong temperature softens.
  SymmetryEvidence<double> none(3);
  none.confidence = {0.2, 0.2, 0.2};
  CHECK(ConfidenceCalibrationd({3.0, 0.01})(none).confidence == none.confidence);
  const auto soft = ConfidenceCalibrationd({3.0, 0.01})(e);
  CHECK(soft.confidence[1] < 0.6);
  CHECK(soft.confidence[1] > soft.confidence[2]);
  CHECK_THROWS_WITH(ConfidenceCalibrationd({0.0, 0.01}), Contains("temperature"));
  CHECK_THROWS_WITH(ConfidenceCalibrationd({1.0, 0.0}), Contains("floor"));
}

TEST_CASE("score_confidences: a calibrated predictor has a small ECE, a sharpened one does not",
          "[calibration][confidence]") {
  const bool ok = rc::check("ECE of outcomes drawn from the predicted probabilities", [] {
    const int n = *rc::gen::inRange(2, 5);
    std::mt19937 rng(*rc::gen::arbitrary<unsigned>());
    std::vector<ConfidenceSample> calibrated(4000), sharpened(4000);
    for (std::size_t i = 0; i < calibrated.size(); ++i) {
      auto p = draw_confidences(n, 0.0, rng);
      const int truth = draw_twin(p, rng);
      calibrated[i] = {p, truth};
      // Cubing and renormalising makes every probability more extreme than the outcomes justify.
      double total = 0;
      for (double& v : p) total += (v = v * v * v);
      for (double& v : p) v /= total;
      sharpened[i] = {p, truth};
    }
    const CalibrationScores good = score_confidences(calibrated, std::nullopt);
    const CalibrationScores bad = score_confidences(sharpened, std::nullopt);
    RC_ASSERT(good.ece < 0.03);
    RC_ASSERT(bad.ece > 0.08);
    RC_ASSERT(good.brier < bad.brier);
    std::size_t count = 0;
    for (const auto& b : good.bins) count += b.count;
    RC_ASSERT(count == calibrated.size() * static_cast<std::size_t>(n));
  });
  CHECK(ok);
}

TEST_CASE("score_confidences: hand-computed ECE and Brier", "[calibration][confidence]") {
  // Two samples, n = 2: predictions 0.8/0.2 (right) and 0.8/0.2 (wrong): bin 8 holds 0.8 twice with one
  // hit (|0.8 − 0.5| = 0.3), bin 2 holds 0.2 twice with one hit (0.3): ECE 0.3. Brier: (0.04 + 0.04 +
  // 0.64 + 0.64) / 2 = 0.68.
  const std::vector<ConfidenceSample> s{{{0.8, 0.2}, 0}, {{0.8, 0.2}, 1}};
  const CalibrationScores sc = score_confidences(s, std::nullopt);
  CHECK(sc.ece == Approx(0.3));
  CHECK(sc.brier == Approx(0.68));
  CHECK(sc.bins[8].count == 2);
  CHECK(sc.bins[8].frequency == Approx(0.5));
  // Unassigned mass is spread evenly before scoring: (0.5, 0.1) reads as (0.7, 0.3).
  const auto p = probabilities_as_recorded({0.5, 0.1});
  CHECK(p[0] == Approx(0.7));
  CHECK(p[1] == Approx(0.3));
}

TEST_CASE("fit_confidence_calibration reaches the Brier score of the model the outcomes came from", "[calibration][confidence]") {
  const bool ok = rc::check("fitted probabilities are the model's, at a Brier score no worse", [] {
    const int n = *rc::gen::inRange(2, 5);
    const double temperature = *scalar_in<double>(0.4, 3.0);
    const auto samples = samples_from_model(n, temperature, 0.02, 4000, *rc::gen::arbitrary<unsigned>());
    const ConfidenceFit fit = fit_confidence_calibration(samples);
    // T and the floor trade off (with n = 2, T = 0.4, floor 0.02 the data fit T = 0.13 with floor 1 as
    // well), so T itself is not identifiable; what the fit must do is minimise the Brier score at least as
    // well as the model the outcomes came from, and give that model's probabilities.
    double gap = 0, brier_fit = 0, brier_model = 0;
    std::vector<double> fitted, truth;
    for (const auto& s : samples) {
      calibrated_probabilities(s.confidence, fit.params.temperature, fit.params.floor, fitted);
      calibrated_probabilities(s.confidence, temperature, 0.02, truth);
      for (std::size_t m = 0; m < fitted.size(); ++m) {
        const double y = static_cast<int>(m) == s.true_twin ? 1.0 : 0.0;
        gap += std::abs(fitted[m] - truth[m]);
        brier_fit += (fitted[m] - y) * (fitted[m] - y);
        brier_model += (truth[m] - y) * (truth[m] - y);
      }
    }
    // Up to the solver's stopping tolerance (a relative cost change of 1e-6 per step, not an optimum to
    // that precision): 1e-4 of the score, far below any difference a calibration shows.
    RC_ASSERT(brier_fit <= brier_model * (1 + 1e-4));
    RC_ASSERT(gap / static_cast<double>(samples.size() * static_cast<std::size_t>(n)) < 0.02);
    RC_ASSERT(std::isfinite(fit.temperature_std));
    RC_ASSERT(fit.temperature_std > 0.0);
    // The fitted mapping is at least as well calibrated on its data as the raw reading.
    RC_ASSERT(fit.after.brier <= fit.before.brier + 1e-9);
    RC_ASSERT(fit.after.ece < 0.04);
  });
  CHECK(ok);
}

TEST_CASE("fit_confidence_calibration: over-confident evidence gets T > 1 and a held-out ECE that drops",
          "[calibration][confidence]") {
  const auto train = samples_from_model(2, 2.5, 0.01, 4000, 7);
  const auto test = samples_from_model(2, 2.5, 0.01, 4000, 8);
  const ConfidenceFit fit = fit_confidence_calibration(train);
  CHECK(fit.params.temperature > 1.8);
  CHECK(fit.params.temperature < 3.2);
  const CalibrationScores before = score_confidences(test, std::nullopt);
  const CalibrationScores after = score_confidences(test, fit.params);
  CHECK(before.ece > 0.1);
  CHECK(after.ece < 0.03);
  CHECK(after.brier < before.brier);
  CHECK(after.log_loss < before.log_loss);
  CHECK_THAT(fit.summary, Contains("Ceres"));
  // Same data, same result.
  CHECK(fit_confidence_calibration(train).params.temperature == fit.params.temperature);
}

TEST_CASE("fit_confidence_calibration refuses data it cannot calibrate from", "[calibration][confidence]") {
  auto samples = samples_from_model(2, 1.0, 0.01, 200, 3);
  SECTION("too few samples") {
    samples.resize(12);
    CHECK_THROWS_AS(fit_confidence_calibration(samples), CalibrationError);
    CHECK_THROWS_WITH(fit_confidence_calibration(samples), Contains("12 samples") && Contains("at least 100"));
  }
  SECTION("no ground truth") {
    samples[5].true_twin = -1;
    samples[9].true_twin = 2;
    CHECK_THROWS_AS(fit_confidence_calibration(samples), InvalidArgument);
    CHECK_THROWS_WITH(fit_confidence_calibration(samples),
                      Contains("2 of 200 samples have no ground truth") && Contains("sample 5"));
  }
  SECTION("all samples from one twin") {
    for (auto& s : samples) s.true_twin = 1;
    CHECK_THROWS_AS(fit_confidence_calibration(samples), CalibrationError);
    CHECK_THROWS_WITH(fit_confidence_calibration(samples), Contains("all 200 samples have twin 1"));
  }
  SECTION("non-finite scores") {
    samples[17].confidence[1] = std::nan("");
    CHECK_THROWS_AS(fit_confidence_calibration(samples), InvalidArgument);
    CHECK_THROWS_WITH(fit_confidence_calibration(samples), Contains("1 of 200") && Contains("sample 17, twin 1"));
  }
  SECTION("another number of twins") {
    samples[3].confidence.push_back(0.0);
    CHECK_THROWS_WITH(fit_confidence_calibration(samples), Contains("sample 3 with 3"));
  }
  SECTION("a map without symmetry") {
    for (auto& s : samples) s = {{1.0}, 0};
    CHECK_THROWS_WITH(fit_confidence_calibration(samples), Contains("at least 2 twins"));
  }
}

TEST_CASE("ReorientationController with confidence_calibration thresholds the calibrated probability",
          "[calibration][confidence][controller]") {
  ReorientationControllerParams<double> params;
  params.flip_threshold = 0.9;
  params.min_cycles = 1;
  ReorientationInput<double> in;
  in.evidence = SymmetryEvidence<double>(2);
  in.evidence.confidence = {0.04, 0.96};
  in.evidence.available = true;
  ReorientationControllerd raw(2, params);
  CHECK(raw.step(in).command == ReorientationCommand::flip);
  // T = 3 reads 0.96 as ≈ 0.72: below the threshold, no flip.
  params.confidence_calibration = ConfidenceCalibrationParams<double>{3.0, 0.01};
  ReorientationControllerd calibrated(2, params);
  CHECK(calibrated.step(in).command == ReorientationCommand::none);
  // T < 1 sharpens: 0.8 (below 0.9 raw) is read as ≈ 0.94 with T = 0.5.
  params.confidence_calibration = ConfidenceCalibrationParams<double>{0.5, 0.01};
  in.evidence.confidence = {0.2, 0.8};
  ReorientationControllerd sharp(2, params);
  CHECK(sharp.step(in).command == ReorientationCommand::flip);
  params.confidence_calibration->temperature = -1;
  CHECK_THROWS_WITH(ReorientationControllerd(2, params), Contains("temperature"));
}
