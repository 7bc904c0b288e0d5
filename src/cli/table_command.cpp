// `reorient table DIR|FILE...`: batch JSON files (`reorient trials --json`, `reorient merge`) as one Markdown
// table, the closed-loop table of docs/experiments.md; or replays (`reorient replay --json`), its filter table. A directory stands for one system: its *.json
// files are its rows and its name is the system's; a file's system is its directory's name.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/batch_json.hpp"
#include "cli/commands.hpp"
#include "reorient/error.hpp"
#include "reorient/plots/bars.hpp"
#include "reorient/plots/output.hpp"
#include "reorient/trials/scenario.hpp"

namespace reorient::cli {

namespace {

namespace fs = std::filesystem;

struct Row {
  std::string system;
  std::string file;
  nlohmann::json batch;
};

std::string fixed(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

/// A number of the batch, or "-" for null; InputError naming the file and key when it is neither.
std::string number(const Row& r, const nlohmann::json& j, const std::string& key, int digits, double scale = 1) {
  if (!j.contains(key)) throw InputError(r.file + ": no \"" + key + "\" (not a `reorient trials --json` batch?)");
  const nlohmann::json& v = j.at(key);
  if (v.is_null()) return "-";
  if (!v.is_number()) throw InputError(r.file + ": \"" + key + "\" is not a number");
  return fixed(scale * v.get<double>(), digits);
}

int count(const Row& r, const std::string& key) {
  const nlohmann::json& j = r.batch;
  if (!j.contains(key) || !j.at(key).is_number_integer())
    throw InputError(r.file + ": no whole number \"" + key + "\" (not a `reorient trials --json` batch?)");
  return j.at(key).get<int>();
}

const nlohmann::json& object(const Row& r, const std::string& key) {
  if (!r.batch.contains(key) || !r.batch.at(key).is_object())
    throw InputError(r.file + ": no object \"" + key + "\" (not a `reorient trials --json` batch?)");
  return r.batch.at(key);
}

/// "k (p %)" with the mean time in seconds when there is one.
std::string share(const Row& r, const std::string& key, const std::string& time_key) {
  const int n = count(r, "trials");
  const int k = count(r, key);
  std::string s = std::to_string(k) + " (" + fixed(100.0 * k / n, 1) + " %";
  if (!time_key.empty() && k > 0) s += ", " + number(r, r.batch, time_key, 1) + " s";
  return s + ")";
}

bool is_replay(const Row& r) { return r.batch.contains("measurement") && r.batch.contains("view_error_deg"); }

/// Each segment's time to convergence, "a / b s" ("-" for a segment that never converged).
std::string converged(const Row& r) {
  if (!r.batch.contains("segments") || !r.batch.at("segments").is_array())
    throw InputError(r.file + ": no array \"segments\"");
  std::string s;
  for (const nlohmann::json& seg : r.batch.at("segments")) {
    if (!s.empty()) s += " / ";
    s += seg.is_object() && seg.contains("converged_s") && seg.at("converged_s").is_number()
             ? fixed(seg.at("converged_s").get<double>(), 1)
             : "-";
  }
  return s + " s";
}

/// Replays (`reorient replay --json`): the view-direction error e_mθ and the angular variance per file.
void print_replays(const std::vector<Row>& rows, std::ostream& out) {
  out << "| world | replay | e_mθ median | e_mθ p90 | e_mθ mean | e_mθ median, trial phase | angular variance, mean | "
         "converged after (training / trial) | frames with e_mθ |\n";
  out << "|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    if (!is_replay(r)) throw InputError(r.file + ": not a `reorient replay --json` result, unlike the files before it");
    const nlohmann::json& all = object(r, "view_error_deg");
    const nlohmann::json& trial = object(r, "trial_view_error_deg");
    const nlohmann::json& variance = object(r, "angular_variance_deg2");
    out << "| " << r.system << " | " << fs::path(r.file).stem().string() << " | " << number(r, all, "median", 1)
        << "° | " << number(r, all, "p90", 1) << "° | " << number(r, all, "mean", 1) << "° | "
        << number(r, trial, "median", 1) << "° | " << number(r, variance, "mean", 0) << " deg² | "
        << converged(r) << " | " << all.value("count", 0) << " |\n";
  }
}

/// Replays pivoted: one row per replay name (file stem), one column per world (directory), each cell
/// e_mθ median / p90 over all frames; the last column the median of the row's medians.
void print_replay_pivot(const std::vector<Row>& rows, std::ostream& out) {
  std::vector<std::string> worlds, names;
  std::map<std::pair<std::string, std::string>, const Row*> cell;
  for (const Row& r : rows) {
    if (!is_replay(r)) throw InputError(r.file + ": not a `reorient replay --json` result (--pivot takes replays)");
    const std::string name = fs::path(r.file).stem().string();
    if (std::find(worlds.begin(), worlds.end(), r.system) == worlds.end()) worlds.push_back(r.system);
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    cell[{name, r.system}] = &r;
  }
  out << "| replay |";
  for (const std::string& w : worlds) out << " " << w << " |";
  out << " median of the medians |\n|---|";
  for (std::size_t i = 0; i <= worlds.size(); ++i) out << "---|";
  out << "\n";
  for (const std::string& name : names) {
    out << "| " << name << " |";
    std::vector<double> medians;
    for (const std::string& w : worlds) {
      const auto it = cell.find({name, w});
      if (it == cell.end()) {
        out << " - |";
        continue;
      }
      const Row& r = *it->second;
      const nlohmann::json& e = object(r, "view_error_deg");
      out << " " << number(r, e, "median", 1) << "° / " << number(r, e, "p90", 1) << "° |";
      if (e.contains("median") && e.at("median").is_number()) medians.push_back(e.at("median").get<double>());
    }
    std::sort(medians.begin(), medians.end());
    const std::size_t n = medians.size();
    if (n == 0) out << " - |\n";
    else out << " " << fixed(n % 2 ? medians[n / 2] : (medians[n / 2 - 1] + medians[n / 2]) / 2, 1) << "° |\n";
  }
}

/// The batches' share of correct trials, one group of bars per scenario, one bar per system.
void plot_correct(const std::vector<Row>& rows, const std::string& path) {
  plots::BarChart chart;
  chart.title = "Correct trials per scenario and system";
  chart.y_label = "correct [% of trials]";
  for (const Row& r : rows) {
    const std::string scenario = r.batch.value("scenario", std::string("?"));
    if (std::find(chart.groups.begin(), chart.groups.end(), scenario) == chart.groups.end())
      chart.groups.push_back(scenario);
    if (std::find(chart.series.begin(), chart.series.end(), r.system) == chart.series.end())
      chart.series.push_back(r.system);
  }
  chart.values.assign(chart.groups.size(), std::vector<double>(chart.series.size(), std::nan("")));
  for (const Row& r : rows) {
    const auto g = std::find(chart.groups.begin(), chart.groups.end(), r.batch.value("scenario", std::string("?")));
    const auto s = std::find(chart.series.begin(), chart.series.end(), r.system);
    chart.values[static_cast<std::size_t>(g - chart.groups.begin())][static_cast<std::size_t>(s - chart.series.begin())] =
        100.0 * count(r, "correct") / count(r, "trials");
  }
  plots::write_png(path, plots::plot_bars(chart));
}

void print_table(std::vector<Row> rows, bool pivot, std::ostream& out, const std::string& plot = {}) {
  if (pivot) return print_replay_pivot(rows, out);
  if (!rows.empty() && is_replay(rows.front())) return print_replays(rows, out);
  // Rows in the order of the built-in scenarios (other scenarios after them, by name), systems as given.
  const std::vector<std::string> builtin = trials::list_scenarios();
  const auto rank = [&](const Row& r) {
    const std::string name = r.batch.value("scenario", std::string());
    const auto it = std::find(builtin.begin(), builtin.end(), name);
    return std::make_pair(static_cast<std::size_t>(it - builtin.begin()), name);
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const Row& a, const Row& b) { return rank(a) < rank(b); });
  if (!plot.empty()) plot_correct(rows, plot);
  out << "| scenario | system | trials | halls | correct | flip (mean time) | purge (mean time) | failed | wrong | "
         "false flips | later wrong | time to a right command, median / p90 | final error, median / p90 |\n";
  out << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    if (is_replay(r)) throw InputError(r.file + ": a replay among trial batches");
    const nlohmann::json& right = object(r, "time_to_correct_command_s");
    const nlohmann::json& error = object(r, "final_pose_error_m");
    out << "| `" << r.batch.value("scenario", std::string("?")) << "` | " << r.system << " | " << count(r, "trials")
        << " | " << count(r, "rooms") << " | " << share(r, "correct", "") << " | "
        << share(r, "flip", "flip_time_mean_s") << " | " << share(r, "purge", "purge_time_mean_s") << " | "
        << share(r, "failed", "") << " | " << count(r, "wrong_command") << " | " << count(r, "false_flip") << " | "
        << count(r, "later_wrong_command") << " | " << number(r, right, "median", 1) << " / "
        << number(r, right, "p90", 1) << " s | " << number(r, error, "median", 0, 100) << " / "
        << number(r, error, "p90", 0, 100) << " cm |\n";
  }
}

}  // namespace

std::function<int()> add_table_command(CLI::App& app) {
  auto paths = std::make_shared<std::vector<std::string>>();
  auto pivot = std::make_shared<bool>(false);
  auto plot = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "table", "Print batch JSON files (`reorient trials --json`, `reorient merge`) or replays (`reorient replay "
               "--json`) as one Markdown table: a directory is a system (or world) whose *.json files are its rows "
               "(docs/experiments.md)");
  cmd->add_option("paths", *paths, "Directories (one per system, named after it) or batch JSON files")->required();
  cmd->add_flag("--pivot", *pivot,
                "Replays only: one row per replay name, one column per directory (e_mθ median / p90)");
  cmd->add_option("--plot", *plot,
                  "Trial batches only: also draw each batch's share of correct trials as grouped bars (a PNG)");
  return [paths, pivot, plot]() {
    if (!plot->empty() && *pivot) throw InvalidArgument("table: --plot draws trial batches, not --pivot replays");
    std::vector<Row> rows;
    for (const std::string& p : *paths) {
      std::vector<fs::path> files;
      if (fs::is_directory(p)) {
        for (const auto& e : fs::directory_iterator(p))
          if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
        std::sort(files.begin(), files.end());
        if (files.empty()) throw InputError("table: " + p + ": no .json files");
      } else if (fs::is_regular_file(p)) {
        files.push_back(p);
      } else {
        throw InputError("table: " + p + ": no such file or directory");
      }
      for (const fs::path& f : files) {
        const fs::path parent = fs::absolute(f).parent_path();
        rows.push_back(Row{parent.filename().string(), f.string(), read_json_file(f.string())});
        if (!rows.back().batch.is_object()) throw InputError(f.string() + ": not a JSON object");
      }
    }
    std::ostringstream table;  // printed whole, or not at all when a file is bad
    print_table(std::move(rows), *pivot, table, *plot);
    std::cout << table.str();
    return static_cast<int>(kOk);
  };
}

}  // namespace reorient::cli
