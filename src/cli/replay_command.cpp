// `reorient replay STREAM [--config FILE] [--set KEY=VALUE]... [--json] [--csv OUT.csv]
// [--measurement recorded|ideal|none] [--init true-view] [--particles N]`: reruns the room-awareness offline on a stream
// recorded by `reorient simulate` and reports whether the recorded confidences are reproduced bit for
// bit and the view-direction errors e_mθ (thesis §4.2, eq. 4.1–4.4). See docs/trials.md.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "reorient/config/robot_config.hpp"
#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/trials/replay.hpp"
#include "reorient/trials/stream.hpp"

namespace reorient::cli {

namespace {

struct ReplayOptions {
  std::string stream;
  std::string config;
  std::string csv;
  std::string measurement{"recorded"};
  std::string init{"recorded"};
  int particles{0};
  std::vector<std::string> set;
  bool json{false};
};

trials::ReplayMode mode_of(const ReplayOptions& o) {
  trials::ReplayMode m;
  if (o.measurement == "ideal") m.measurement = trials::Measurement::ideal;
  else if (o.measurement == "none") m.measurement = trials::Measurement::none;
  else if (o.measurement != "recorded")
    throw InvalidArgument("replay: --measurement must be recorded, ideal or none, got '" + o.measurement + "'");
  if (o.init == "true-view") m.init_true_view = true;
  else if (o.init != "recorded") throw InvalidArgument("replay: --init must be recorded or true-view, got '" + o.init + "'");
  if (o.particles < 0) throw InvalidArgument("replay: --particles must be >= 1, got " + std::to_string(o.particles));
  if (o.particles > 0) m.particles = o.particles;
  return m;
}

constexpr double kDeg = 180.0 / pi_v<double>;

nlohmann::json stats_json(const trials::ErrorStats& s, double scale) {
  return {{"count", s.count},        {"mean", s.mean * scale},     {"rms", s.rms * scale},
          {"max", s.max * scale},    {"median", s.median * scale}, {"p90", s.p90 * scale}};
}

const char* phase_name(trials::TrialPhase p) { return p == trials::TrialPhase::trial ? "trial" : "training"; }

void print_stats(std::ostream& out, const char* label, const trials::ErrorStats& s) {
  out << label;
  if (s.count == 0) {
    out << "no frame with a defined error\n";
    return;
  }
  out << std::fixed << std::setprecision(2) << "mean " << s.mean * kDeg << "°, RMS " << s.rms * kDeg << "°, median "
      << s.median * kDeg << "°, p90 " << s.p90 * kDeg << "°, max " << s.max * kDeg << "° over " << s.count
      << " frames\n";
}

/// One line per replayed frame, so that each of the thesis' filter figures (§4.2) is a plot of a replay:
/// the view-direction error e_mθ (eq. 4.2, degrees), the error along the wall e_m (eq. 4.3, m), the
/// angular variance (eq. 4.4, deg²), the fused confidence per twin, the perceived tiles, and the
/// localization's recorded estimate against the truth (m, degrees). Undefined errors are empty fields.
void write_csv(const std::string& path, const trials::ReplayResult& r) {
  std::ofstream out(path);
  if (!out) throw InputError("replay: cannot write '" + path + "'");
  const std::size_t twins = r.frames.empty() ? 0 : r.frames.front().confidence.size();
  out << "frame,time_s,phase,view_error_deg,wall_error_m,angular_variance_deg2,evidence";
  for (std::size_t m = 0; m < twins; ++m) out << ",confidence_" << m;
  out << ",perceived_tiles,position_error_m,heading_error_deg\n";
  out << std::setprecision(10);
  for (const trials::ReplayFrame& f : r.frames) {
    out << f.frame << "," << f.time << "," << phase_name(f.phase) << ",";
    if (f.view_error) out << *f.view_error * kDeg;
    out << ",";
    if (f.wall_error) out << *f.wall_error;
    out << "," << f.angular_variance * kDeg * kDeg << "," << (f.evidence_available ? 1 : 0);
    for (std::size_t m = 0; m < twins; ++m) out << "," << (m < f.confidence.size() ? f.confidence[m] : 0.0);
    out << "," << f.perceived_tiles << "," << f.position_error << "," << f.heading_error * kDeg << "\n";
  }
  if (!out) throw InputError("replay: writing '" + path + "' failed");
}

/// The room_awareness section of a robot configuration file, the parameters to replay with.
/// --config's room_awareness section (else none: each segment's recorded parameters).
std::optional<RoomAwarenessParams<double>> override_of(const ReplayOptions& o) {
  if (o.config.empty()) return std::nullopt;
  return load_robot_config(o.config).room_awareness;
}

/// Each --set applied to a segment's parameters (docs/configuration.md keys of the room_awareness section).
std::function<RoomAwarenessParams<double>(const RoomAwarenessParams<double>&)> settings_of(const ReplayOptions& o) {
  if (o.set.empty()) return {};
  for (const std::string& kv : o.set)
    if (kv.rfind("room_awareness.", 0) != 0)
      throw InvalidArgument("replay: --set '" + kv + "': a replay changes the room_awareness section only");
  const std::vector<std::string> set = o.set;
  RobotConfig probe;
  with_settings(probe, set, "--set");  // a bad setting is refused before the stream is read
  return [set](const RoomAwarenessParams<double>& p) {
    RobotConfig config;
    config.room_awareness = p;
    return with_settings(config, set, "--set").room_awareness;
  };
}

}  // namespace

std::function<int()> add_replay_command(CLI::App& app) {
  auto opt = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "Rerun the room-awareness offline on STREAM (the stream.bin of `reorient simulate`) and report "
                "whether the recorded confidences are reproduced bit for bit and the view-direction errors "
                "e_mθ in degrees (thesis §4.2; docs/trials.md)");
  cmd->add_option("STREAM", opt->stream, "Recorded stream file (stream.bin)")->required();
  cmd->add_option("--config", opt->config,
                  "Robot configuration YAML (docs/configuration.md) whose room_awareness section replaces the "
                  "recorded parameters; its cylinder must be the recorded one, each segment keeps its recorded "
                  "seed and background model");
  cmd->add_flag("--json", opt->json, "Print one JSON object instead of the human-readable report");
  cmd->add_option("--csv", opt->csv,
                  "Also write one line per frame to this CSV file: frame, time, phase, e_mθ (deg), e_m (m), "
                  "angular variance (deg²), evidence, the confidence per twin, the perceived tiles, the "
                  "localization's position (m) and heading (deg) error");
  cmd->add_option("--measurement", opt->measurement,
                  "recorded (the images' histograms), ideal (the view filter alone, measured by the artificial "
                  "ideal measurement from the true camera, thesis eq. 3.24, 4.5-4.7) or none (the view filter's "
                  "motion alone, thesis Fig. 4.7)")
      ->capture_default_str();
  cmd->add_option("--init", opt->init,
                  "recorded (the parameters' initialisation) or true-view: every segment's view particles start on "
                  "the true view point of its first frame (thesis Fig. 4.7)")
      ->capture_default_str();
  cmd->add_option("--particles", opt->particles, "View particles instead of the parameters' count (>= 1)");
  cmd->add_option("--set", opt->set,
                  "KEY=VALUE: a key of the room_awareness section (dotted, docs/configuration.md; e.g. "
                  "room_awareness.filter.motion.alpha=0.24) set on each segment's parameters (--config's, or the "
                  "recorded ones); the cylinder stays the recorded one; repeatable");
  return [opt]() {
    trials::ReplayMode mode = mode_of(*opt);
    mode.adjust = settings_of(*opt);
    const std::optional<RoomAwarenessParams<double>> override = override_of(*opt);
    std::ifstream in(opt->stream, std::ios::binary);
    if (!in) throw InputError("replay: cannot open '" + opt->stream + "'");
    const trials::Stream stream = trials::read_stream(in, opt->stream);
    const trials::ReplayResult r = trials::replay(stream, override, trials::SeedPolicy::recorded, mode);
    if (!opt->csv.empty()) write_csv(opt->csv, r);
    const double fps = r.seconds > 0 ? static_cast<double>(r.frames.size()) / r.seconds : 0.0;
    std::size_t training = 0;
    for (const auto& f : r.frames) training += f.phase == trials::TrialPhase::training ? 1 : 0;

    if (opt->json) {
      nlohmann::json segments = nlohmann::json::array();
      for (const auto& s : r.segments)
        segments.push_back({{"phase", phase_name(s.phase)},
                            {"frames", s.frames},
                            {"seed", s.params.seed},
                            {"particles", s.params.filter.particles},
                            {"differing_frames", s.differing_frames},
                            {"view_error_deg", stats_json(s.view_error, kDeg)},
                            {"wall_error_m", stats_json(s.wall_error, 1.0)},
                            {"converged_s", s.converged_s ? nlohmann::json(*s.converged_s) : nlohmann::json(nullptr)}});
      const nlohmann::json j = {{"stream", opt->stream},
                                {"config", opt->config.empty() ? nlohmann::json(nullptr) : nlohmann::json(opt->config)},
                                {"set", opt->set},
                                {"measurement", opt->measurement},
                                {"init", opt->init},
                                {"frames", r.frames.size()},
                                {"training_frames", training},
                                {"trial_frames", r.frames.size() - training},
                                {"segments", segments},
                                {"bit_identical", r.bit_identical},
                                {"differing_frames", r.differing_frames},
                                {"view_error_deg", stats_json(r.view_error, kDeg)},
                                {"trial_view_error_deg", stats_json(r.trial_view_error, kDeg)},
                                {"wall_error_m", stats_json(r.wall_error, 1.0)},
                                {"angular_variance_deg2", stats_json(r.angular_variance, kDeg * kDeg)},
                                {"training_localization",
                                 {{"position_error_m", stats_json(r.training_position_error, 1.0)},
                                  {"heading_error_deg", stats_json(r.training_heading_error, kDeg)},
                                  {"frames_off", r.training_frames_off}}},
                                {"notes", r.notes},
                                {"seconds", r.seconds},
                                {"frames_per_second", fps}};
      std::cout << j.dump() << "\n";
      return static_cast<int>(kOk);
    }
    std::cout << "stream " << opt->stream << ": " << r.frames.size() << " frames (" << training << " training, "
              << r.frames.size() - training << " trial) in " << r.segments.size()
              << (r.segments.size() == 1 ? " segment" : " segments") << "\n";
    if (!opt->config.empty()) std::cout << "parameters from " << opt->config << "\n";
    for (const auto& n : r.notes) std::cout << "note: " << n << "\n";
    std::cout << "bit-identical: " << (r.bit_identical ? "yes" : "no") << " (" << r.differing_frames << " of "
              << r.frames.size() << " frames differ from the recorded confidences)\n";
    print_stats(std::cout, "e_mθ trial phase: ", r.trial_view_error);
    print_stats(std::cout, "e_mθ all frames:  ", r.view_error);
    std::cout << std::fixed << std::setprecision(3) << "training localization: position RMS "
              << r.training_position_error.rms << " m, heading RMS " << r.training_heading_error.rms * kDeg << " deg, "
              << r.training_frames_off << " of " << r.training_position_error.count << " frames off by > "
              << trials::kPoseOffDistance << " m or " << trials::kPoseOffHeading * kDeg << " deg\n";
    std::cout << std::fixed << std::setprecision(0) << "replayed at " << fps << " frames/s\n";
    return static_cast<int>(kOk);
  };
}

}  // namespace reorient::cli
