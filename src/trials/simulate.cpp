// One closed-loop trial written into a directory: plots, history.csv and the recorded stream.
#include "reorient/trials/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/plots/output.hpp"
#include "reorient/plots/plots.hpp"
#include "reorient/trials/plots.hpp"
#include "reorient/trials/stream.hpp"
#include "reorient/trials/world.hpp"

namespace reorient::trials {

namespace {

/// A file-name-safe label of a time, e.g. "t+1.3s", "t-1.0s".
std::string time_label(double t) {
  std::ostringstream o;
  o << "t" << std::showpos << std::fixed << std::setprecision(1) << t << "s";
  return o.str();
}

}  // namespace

SimulateResult simulate(const SimulateOptions& opt, std::ostream* progress) {
  const Scenario& scenario = opt.scenario;
  std::optional<std::vector<double>> times = opt.frames_at;
  if (times)
    for (double t : *times)
      if (t < -scenario.training_s || t > scenario.timeout_s)
        throw InvalidArgument("simulate: --frames-at time " + std::to_string(t) + " is outside [" +
                              std::to_string(-scenario.training_s) + ", " + std::to_string(scenario.timeout_s) +
                              "] s of scenario '" + scenario.name + "'");
  if (opt.out.empty()) throw InvalidArgument("simulate: --out DIR is required");
  const Halls halls = Halls::of(scenario, opt.room_seed);  // the images are checked before anything is written
  plots::prepare_output_dir(opt.out, "simulate");
  const TrialWorld world = in_hall(make_world(scenario, opt.room_seed.value_or(1)), scenario, halls, opt.seed);
  if (!times) {
    if (progress) *progress << "simulate: locating the first command ...\n";
    const TrialResult dry = run_trial(scenario, world, opt.seed);
    times = std::vector<double>{0.0};
    if (dry.time_to_command_s) {
      const double dt = 1.0 / scenario.frame_rate;
      times->push_back(std::max(0.0, *dry.time_to_command_s - 1.0));
      // 2 s after, but not past the last frame of the trial.
      times->push_back(std::min(*dry.time_to_command_s + 2.0, (dry.frames - 1) * dt));
    }
  }

  namespace fs = std::filesystem;
  const fs::path dir(opt.out);
  // The stream is written as the frames arrive: a 200 s trial's histograms need not be held in memory.
  const std::string stream_path = (dir / "stream.bin").string();
  std::ofstream stream_file(stream_path, std::ios::binary | std::ios::trunc);
  if (!stream_file) throw InputError("simulate: cannot write '" + stream_path + "'");
  // run_trial fuses with the scenario's robot configuration's combine params, else the defaults.
  StreamWriter stream(stream_file, scenario.robot ? scenario.robot->combine : CombineParams<double>{});

  std::vector<plots::Frame> history;
  std::vector<FrameRecord> snapshots;
  TrialObserver obs;
  obs.image_times = *times;
  // What the calibrations read from the stream (docs/calibration.md): every training frame's line pixels,
  // every third training image.
  obs.record_lines = true;
  obs.view_stride = 3;
  const long total = std::lround((scenario.training_s + scenario.timeout_s) * scenario.frame_rate);
  obs.on_frame = [&](const FrameRecord& r) {
    stream.record(r);
    if (!r.image.empty()) snapshots.push_back(r);
    history.push_back(plots::history_entry(r));
    if (progress && r.frame % 100 == 0)
      *progress << "\rsimulate: frame " << r.frame << " (t = " << std::fixed << std::setprecision(1) << r.time
                << " s, at most " << total << " frames)" << std::flush;
  };
  SimulateResult out;
  out.scenario = scenario.name;
  out.trial = run_trial(scenario, world, opt.seed, obs);
  if (progress) *progress << "\rsimulate: " << history.size() << " frames run" << std::string(30, ' ') << "\n";
  stream.finish();
  stream_file.close();
  if (!stream_file) throw InputError("simulate: writing '" + stream_path + "' failed");

  const std::string confidence = (dir / "confidence.png").string();
  const std::string title = "Confidence history: " + scenario.name + ", seed " + std::to_string(opt.seed) +
                            ", " + world.room;
  plots::write_png(confidence, plots::plot_confidence_history(history, title));
  out.written.push_back(confidence);
  const Cylinder<double> cylinder(world.cylinder);
  for (const auto& r : snapshots) {
    const auto paths = plots::write_frame_plots(dir, time_label(r.time), plot_field(world, r), cylinder, r);
    out.written.insert(out.written.end(), paths.begin(), paths.end());
  }
  for (double t : *times) {
    bool found = false;
    for (const auto& r : snapshots)
      found = found || std::lround(r.time * scenario.frame_rate) == std::lround(t * scenario.frame_rate);
    if (!found && progress)
      *progress << "simulate: no frame at t = " << t << " s (the trial ended before), skipped\n";
  }
  const std::string csv = (dir / "history.csv").string();
  {
    std::ofstream f(csv);
    if (!f) throw InputError("simulate: cannot write '" + csv + "'");
    plots::write_history_csv(history, f);
    if (!f) throw InputError("simulate: writing '" + csv + "' failed");
  }
  out.written.push_back(csv);
  out.written.push_back(stream_path);
  // What a calibration should find: the world's camera offsets from the nominal mount (docs/calibration.md).
  const std::string truth = (dir / "truth.json").string();
  {
    std::ofstream f(truth);
    if (!f) throw InputError("simulate: cannot write '" + truth + "'");
    f << camera_offsets_json(out.trial.camera_offsets) << "\n";
    if (!f) throw InputError("simulate: writing '" + truth + "' failed");
  }
  out.written.push_back(truth);
  return out;
}

std::string camera_offsets_json(const CameraMountOffsets<double>& o) {
  const double deg = 180 / pi_v<double>;
  std::ostringstream f;
  f << std::setprecision(17) << "{\"camera_yaw_deg\": " << o.yaw * deg << ", \"camera_pitch_deg\": " << o.pitch * deg
    << ", \"camera_roll_deg\": " << o.roll * deg << ", \"neck_height_m\": " << o.neck_height << "}";
  return f.str();
}

void write_summary(std::ostream& out, const SimulateResult& r) {
  out << "scenario " << r.scenario << ": first command " << to_string(r.trial.first_command);
  if (r.trial.time_to_command_s) out << " at " << *r.trial.time_to_command_s << " s";
  out << ", correct " << (r.trial.correct ? "yes" : "no") << ", final pose error " << r.trial.final_pose_error_m
      << " m\n";
  for (const auto& w : r.written) out << w << "\n";
}

}  // namespace reorient::trials
