// How alike a tile looks to itself: for trials of a scenario, the SSD (eq. 3.21) between each perceived
// histogram of a tile and the mean of that tile's histograms over the training phase — during training
// (the spread the conditions cause with the pose known), or in the trial phase before the first command
// (what the trial's light or place does to it). docs/room-awareness.md "Light normalisation" reports it.
//
//   reorient_tile_spread --config FILE [--scenario NAME|FILE] [--room-image FILE|DIR] [--seed S]
//                        [--trials N] [--against training|trial] [--conditions C] [--without PART,...]
//                        [--normalise none|band|floor]
#include <algorithm>
#include <cstdint>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "reorient/config/robot_config.hpp"
#include "reorient/enum_names.hpp"
#include "reorient/error.hpp"
#include "reorient/trials/frame_record.hpp"
#include "reorient/trials/scenario_file.hpp"
#include "reorient/trials/trial.hpp"
#include "reorient/trials/world.hpp"

using namespace reorient;
using namespace reorient::trials;

namespace {

struct Options {
  std::string config, scenario{"wrong-side-head"}, room_image, against{"training"}, conditions;
  std::vector<std::string> without;
  std::string normalise;
  std::uint64_t seed{1};
  int trials{3};
};

/// The SSDs of one trial's perceived histograms against their tiles' training means (tiles seen at
/// least 5 times in training).
void spread_of_trial(const Scenario& s, const Halls& halls, std::uint64_t seed, bool in_trial, std::vector<double>& out) {
  const TrialWorld world = in_hall(make_world(s, static_cast<std::uint32_t>(seed)), s, halls, seed);
  std::map<int, std::vector<ColourHistogram<double>>> training, trial;
  bool commanded = false;
  TrialObserver obs;
  obs.on_frame = [&](const FrameRecord& r) {
    if (r.phase == TrialPhase::training) {
      for (const auto& [t, h] : r.perceived) training[t].push_back(h);
      return;
    }
    commanded = commanded || r.decision.command != ReorientationCommand::none;
    if (!commanded)
      for (const auto& [t, h] : r.perceived) trial[t].push_back(h);
  };
  run_trial(s, world, seed, obs);
  for (const auto& [tile, seen] : training) {
    if (seen.size() < 5) continue;
    ColourHistogram<double> mean = ColourHistogram<double>::Zero();
    for (const auto& h : seen) mean += h;
    mean /= double(seen.size());
    for (const auto& h : in_trial ? trial[tile] : seen) out.push_back((h - mean).squaredNorm());
  }
}

int run(const Options& opt) {
  Scenario s = resolve_scenario(opt.scenario);
  s.robot = load_robot_config(opt.config);
  // The light normalisation to compare (the configuration's own when not given).
  auto& norm = s.robot->perception.histogram.normalise;
  if (opt.normalise == "none") norm.reset();
  else if (opt.normalise == "band") norm.emplace();
  else if (opt.normalise == "floor") norm.emplace().floor.emplace();
  else REORIENT_CHECK(opt.normalise.empty(), "--normalise must be none, band or floor, got '", opt.normalise, "'");
  if (!opt.room_image.empty()) s.room_image = opt.room_image;
  if (!opt.conditions.empty()) {
    const auto c = enum_from_string<sim::Conditions>(opt.conditions);
    REORIENT_CHECK(c.has_value(), "--conditions must be one of ", enum_name_list<sim::Conditions>(), ", got '",
                   opt.conditions, "'");
    s.conditions = *c;
  }
  for (const std::string& name : opt.without) {
    const auto part = enum_from_string<sim::ConditionPart>(name);
    REORIENT_CHECK(part.has_value(), "--without takes ", enum_name_list<sim::ConditionPart>(), ", got '", name, "'");
    s.conditions_without.push_back(*part);
  }
  REORIENT_CHECK(opt.against == "training" || opt.against == "trial", "--against must be training or trial, got '",
                 opt.against, "'");
  const bool in_trial = opt.against == "trial";
  // Training spreads need no trial phase; the trial's are taken over its first 20 s at most.
  s.timeout_s = in_trial ? std::min(s.timeout_s, 20.0) : 1.0;
  s.observe_after_command_s = 0.1;
  const Halls halls = Halls::of(s, std::nullopt);
  std::vector<double> ssd;
  for (int i = 0; i < opt.trials; ++i) {
    spread_of_trial(s, halls, opt.seed + static_cast<std::uint64_t>(i), in_trial, ssd);
    std::cerr << "\rtrials " << i + 1 << " / " << opt.trials << std::flush;
  }
  std::cerr << "\n";
  REORIENT_CHECK(!ssd.empty(), "no tile was seen 5 times in training");
  std::sort(ssd.begin(), ssd.end());
  const auto rank = [&](double q) { return ssd[std::min(ssd.size() - 1, static_cast<std::size_t>(q * double(ssd.size())))]; };
  std::cout << nlohmann::json{{"histograms", ssd.size()}, {"median", rank(0.5)}, {"p90", rank(0.9)}}.dump() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"The SSD between a tile's perceived histograms and its training mean (docs/room-awareness.md)"};
  app.add_option("--config", opt.config, "Robot configuration YAML (docs/configuration.md)")->required();
  app.add_option("--scenario", opt.scenario, "Built-in scenario or scenario file (docs/trials.md)")->capture_default_str();
  app.add_option("--room-image", opt.room_image, "Photographed halls: a panorama or a directory of them");
  app.add_option("--seed", opt.seed, "Seed of the first trial")->capture_default_str();
  app.add_option("--trials", opt.trials, "Trials, seeds S … S + N − 1")->check(CLI::Range(1, 10000))->capture_default_str();
  app.add_option("--against", opt.against, "training: training frames; trial: trial frames before the first command")
      ->capture_default_str();
  app.add_option("--conditions", opt.conditions, "ideal|realistic|harsh (default: the scenario's)");
  app.add_option("--normalise", opt.normalise,
                 "none|band|floor: the light normalisation instead of the configuration's (docs/room-awareness.md)");
  app.add_option("--without", opt.without, "Parts of the conditions turned off (docs/simulator.md)")->delimiter(',');
  CLI11_PARSE(app, argc, argv);
  try {
    return run(opt);
  } catch (const std::exception& e) {
    std::cerr << "reorient_tile_spread: " << e.what() << "\n";
    return 2;
  }
}
