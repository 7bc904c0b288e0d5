// `reorient simulate --scenario NAME --out DIR [--seed S] [--room-seed R] [--frames-at T1,T2,...]`: one
// closed-loop trial written as PNG plots, a per-frame CSV and the recorded stream of the room-awareness'
// inputs that `reorient replay` reruns offline (docs/trials.md).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "reorient/error.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/trials/plots.hpp"
#include "reorient/trials/scenario.hpp"
#include "reorient/trials/stream.hpp"
#include "reorient/trials/trial.hpp"

namespace reorient::cli {

namespace {

struct SimulateOptions {
  std::string scenario;
  std::string out;
  std::uint64_t seed{1};
  std::uint32_t room_seed{1};
  std::string frames_at;
};

/// "T1,T2,..." → times [s]; InvalidArgument naming the bad element.
std::vector<double> parse_times(const std::string& list) {
  std::vector<double> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || !std::isfinite(v))
      throw InvalidArgument("simulate: --frames-at element '" + item + "' of '" + list +
                            "' is not a number of seconds");
    out.push_back(v);
  }
  if (out.empty() || (!list.empty() && list.back() == ','))
    throw InvalidArgument("simulate: --frames-at '" + list + "' must be a comma-separated list of seconds");
  return out;
}

/// A file-name-safe label of a time, e.g. "t+1.3s", "t-1.0s".
std::string time_label(double t) {
  std::ostringstream o;
  o << "t" << std::showpos << std::fixed << std::setprecision(1) << t << "s";
  return o.str();
}

/// Creates DIR if missing and checks that a file can be written there.
void prepare_out_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw InvalidArgument("simulate: --out DIR is required");
  std::error_code ec;
  if (!fs::exists(dir, ec)) fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec))
    throw InputError("simulate: cannot create output directory '" + dir + "'" + (ec ? ": " + ec.message() : ""));
  const fs::path probe = fs::path(dir) / ".reorient_write_test";
  {
    std::ofstream f(probe);
    if (!f) throw InputError("simulate: output directory '" + dir + "' is not writable");
  }
  fs::remove(probe, ec);
}

}  // namespace

std::function<int()> add_simulate_command(CLI::App& app) {
  auto opt = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Run ONE closed-loop reorientation trial and write PNG plots (confidence history, field with MCL "
                  "particles, cylinder with view particles, camera image with tiles), history.csv and stream.bin, "
                  "the recorded room-awareness inputs of every frame (perceived histograms, camera motion, "
                  "estimate, training flag, true camera, recorded confidences) that `reorient replay` reruns "
                  "offline (docs/trials.md)");
  cmd->add_option("--scenario", opt->scenario, "Built-in scenario name (see `reorient trials --list`) or a scenario YAML file")->required();
  cmd->add_option("--out", opt->out, "Output directory DIR; created if missing")->required();
  cmd->add_option("--seed", opt->seed, "Trial seed S (the same seed gives the same trial as `trials --seed S`'s "
                                       "first trial)")
      ->capture_default_str();
  cmd->add_option("--room-seed", opt->room_seed, "Seed of the procedurally generated room around the field")
      ->capture_default_str();
  cmd->add_option("--frames-at", opt->frames_at,
                  "Comma-separated times T1,T2,... [s from the start of the trial phase; negative: training] "
                  "at which the field, cylinder and camera plots are drawn. Default: 0, and 1 s before and 2 s "
                  "after the first command");
  return [opt]() {
    const trials::Scenario scenario = trials::resolve_scenario(opt->scenario);
    std::optional<std::vector<double>> times;
    if (!opt->frames_at.empty()) {
      times = parse_times(opt->frames_at);
      for (double t : *times)
        if (t < -scenario.training_s || t > scenario.timeout_s)
          throw InvalidArgument("simulate: --frames-at time " + std::to_string(t) + " is outside [" +
                                std::to_string(-scenario.training_s) + ", " + std::to_string(scenario.timeout_s) +
                                "] s of scenario '" + scenario.name + "'");
    }
    prepare_out_dir(opt->out);
    const trials::TrialWorld world = trials::make_world(scenario, opt->room_seed);
    if (!times) {
      // The default frames depend on when the first command comes: a first, silent run finds it (a trial
      // depends on its seeds only, so the recorded run repeats it exactly).
      std::cerr << "simulate: locating the first command ...\n";
      const trials::TrialResult dry = trials::run_trial(scenario, world, opt->seed);
      times = std::vector<double>{0.0};
      if (dry.time_to_command_s) {
        const double dt = 1.0 / scenario.frame_rate;
        times->push_back(std::max(0.0, *dry.time_to_command_s - 1.0));
        // 2 s after, but not past the last frame of the trial.
        times->push_back(std::min(*dry.time_to_command_s + 2.0, (dry.frames - 1) * dt));
      }
    }

    namespace fs = std::filesystem;
    const fs::path dir(opt->out);
    // The stream is written as the frames arrive: a 200 s trial's histograms need not be held in memory.
    const std::string stream_path = (dir / "stream.bin").string();
    std::ofstream stream_file(stream_path, std::ios::binary | std::ios::trunc);
    if (!stream_file) throw InputError("simulate: cannot write '" + stream_path + "'");
    // run_trial fuses with the scenario's robot configuration's combine params, else the defaults.
    trials::StreamWriter stream(stream_file, scenario.robot ? scenario.robot->combine : CombineParams<double>{});

    std::vector<trials::FrameRecord> history, snapshots;
    trials::TrialObserver obs;
    obs.image_times = *times;
    const long total = std::lround((scenario.training_s + scenario.timeout_s) * scenario.frame_rate);
    obs.on_frame = [&](const trials::FrameRecord& r) {
      stream.record(r);
      if (!r.image.empty()) snapshots.push_back(r);
      // The history keeps the light fields only: thousands of frames of particles are not needed.
      trials::FrameRecord light;
      light.frame = r.frame;
      light.phase = r.phase;
      light.time = r.time;
      light.head_yaw = r.head_yaw;
      light.truth = r.truth;
      light.estimate = r.estimate;
      light.confidence = r.confidence;
      light.evidence_available = r.evidence_available;
      light.decision = r.decision;
      history.push_back(std::move(light));
      if (r.frame % 100 == 0)
        std::cerr << "\rsimulate: frame " << r.frame << " (t = " << std::fixed << std::setprecision(1) << r.time
                  << " s, at most " << total << " frames)" << std::flush;
    };
    const trials::TrialResult res = trials::run_trial(scenario, world, opt->seed, obs);
    std::cerr << "\rsimulate: " << history.size() << " frames run" << std::string(30, ' ') << "\n";
    stream.finish();
    stream_file.close();
    if (!stream_file) throw InputError("simulate: writing '" + stream_path + "' failed");

    std::vector<std::string> written;
    const auto png = [&](const std::string& name, const cv::Mat& img) {
      const std::string path = (dir / name).string();
      trials::write_png(path, img);
      written.push_back(path);
    };
    const std::string title = "Confidence history: " + scenario.name + ", seed " + std::to_string(opt->seed) +
                              ", room seed " + std::to_string(opt->room_seed);
    png("confidence.png", trials::plot_confidence_history(history, title));
    const Cylinder<double> cylinder(world.cylinder);
    for (const auto& r : snapshots) {
      const std::string tag = time_label(r.time);
      png("field_" + tag + ".png", trials::plot_field(world, r));
      png("cylinder_" + tag + ".png", trials::plot_cylinder(cylinder, r));
      png("camera_" + tag + ".png", trials::plot_camera(r));
    }
    for (double t : *times) {
      bool found = false;
      for (const auto& r : snapshots) found = found || std::lround(r.time * scenario.frame_rate) ==
                                                           std::lround(t * scenario.frame_rate);
      if (!found) std::cerr << "simulate: no frame at t = " << t << " s (the trial ended before), skipped\n";
    }
    const std::string csv = (dir / "history.csv").string();
    {
      std::ofstream f(csv);
      if (!f) throw InputError("simulate: cannot write '" + csv + "'");
      trials::write_history_csv(history, f);
      if (!f) throw InputError("simulate: writing '" + csv + "' failed");
    }
    written.push_back(csv);
    written.push_back(stream_path);
    std::cout << "scenario " << scenario.name << ": first command " << trials::to_string(res.first_command);
    if (res.time_to_command_s) std::cout << " at " << *res.time_to_command_s << " s";
    std::cout << ", correct " << (res.correct ? "yes" : "no") << ", final pose error " << res.final_pose_error_m
              << " m\n";
    for (const auto& w : written) std::cout << w << "\n";
    return static_cast<int>(kOk);
  };
}

}  // namespace reorient::cli
