#pragma once
/// @file
/// fit_confidence_calibration(): the temperature T and floor of ConfidenceCalibration
/// (reorient/features/confidence_calibration.hpp) that turn a feature's per-twin confidences into
/// probabilities of being at each twin, fitted with Ceres on samples whose ground truth says which twin
/// was right (docs/calibration.md, "Confidences that are probabilities").
///
/// Loss. Each sample contributes the n residuals p_m − y_m (y_m = 1 for the true twin, else 0), so the
/// solve minimises the Brier score, a proper scoring rule: its expected value is smallest exactly when
/// the predicted probabilities are the true frequencies, so the minimiser within the family is the
/// calibrated one. It is bounded (at most 2 per sample), so frames whose ground truth is momentarily
/// ambiguous (a robot standing at the symmetry centre, the cycle after a flip) cannot dominate the fit
/// as they would the log-likelihood; that boundedness is the robustness, and no further robust loss is
/// applied (one would discount exactly the confident mistakes a calibration has to count). The
/// parameters are solved as log T and log floor (both stay positive); their standard deviations come
/// from ceres::Covariance, scaled by the residual variance. Consecutive frames of a stream are strongly
/// correlated, so these standard deviations are lower bounds.
///
/// Scores. ECE (expected calibration error) is taken over the predicted probability of EVERY twin of
/// every sample (n·N predictions, each with its outcome y_m), in 10 equal-width bins on [0, 1]:
/// ECE = Σ_b (|B_b| / nN)·|mean p in B_b − frequency of y = 1 in B_b|. Every twin, not only the most
/// probable one, because the controller thresholds the twins' probabilities (flip: some c_m, m ≠ 0;
/// purge: c_0). Brier is the mean over samples of Σ_m (p_m − y_m)² (0 … 2).
///
/// Refused: fewer than min_samples samples (CalibrationError), samples without a true twin, with
/// another number of twins than the first, with a non-finite or negative confidence (InvalidArgument
/// naming the sample, the twin and how many samples are affected), samples that all share one true
/// twin (CalibrationError: the temperature cannot be told apart from that twin's base rate), a solve
/// that does not converge (CalibrationError with Ceres' report).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "reorient/calibration/camera_calibration.hpp"
#include "reorient/features/confidence_calibration.hpp"

namespace reorient::calibration {

/// One frame's evidence about the twins of the estimate and which twin the robot really was at.
struct ConfidenceSample {
  std::vector<double> confidence;  ///< c_m, m = 0 … n−1, each finite and ≥ 0 (a feature's raw values)
  int true_twin{-1};               ///< m with g_m·P̂ nearest the true pose; −1: unknown (refused)
};

/// One bin of a reliability diagram.
struct ReliabilityBin {
  double lower{0}, upper{0};     ///< predicted-probability range [lower, upper) (the last bin includes 1)
  std::size_t count{0};          ///< predictions in the bin
  double mean_predicted{0};      ///< their mean predicted probability (0 when empty)
  double frequency{0};           ///< the fraction of them whose twin was the true one (0 when empty)
};

/// How well a mapping's probabilities match the outcomes (file comment: which predictions count).
struct CalibrationScores {
  std::size_t samples{0};
  double ece{0};
  double brier{0};
  double log_loss{0};  ///< mean −log p_true (nats)
  std::vector<ReliabilityBin> bins;  ///< kEceBins bins
};

inline constexpr int kEceBins = 10;

struct ConfidenceFitParams {
  std::size_t min_samples{100};  ///< ≥ 1
  int max_iterations{200};       ///< ≥ 1, Ceres' limit
  /// The starting point (the mapping that changes the evidence least: T = 1, a small floor).
  ConfidenceCalibrationParams<double> initial{1.0, 0.01};

  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const;
};

struct ConfidenceFit {
  ConfidenceCalibrationParams<double> params;  ///< the fitted mapping
  double temperature_std{0};                   ///< from ceres::Covariance; NaN when it is not available
  double floor_std{0};
  CalibrationScores before;  ///< the samples read as they are (probabilities_as_recorded)
  CalibrationScores after;   ///< the samples through the fitted mapping
  int iterations{0};
  std::string summary;       ///< Ceres' one-line report
};

/// The probabilities a sample's raw confidences stand for before calibration: c_m + u with
/// u = max(0, 1 − Σ c)/n, normalised (the reading of combine() and of the controller's thresholds).
std::vector<double> probabilities_as_recorded(const std::vector<double>& confidence);

/// Checks `samples` as the file comment says (InvalidArgument on the first bad one, with the count of
/// bad ones); returns the number of twins n.
int check_confidence_samples(const std::vector<ConfidenceSample>& samples);

/// Scores of `samples` under `mapping`, or as recorded (probabilities_as_recorded) without one.
/// InvalidArgument for bad samples; an empty list scores 0.
CalibrationScores score_confidences(const std::vector<ConfidenceSample>& samples,
                                    const std::optional<ConfidenceCalibrationParams<double>>& mapping);

/// Fits the mapping (file comment). Throws as the file comment says.
ConfidenceFit fit_confidence_calibration(const std::vector<ConfidenceSample>& samples,
                                         const ConfidenceFitParams& params = {});

}  // namespace reorient::calibration
