// `reorient calibrate confidences --train STREAM... --test STREAM... [--json] [--out confidence.yaml]
// [--plot reliability.png]`: the temperature and floor that make the fused evidence's confidences
// probabilities of being at each twin, fitted on the training streams' trial frames and scored on the
// test streams' (calibration::fit_confidence_calibration; docs/calibration.md, "Confidences that are
// probabilities"). Each component's own evidence is fitted and scored too, as a diagnosis of which
// feature is over- or under-confident; the robot applies the fused evidence's mapping.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "reorient/calibration/confidence_calibration.hpp"
#include "reorient/config/robot_config.hpp"
#include "reorient/error.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"
#include "reorient/plots/output.hpp"
#include "reorient/plots/reliability.hpp"
#include "reorient/trials/replay.hpp"
#include "reorient/trials/stream.hpp"

namespace reorient::cli {

namespace {

struct CalibrateConfidencesOptions {
  std::vector<std::string> train, test;
  std::string out, plot;
  bool json{false};
};

/// The fused evidence as the controller saw it, then each evidence it was fused from.
constexpr const char* kFused = "fused";
constexpr const char* kView = "view_confidences";
constexpr const char* kBall = "team_ball";

using Samples = std::map<std::string, std::vector<calibration::ConfidenceSample>>;

void add(Samples& samples, const std::string& feature, const std::vector<double>& confidence, int true_twin) {
  samples[feature].push_back({confidence, true_twin});
}

/// The teammates' ball's own evidence, recovered from the recorded fused evidence F and the
/// room-awareness' evidence fused alone R: combine() multiplies the ball's (b_m + floor) into R, so
/// b_m + floor = K·F_m / R_m with K such that Σ b_m = 1 (the ball's evidence is normalised, so it has no
/// unassigned share). Empty when F and R agree (no ball in the stream, or a neutral one: nothing to learn).
std::vector<double> ball_evidence(const std::vector<double>& fused, const SymmetryEvidence<double>& room,
                                  double floor) {
  const std::size_t n = fused.size();
  std::vector<double> ratio(n);
  double total = 0, lo = 1e300, hi = 0;
  for (std::size_t m = 0; m < n; ++m) {
    ratio[m] = room.available ? fused[m] / room.confidence[m] : fused[m];
    total += ratio[m];
    lo = std::min(lo, ratio[m]);
    hi = std::max(hi, ratio[m]);
  }
  if (!(total > 0) || hi - lo <= 1e-9 * hi) return {};
  const double k = (1.0 + static_cast<double>(n) * floor) / total;
  std::vector<double> b(n);
  for (std::size_t m = 0; m < n; ++m) b[m] = std::clamp(k * ratio[m] - floor, 0.0, 1.0);
  return b;
}

/// The samples of one stream: its trial-phase frames in which the robot was up and in play and the
/// evidence in question was available. Training frames are left out: there the pose is given, the
/// controller does not run and the estimate is always on the true twin, which would teach the mapping
/// the training's base rate rather than the evidence's reliability. The view confidences (and each
/// component's own evidence) come from rerunning the room-awareness on the stream as `reorient replay`
/// does (trials::rerun_room_awareness); the fused evidence is the recorded one.
void collect(const std::string& path, Samples& samples) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("calibrate confidences: cannot open '" + path + "'");
  const trials::Stream stream = trials::read_stream(in, path);
  const auto recorded = [](std::size_t, const trials::StreamSegment& seg) { return seg.params; };
  const auto on_frame = [&](std::size_t si, const trials::StreamFrame& f, const RoomAwarenessd& feature) {
    if (f.phase != trials::TrialPhase::trial || f.fallen || f.penalised) return;
    // c_m is about g_m·P̂: the true twin is the m whose g_m·P̂ is nearest the truth.
    const int truth = stream.group.closest_element(f.estimate, f.truth);
    const auto& evidences = feature.evidences();
    if (f.evidence_available) add(samples, kFused, f.confidence, truth);
    if (evidences[0].available) add(samples, kView, evidences[0].confidence, truth);
    for (std::size_t k = 1; k < evidences.size(); ++k)
      if (evidences[k].available)
        add(samples, "room_awareness_component_" + std::to_string(k), evidences[k].confidence, truth);
    if (f.evidence_available) {
      const SymmetryEvidence<double> room = combine(evidences, stream.segments[si].combine);
      const std::vector<double> ball = ball_evidence(f.confidence, room, stream.segments[si].combine.floor);
      if (!ball.empty()) add(samples, kBall, ball, truth);
    }
  };
  trials::rerun_room_awareness(stream, "calibrate confidences: " + path, recorded, nullptr, on_frame);
}

Samples collect_all(const std::vector<std::string>& paths) {
  Samples samples;
  for (const auto& p : paths) collect(p, samples);
  return samples;
}

struct FeatureResult {
  std::size_t train_frames{0}, test_frames{0};
  std::optional<calibration::ConfidenceFit> fit;
  calibration::CalibrationScores before, after;  ///< on the test frames
  std::string error;                             ///< why the fit was refused, when it was
};

FeatureResult calibrate_feature(const std::vector<calibration::ConfidenceSample>& train,
                                const std::vector<calibration::ConfidenceSample>& test) {
  FeatureResult r;
  r.train_frames = train.size();
  r.test_frames = test.size();
  try {
    r.fit = calibration::fit_confidence_calibration(train);
  } catch (const calibration::CalibrationError& e) {
    r.error = e.what();
    return r;
  }
  r.before = calibration::score_confidences(test, std::nullopt);
  r.after = calibration::score_confidences(test, r.fit->params);
  return r;
}

/// The `controller.confidence_calibration` section of a robot configuration; checked by reading it back.
void write_calibration_yaml(const std::string& path, const calibration::ConfidenceFit& fit,
                            const FeatureResult& fused, const CalibrateConfidencesOptions& opt) {
  std::ostringstream text;
  text << "# The fused evidence's confidences as probabilities (reorient calibrate confidences;\n"
       << "# docs/calibration.md): " << fused.train_frames << " training frames, " << fused.test_frames
       << " test frames, ECE " << std::setprecision(3) << fused.before.ece << " -> " << fused.after.ece << ", Brier "
       << fused.before.brier << " -> " << fused.after.brier << "; std: temperature " << fit.temperature_std
       << ", floor " << fit.floor_std << ".\n# train:";
  for (const auto& s : opt.train) text << " " << s;
  text << "\n# test:";
  for (const auto& s : opt.test) text << " " << s;
  text << "\ncontroller:\n  confidence_calibration:\n" << section_to_yaml(fit.params, 4);
  const RobotConfig back = parse_robot_config(text.str(), path);
  if (!back.controller.confidence_calibration ||
      back.controller.confidence_calibration->temperature != fit.params.temperature ||
      back.controller.confidence_calibration->floor != fit.params.floor)
    throw InputError("calibrate confidences: the section written to '" + path + "' does not read back");
  std::ofstream f(path);
  if (!f) throw InputError("calibrate confidences: cannot write '" + path + "'");
  f << text.str();
  if (!f) throw InputError("calibrate confidences: writing '" + path + "' failed");
}

plots::ReliabilityCurve curve(const std::string& label, const calibration::CalibrationScores& s) {
  plots::ReliabilityCurve c;
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%s: ECE %.3f, Brier %.3f", label.c_str(), s.ece, s.brier);
  c.label = buf;
  for (const auto& b : s.bins) {
    c.predicted.push_back(b.mean_predicted);
    c.frequency.push_back(b.frequency);
    c.count.push_back(b.count);
  }
  return c;
}

nlohmann::json scores_json(const calibration::CalibrationScores& s) {
  nlohmann::json bins = nlohmann::json::array();
  for (const auto& b : s.bins)
    bins.push_back({{"lower", b.lower}, {"upper", b.upper}, {"count", b.count}, {"mean_predicted", b.mean_predicted},
                    {"frequency", b.frequency}});
  return {{"ece", s.ece}, {"brier", s.brier}, {"log_loss", s.log_loss}, {"bins", bins}};
}

nlohmann::json feature_json(const FeatureResult& r) {
  nlohmann::json j{{"train_frames", r.train_frames}, {"test_frames", r.test_frames}};
  if (!r.fit) {
    j["error"] = r.error;
    return j;
  }
  j["temperature"] = r.fit->params.temperature;
  j["floor"] = r.fit->params.floor;
  // NaN (no covariance) is not JSON: null then.
  j["temperature_std"] = std::isfinite(r.fit->temperature_std) ? nlohmann::json(r.fit->temperature_std) : nullptr;
  j["floor_std"] = std::isfinite(r.fit->floor_std) ? nlohmann::json(r.fit->floor_std) : nullptr;
  j["ece_before"] = r.before.ece;
  j["ece_after"] = r.after.ece;
  j["brier_before"] = r.before.brier;
  j["brier_after"] = r.after.brier;
  j["log_loss_before"] = r.before.log_loss;
  j["log_loss_after"] = r.after.log_loss;
  j["train_ece_before"] = r.fit->before.ece;
  j["train_ece_after"] = r.fit->after.ece;
  j["summary"] = r.fit->summary;
  return j;
}

}  // namespace

std::function<int()> add_calibrate_confidences_command(CLI::App& calibrate) {
  auto opt = std::make_shared<CalibrateConfidencesOptions>();
  CLI::App* cmd = calibrate.add_subcommand(
      "confidences", "Fit the mapping that turns the fused evidence's confidences into probabilities of being at "
                     "each twin on --train streams, and score it on --test streams (docs/calibration.md)");
  cmd->add_option("--train", opt->train, "Recorded streams to fit on (stream.bin of `reorient simulate`)")
      ->required()
      ->expected(1, -1);
  cmd->add_option("--test", opt->test,
                  "Recorded streams to score on: other rooms and seeds than the training streams'")
      ->required()
      ->expected(1, -1);
  cmd->add_option("--out", opt->out,
                  "Write the `controller.confidence_calibration` section of a robot configuration here");
  cmd->add_option("--plot", opt->plot, "Write the reliability diagram of the fused evidence (PNG) here");
  cmd->add_flag("--json", opt->json, "Print one JSON object instead of the human-readable report");
  return [opt]() {
    const Samples train = collect_all(opt->train), test = collect_all(opt->test);
    std::map<std::string, FeatureResult> results;
    std::vector<std::string> names;
    for (const auto& [name, s] : train) names.push_back(name);
    for (const auto& [name, s] : test)
      if (!train.count(name)) names.push_back(name);
    static const std::vector<calibration::ConfidenceSample> kNone;
    for (const auto& name : names) {
      const auto tr = train.find(name), te = test.find(name);
      results[name] = calibrate_feature(tr == train.end() ? kNone : tr->second, te == test.end() ? kNone : te->second);
    }
    const auto fused = results.find(kFused);
    if (fused == results.end() || !fused->second.fit) {
      std::cerr << "reorient: calibrate confidences: the fused evidence: "
                << (fused == results.end()
                        ? std::string("no trial-phase frame with evidence in the training streams (0 frames)")
                        : fused->second.error)
                << "\n";
      return static_cast<int>(kFailure);
    }
    const FeatureResult& f = fused->second;
    if (f.test_frames == 0) {
      std::cerr << "reorient: calibrate confidences: the test streams have no trial-phase frame with evidence (0 "
                   "frames)\n";
      return static_cast<int>(kFailure);
    }
    if (!opt->out.empty()) write_calibration_yaml(opt->out, *f.fit, f, *opt);
    if (!opt->plot.empty())
      plots::write_png(opt->plot, plots::plot_reliability({curve("before", f.before), curve("after", f.after)},
                                                          calibration::kEceBins,
                                                          "fused evidence on the test streams (every twin)"));
    if (opt->json) {
      nlohmann::json j = feature_json(f);
      j.erase("summary");
      j["summary"] = f.fit->summary;
      j["test_scores_before"] = scores_json(f.before);
      j["test_scores_after"] = scores_json(f.after);
      nlohmann::json features = nlohmann::json::object();
      for (const auto& [name, r] : results) features[name] = feature_json(r);
      j["features"] = features;
      j["train"] = opt->train;
      j["test"] = opt->test;
      std::cout << j.dump() << "\n";
      return static_cast<int>(kOk);
    }
    std::cout << std::fixed << std::setprecision(3);
    for (const auto& [name, r] : results) {
      std::cout << name << ": " << r.train_frames << " training frames, " << r.test_frames << " test frames";
      if (!r.fit) {
        std::cout << "; not fitted: " << r.error << "\n";
        continue;
      }
      std::cout << "; T = " << r.fit->params.temperature << " ± " << r.fit->temperature_std << ", floor "
                << std::setprecision(4) << r.fit->params.floor << std::setprecision(3) << "\n  test ECE "
                << r.before.ece << " -> " << r.after.ece << ", Brier " << r.before.brier << " -> " << r.after.brier
                << "\n";
    }
    if (!opt->out.empty()) std::cout << "controller.confidence_calibration written to " << opt->out << "\n";
    if (!opt->plot.empty()) std::cout << "reliability diagram written to " << opt->plot << "\n";
    return static_cast<int>(kOk);
  };
}

}  // namespace reorient::cli
