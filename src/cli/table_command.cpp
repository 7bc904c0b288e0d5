// `reorient table DIR|FILE...`: batch JSON files (`reorient trials --json`, `reorient merge`) as one Markdown
// table, the closed-loop table of docs/experiments.md. A directory stands for one system: its *.json
// files are its rows and its name is the system's; a file's system is its directory's name.
#include <algorithm>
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

void print_table(std::vector<Row> rows, std::ostream& out) {
  // Rows in the order of the built-in scenarios (other scenarios after them, by name), systems as given.
  const std::vector<std::string> builtin = trials::list_scenarios();
  const auto rank = [&](const Row& r) {
    const std::string name = r.batch.value("scenario", std::string());
    const auto it = std::find(builtin.begin(), builtin.end(), name);
    return std::make_pair(static_cast<std::size_t>(it - builtin.begin()), name);
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const Row& a, const Row& b) { return rank(a) < rank(b); });
  out << "| scenario | system | trials | halls | correct | flip (mean time) | purge (mean time) | failed | wrong | "
         "false flips | later wrong | time to a right command, median / p90 | final error, median / p90 |\n";
  out << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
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
  CLI::App* cmd = app.add_subcommand(
      "table", "Print batch JSON files (`reorient trials --json`, `reorient merge`) as one Markdown table: a "
               "directory is a system whose *.json files are its rows (docs/experiments.md)");
  cmd->add_option("paths", *paths, "Directories (one per system, named after it) or batch JSON files")->required();
  return [paths]() {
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
    print_table(std::move(rows), std::cout);
    return static_cast<int>(kOk);
  };
}

}  // namespace reorient::cli
