// `reorient trials --scenario NAME|FILE [--config FILE] --trials N --seed S [--room-seed R] [--room-image PATH] [--threads T] [--json]` and
// `reorient trials --list`: batches of closed-loop reorientation trials (docs/trials.md).
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/world_options.hpp"
#include "reorient/error.hpp"
#include "reorient/trials/batch.hpp"
#include "reorient/trials/scenario.hpp"
#include "reorient/trials/scenario_file.hpp"

namespace reorient::cli {

namespace {

struct TrialsOptions {
  std::string scenario;
  WorldOptions world;
  int trials{20};
  std::uint64_t seed{1};
  int threads{0};
  bool json{false};
  bool list{false};
};

nlohmann::json opt_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

nlohmann::json without_json(const std::vector<sim::ConditionPart>& parts) {
  nlohmann::json out = nlohmann::json::array();
  for (const sim::ConditionPart p : parts) out.push_back(to_string(p));
  return out;
}

/// With --calibrate: how many trials calibrated and the RMS of the calibrated minus the true offsets;
/// null without it.
nlohmann::json calibration_json(const trials::BatchStats& s) {
  if (s.calibrated == 0 && s.calibration_failed == 0) return nullptr;
  nlohmann::json j{{"calibrated", s.calibrated}, {"refused", s.calibration_failed}};
  if (const auto& e = s.calibration_rms_error) {
    const double deg = 180 / pi_v<double>;
    j["rms_error"] = {{"camera_yaw_deg", e->yaw * deg},
                      {"camera_pitch_deg", e->pitch * deg},
                      {"camera_roll_deg", e->roll * deg},
                      {"neck_height_m", e->neck_height}};
  }
  return j;
}

/// With --calibrate-cylinder: how many trials fitted their cylinder, the fitted radii and the mean tile
/// spread before and after; null without it.
nlohmann::json cylinder_fit_json(const trials::BatchStats& s) {
  if (s.cylinders_fitted == 0 && s.cylinder_fit_failed == 0) return nullptr;
  nlohmann::json j{{"fitted", s.cylinders_fitted}, {"refused", s.cylinder_fit_failed}};
  const trials::Summary& r = s.fitted_radius_m;
  if (r.median) j["radius_m"] = {{"min", *r.min}, {"median", *r.median}, {"max", *r.max}};
  if (s.spread_before) j["spread_before"] = *s.spread_before;
  if (s.spread_after) j["spread_after"] = *s.spread_after;
  return j;
}

nlohmann::json to_json(const trials::BatchStats& s) {
  return {{"scenario", s.scenario},
          {"trials", s.trials},
          {"correct", s.correct},
          {"flip", s.flip},
          {"purge", s.purge},
          {"none", s.none},
          {"failed", s.failed},
          {"wrong_command", s.wrong_command},
          {"false_flip", s.false_flip},
          {"later_wrong_command", s.later_wrong_command},
          {"time_to_command_s",
           {{"median", opt_json(s.time_to_command_s.median)},
            {"p90", opt_json(s.time_to_command_s.p90)},
            {"max", opt_json(s.time_to_command_s.max)}}},
          {"final_pose_error_m",
           {{"median", opt_json(s.final_pose_error_m.median)}, {"p90", opt_json(s.final_pose_error_m.p90)}}},
          {"rooms", s.per_room.size()},
          {"conditions", to_string(s.conditions)},
          {"conditions_without", without_json(s.conditions_without)},
          {"head", to_string(s.head)},
          {"features", s.team_ball ? nlohmann::json::array({"room", "ball"}) : nlohmann::json::array({"room"})},
          {"calibration", calibration_json(s)},
          {"cylinder_calibration", cylinder_fit_json(s)},
          {"wall_s", s.wall_s}};
}

/// The counts per hall, for batches over at most 50 halls.
nlohmann::json per_room_json(const trials::BatchStats& s) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : s.per_room)
    out.push_back({{"room", r.room},
                   {"trials", r.trials},
                   {"correct", r.correct},
                   {"failed", r.failed},
                   {"wrong_command", r.wrong_command},
                   {"false_flip", r.false_flip}});
  return out;
}

std::string seconds(const std::optional<double>& v, const char* unit) {
  if (!v) return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(2) << *v << " " << unit;
  return o.str();
}

void print_human(const trials::BatchStats& s, std::ostream& out) {
  const auto pct = [&](int k) { return 100.0 * k / s.trials; };
  out << std::fixed << std::setprecision(1);
  out << "scenario:        " << s.scenario << " (" << s.trials << " trials, " << to_string(s.conditions)
      << " conditions";
  for (std::size_t i = 0; i < s.conditions_without.size(); ++i)
    out << (i ? ", " : " without ") << to_string(s.conditions_without[i]);
  out << ")\n";
  out << "correct:         " << s.correct << " (" << pct(s.correct) << " %)\n";
  out << "first command:   flip " << s.flip << ", purge " << s.purge << ", none " << s.none << "\n";
  out << "failed:          " << s.failed << " (no flip within the timeout after a wrong-side start)\n";
  out << "wrong command:   " << s.wrong_command << ", false flips: " << s.false_flip
      << ", later wrong commands: " << s.later_wrong_command << "\n";
  out << "time to command: median " << seconds(s.time_to_command_s.median, "s") << ", p90 "
      << seconds(s.time_to_command_s.p90, "s") << ", max " << seconds(s.time_to_command_s.max, "s") << "\n";
  out << "final pose err:  median " << seconds(s.final_pose_error_m.median, "m") << ", p90 "
      << seconds(s.final_pose_error_m.p90, "m") << "\n";
  out << "halls:           " << s.per_room.size() << "\n";
  out << "wall time:       " << std::setprecision(2) << s.wall_s << " s\n";
}

}  // namespace

std::function<int()> add_trials_command(CLI::App& app) {
  auto opt = std::make_shared<TrialsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "trials", "Run N closed-loop reorientation trials of a scenario and report how often and how fast the "
                "behaviour corrected the localization (docs/trials.md)");
  cmd->add_flag("--list", opt->list, "Print the names of the built-in scenarios, one per line, and exit");
  cmd->add_option("--scenario", opt->scenario,
                  "Built-in scenario name (see --list) or a scenario YAML file (*.yaml, docs/trials.md)");
  opt->world.add_to(*cmd);
  cmd->add_option("--trials", opt->trials, "Number of independent trials N, >= 1")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Seed S: trial i (0-based) uses seed S + i, so a batch is reproducible")
      ->capture_default_str();
  cmd->add_option("--threads", opt->threads, "Worker threads T, >= 0 (0: all cores); results do not depend on T")
      ->capture_default_str();
  cmd->add_flag("--json", opt->json, "Print one JSON object instead of the human-readable summary");
  return [opt]() {
    if (opt->list) {
      for (const auto& n : trials::list_scenarios()) std::cout << n << "\n";
      return static_cast<int>(kOk);
    }
    if (opt->scenario.empty()) throw InvalidArgument("trials: --scenario NAME is required (or --list)");
    if (opt->trials < 1) throw InvalidArgument("trials: --trials must be >= 1, got " + std::to_string(opt->trials));
    if (opt->threads < 0) throw InvalidArgument("trials: --threads must be >= 0, got " + std::to_string(opt->threads));
    trials::Scenario scenario = trials::resolve_scenario(opt->scenario);
    opt->world.apply(scenario);
    const trials::Halls halls = trials::Halls::of(scenario, opt->world.room_seed);
    const auto progress = [](int done, int total) {
      constexpr int width = 30;
      const int filled = done * width / total;
      std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
                << std::string(static_cast<std::size_t>(width - filled), '.') << "] " << done << "/" << total
                << (done == total ? "\n" : "") << std::flush;
    };
    const trials::BatchStats s =
        trials::run_trials(scenario, opt->trials, opt->seed, halls, opt->threads, progress);
    if (opt->json) {
      nlohmann::json j = to_json(s);
      if (s.per_room.size() <= 50) j["per_room"] = per_room_json(s);
      std::cout << j.dump() << "\n";
    }
    else print_human(s, std::cout);
    return static_cast<int>(kOk);
  };
}

}  // namespace reorient::cli
