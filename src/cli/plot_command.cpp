// `reorient plot CSV... --y COLUMN --out FIG.png`: one column of CSV files (e.g. `reorient replay --csv`)
// over another as a PNG chart, one line per file — the figures of docs/experiments.md.
#include <fstream>
#include <iostream>
#include <cmath>
#include <limits>
#include <optional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "reorient/error.hpp"
#include "reorient/plots/output.hpp"
#include "reorient/plots/series.hpp"

namespace reorient::cli {

namespace {

struct PlotOptions {
  std::vector<std::string> files;
  std::vector<std::string> labels;
  std::string x{"time_s"}, y;
  std::string out, title, x_label, y_label;
  std::optional<double> y_min, y_max;
  std::string phase;
};

std::vector<std::string> split(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();  // a file with CRLF line ends
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name, const std::string& file) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  std::string known;
  for (const std::string& h : header) known += (known.empty() ? "" : ", ") + h;
  throw InputError(file + ": no column '" + name + "' (columns: " + known + ")");
}

/// An empty cell is a gap (NaN); anything else must be a number.
double cell_value(const std::string& cell, const std::string& file, int line, const std::string& name) {
  if (cell.empty()) return std::numeric_limits<double>::quiet_NaN();
  try {
    std::size_t used = 0;
    const double v = std::stod(cell, &used);
    if (used == cell.size()) return v;
  } catch (const std::exception&) {
  }
  throw InputError(file + ":" + std::to_string(line) + ": column '" + name + "' holds '" + cell + "', not a number");
}

plots::Series read_series(const std::string& file, const PlotOptions& o, const std::string& label) {
  std::ifstream in(file);
  if (!in) throw InputError("plot: " + file + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw InputError("plot: " + file + ": empty (no header line)");
  const std::vector<std::string> header = split(line);
  const std::size_t xi = column(header, o.x, file), yi = column(header, o.y, file);
  const std::size_t pi = o.phase.empty() ? 0 : column(header, "phase", file);
  plots::Series s;
  s.label = label;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size())
      throw InputError(file + ":" + std::to_string(n) + ": " + std::to_string(cells.size()) + " cells, the header has " +
                       std::to_string(header.size()));
    if (!o.phase.empty() && cells[pi] != o.phase) continue;
    const double x = cell_value(cells[xi], file, n, o.x);
    if (!std::isfinite(x))
      throw InputError(file + ":" + std::to_string(n) + ": column '" + o.x + "' is " +
                       (std::isnan(x) ? "empty" : "not finite"));
    s.x.push_back(x);
    s.y.push_back(cell_value(cells[yi], file, n, o.y));
  }
  if (s.x.empty()) throw InputError("plot: " + file + ": no rows" + (o.phase.empty() ? "" : " of phase " + o.phase));
  return s;
}

}  // namespace

std::function<int()> add_plot_command(CLI::App& app) {
  auto opt = std::make_shared<PlotOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "Draw one column of CSV files (e.g. `reorient replay --csv`) over another as a PNG chart, one line per "
              "file (docs/experiments.md)");
  cmd->add_option("files", opt->files, "CSV files with a header line")->required();
  cmd->add_option("--y", opt->y, "The column drawn (e.g. view_error_deg)")->required();
  cmd->add_option("--x", opt->x, "The column along the x axis")->capture_default_str();
  cmd->add_option("--out", opt->out, "The PNG file written")->required();
  cmd->add_option("--label", opt->labels, "One legend label per file, in order (default: the file names)");
  cmd->add_option("--title", opt->title, "Title above the chart");
  cmd->add_option("--x-label", opt->x_label, "x axis label (default: the column's name)");
  cmd->add_option("--y-label", opt->y_label, "y axis label (default: the column's name)");
  cmd->add_option("--y-min", opt->y_min, "Lower end of the y axis (default: from the data)");
  cmd->add_option("--y-max", opt->y_max, "Upper end of the y axis (default: from the data)");
  cmd->add_option("--phase", opt->phase, "Only the rows of this phase (training or trial)");
  return [opt]() {
    if (!opt->labels.empty() && opt->labels.size() != opt->files.size())
      throw InvalidArgument("plot: " + std::to_string(opt->labels.size()) + " --label for " +
                            std::to_string(opt->files.size()) + " files");
    if (!opt->phase.empty() && opt->phase != "training" && opt->phase != "trial")
      throw InvalidArgument("plot: --phase must be training or trial, got '" + opt->phase + "'");
    std::vector<plots::Series> series;
    for (std::size_t i = 0; i < opt->files.size(); ++i)
      series.push_back(read_series(opt->files[i], *opt, opt->labels.empty() ? opt->files[i] : opt->labels[i]));
    plots::SeriesChart chart;
    chart.title = opt->title;
    chart.x_label = opt->x_label.empty() ? opt->x : opt->x_label;
    chart.y_label = opt->y_label.empty() ? opt->y : opt->y_label;
    chart.y_min = opt->y_min;
    chart.y_max = opt->y_max;
    chart.shade_negative_x = opt->x == "time_s";
    plots::write_png(opt->out, plots::plot_series(series, chart));
    std::cerr << "plot: wrote " << opt->out << "\n";
    return static_cast<int>(kOk);
  };
}

}  // namespace reorient::cli
