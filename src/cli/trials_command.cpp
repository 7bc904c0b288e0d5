// `reorient trials --scenario NAME|FILE [--config FILE] --trials N --seed S [--room-seed R] [--room-image PATH] [--threads T] [--shard K/N] [--json]` and
// `reorient trials --list`: batches of closed-loop reorientation trials (docs/trials.md).
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/batch_json.hpp"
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
  std::string shard;
  bool json{false};
  bool list{false};
};

/// "K/N" → the K-th of N parts.
trials::Shard parse_shard(const std::string& text) {
  trials::Shard s;
  const auto slash = text.find('/');
  std::size_t used_k = 0, used_n = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    s.index = std::stoi(text.substr(0, slash), &used_k);
    s.count = std::stoi(text.substr(slash + 1), &used_n);
  } catch (const std::exception&) {
    throw InvalidArgument("trials: --shard expects K/N (e.g. 0/4), got '" + text + "'");
  }
  if (used_k != slash || used_n != text.size() - slash - 1)
    throw InvalidArgument("trials: --shard expects K/N (e.g. 0/4), got '" + text + "'");
  s.validate();
  return s;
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

std::function<int()> add_trials_command(CLI::App& app, const std::optional<trials::Peer>& peer) {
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
  cmd->add_option("--shard", opt->shard,
                  "Run only part K of N (K/N, 0 <= K < N): trial i belongs to part i mod N; the parts' --json "
                  "outputs combine with `reorient merge` into the whole batch's");
  cmd->add_flag("--json", opt->json, "Print one JSON object instead of the human-readable summary");
  return [opt, peer]() {
    if (opt->list) {
      for (const auto& n : trials::list_scenarios()) std::cout << n << "\n";
      return static_cast<int>(kOk);
    }
    if (opt->scenario.empty()) throw InvalidArgument("trials: --scenario NAME is required (or --list)");
    if (opt->trials < 1) throw InvalidArgument("trials: --trials must be >= 1, got " + std::to_string(opt->trials));
    if (opt->threads < 0) throw InvalidArgument("trials: --threads must be >= 0, got " + std::to_string(opt->threads));
    trials::Scenario scenario = trials::resolve_scenario(opt->scenario);
    opt->world.apply(scenario);
    if (peer) {
      if (!opt->world.features.empty()) throw InvalidArgument("trials: the peer localization '" + peer->name + "' has no features to choose");
      scenario.peer = peer;
      scenario.room_awareness = false;
      scenario.team_ball.reset();
    }
    const trials::Halls halls = trials::Halls::of(scenario, opt->world.room_seed);
    const auto progress = [](int done, int total) {
      constexpr int width = 30;
      const int filled = done * width / total;
      std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
                << std::string(static_cast<std::size_t>(width - filled), '.') << "] " << done << "/" << total
                << (done == total ? "\n" : "") << std::flush;
    };
    const trials::Shard shard = opt->shard.empty() ? trials::Shard{} : parse_shard(opt->shard);
    if (!opt->shard.empty() && !opt->json) throw InvalidArgument("trials: --shard needs --json (its output is for `reorient merge`)");
    const trials::BatchStats s =
        trials::run_trials(scenario, opt->trials, opt->seed, halls, opt->threads, progress, shard);
    if (opt->json) std::cout << batch_json(s, !opt->shard.empty()).dump() << "\n";
    else print_human(s, std::cout);
    return static_cast<int>(kOk);
  };
}

}  // namespace reorient::cli
