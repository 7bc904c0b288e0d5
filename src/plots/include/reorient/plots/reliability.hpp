#pragma once
/// @file
/// The reliability diagram of a probability calibration: per bin of predicted probability, the mean
/// prediction against the observed frequency of the outcome, one curve per mapping (e.g. before and after
/// calibration), with the diagonal a calibrated predictor lies on (docs/calibration.md, "Confidences that
/// are probabilities"). Plain data in, so the plots wing needs nothing of the calibration's.

#include <cstddef>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace reorient::plots {

/// One curve: per bin, the mean predicted probability, the observed frequency and the bin's count
/// (bins with count 0 are not drawn).
struct ReliabilityCurve {
  std::string label;  ///< legend text, e.g. "before: ECE 0.081"
  std::vector<double> predicted;
  std::vector<double> frequency;
  std::vector<std::size_t> count;
};

/// The diagram (BGR, 8 bit) of `curves` over `bins` equal-width bins on [0, 1]; under the axes a
/// histogram of the first curve's counts. InvalidArgument for no curves, mismatched lengths or bins < 1.
cv::Mat plot_reliability(const std::vector<ReliabilityCurve>& curves, int bins, const std::string& title);

}  // namespace reorient::plots
