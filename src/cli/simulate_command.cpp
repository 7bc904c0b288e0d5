// `reorient simulate --scenario NAME --out DIR [--seed S] [--room-seed R] [--frames-at T1,T2,...]`: one
// closed-loop trial written as PNG plots, a per-frame CSV and the recorded stream of the room-awareness'
// inputs that `reorient replay` reruns offline (docs/trials.md); trials::simulate does the work.
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/world_options.hpp"
#include "reorient/error.hpp"
#include "reorient/trials/scenario_file.hpp"
#include "reorient/trials/simulate.hpp"

namespace reorient::cli {

namespace {

struct SimulateFlags {
  std::string scenario;
  std::string out;
  std::uint64_t seed{1};
  WorldOptions world;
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

}  // namespace

std::function<int()> add_simulate_command(CLI::App& app) {
  auto opt = std::make_shared<SimulateFlags>();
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
  opt->world.add_to(*cmd);
  cmd->add_option("--frames-at", opt->frames_at,
                  "Comma-separated times T1,T2,... [s from the start of the trial phase; negative: training] "
                  "at which the field, cylinder and camera plots are drawn. Default: 0, and 1 s before and 2 s "
                  "after the first command");
  return [opt]() {
    trials::SimulateOptions options;
    options.scenario = trials::resolve_scenario(opt->scenario);
    if (!opt->frames_at.empty()) options.frames_at = parse_times(opt->frames_at);
    options.out = opt->out;
    options.seed = opt->seed;
    options.room_seed = opt->world.room_seed;
    opt->world.apply(options.scenario);
    if (!options.scenario.room_awareness)
      throw InvalidArgument("simulate: --features none: a run without the room-awareness has nothing to record or "
                            "draw (use `reorient trials --features none`)");
    trials::write_summary(std::cout, trials::simulate(options, &std::cerr));
    return static_cast<int>(kOk);
  };
}

}  // namespace reorient::cli
