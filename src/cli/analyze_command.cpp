// `reorient analyze MAP [--tolerance METRES] [--max-order N] [--coverage F] [--min-blob CELLS] [--plot FILE.png] [--json]`: the symmetry group of a map.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/map/analyze.hpp"
#include "reorient/plots/map_symmetry.hpp"
#include "reorient/plots/output.hpp"
#include "reorient/map/map.hpp"

namespace reorient::cli {

namespace {

struct AnalyzeOptions {
  std::string map;
  double tolerance{0};
  int max_order{AnalyzeParams{}.max_order};
  int min_blob{GridReadParams{}.min_blob_cells};
  double coverage{AnalyzeParams{}.coverage};
  std::string plot;
  bool json{false};
};

double degrees(double rad) { return rad * 180.0 / pi_v<double>; }

nlohmann::json to_json(const MapSymmetry& s) {
  const SymmetryGroupd& g = s.group;
  nlohmann::json out;
  out["rotation_order"] = g.order();
  out["center"] = g.order() > 1 ? nlohmann::json::array({g.center().x(), g.center().y()}) : nlohmann::json(nullptr);
  nlohmann::json angles = nlohmann::json::array();
  for (int m = 0; m < g.order(); ++m) angles.push_back(2 * pi_v<double> * m / g.order());
  out["rotation_angles"] = angles;
  nlohmann::json axes = nlohmann::json::array();
  for (const auto& a : g.mirror_axes()) axes.push_back({{"point", {a.point.x(), a.point.y()}}, {"angle", a.angle}});
  out["mirror_axes"] = axes;
  out["tolerance"] = s.tolerance;
  out["residual"] = s.residual;
  out["elements"] = s.elements;
  out["continuous"] = s.continuous;
  out["continuous_mirror"] = s.continuous_mirror;
  out["sample_spacing"] = s.sample_spacing;
  out["unknown_fraction"] = s.unknown_fraction;
  out["nearest_miss"] = s.nearest_miss ? nlohmann::json{{"rotation_order", s.nearest_miss->order},
                                                        {"residual", s.nearest_miss->residual}}
                                       : nlohmann::json(nullptr);
  const auto regions = [](const std::vector<Mismatch>& mismatches) {
    nlohmann::json r = nlohmann::json::array();
    for (const Mismatch& m : mismatches)
      r.push_back({{"x", m.center.x()}, {"y", m.center.y()}, {"extent_m", m.extent_m}, {"fraction", m.fraction}});
    return r;
  };
  nlohmann::json misses = nlohmann::json::array();
  for (const NearestMiss& m : s.nearest_misses) {
    nlohmann::json j{{"kind", m.kind == NearestMiss::Kind::rotation ? "rotation" : "mirror"},
                     {"residual", m.residual}, {"coverage", m.coverage}, {"mismatches", regions(m.mismatches)}};
    if (m.kind == NearestMiss::Kind::rotation) j["order"] = m.order;
    else j["angle"] = m.angle;
    misses.push_back(std::move(j));
  }
  out["nearest_misses"] = misses;
  nlohmann::json elements = nlohmann::json::array();
  for (const ElementMatch& e : s.element_matches) {
    nlohmann::json j{{"kind", e.kind == NearestMiss::Kind::rotation ? "rotation" : "mirror"},
                     {"coverage", e.coverage}, {"mismatches", regions(e.mismatches)}};
    if (e.kind == NearestMiss::Kind::rotation) j["angle"] = 2 * pi_v<double> * e.m / g.order();
    else j["angle"] = e.angle;
    elements.push_back(std::move(j));
  }
  out["group_elements"] = elements;
  return out;
}

std::string group_name(const MapSymmetry& s) {
  const int n = s.group.order();
  if (s.continuous) return s.continuous_mirror ? "O(2) (continuous, with every mirror)" : "SO(2) (continuous)";
  const std::size_t k = s.group.mirror_axes().size();
  if (k == 0) return n == 1 ? "trivial" : "C_" + std::to_string(n) + " (chiral: no mirror)";
  return n == 1 && k == 1 ? "D_1 (one mirror axis, no rotation)" : "D_" + std::to_string(n);
}

/// The map with what the group leaves unmatched (or, when it matches everything, what the closest miss
/// left), its centre and its axes.
plots::MapDrawing drawing_of(const Map& map, const MapSymmetry& s) {
  plots::MapDrawing d;
  const auto ring = [&](const Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) d.segments.emplace_back(r[i], r[(i + 1) % r.size()]);
  };
  for (const MapElement& e : map.elements) {
    if (e.kind == MapElement::Kind::Point) d.points.push_back(e.vertices.front());
    if (e.kind == MapElement::Kind::Polyline)
      for (std::size_t i = 0; i + 1 < e.vertices.size(); ++i) d.segments.emplace_back(e.vertices[i], e.vertices[i + 1]);
    if (e.kind == MapElement::Kind::Polygon) {
      ring(e.polygon.outer);
      for (const Ring& h : e.polygon.holes) ring(h);
    }
  }
  for (const ElementMatch& e : s.element_matches)
    for (const Mismatch& m : e.mismatches) d.unmatched.emplace_back(m.center, m.extent_m);
  std::string missed;
  if (d.unmatched.empty() && !s.nearest_misses.empty()) {
    const NearestMiss& m = s.nearest_misses.front();
    for (const Mismatch& r : m.mismatches) d.unmatched.emplace_back(r.center, r.extent_m);
    missed = m.kind == NearestMiss::Kind::rotation ? "; red: what order " + std::to_string(m.order) + " misses"
                                                   : "; red: what a missed mirror misses";
  }
  if (s.group.order() > 1) d.center = s.group.center();
  if (!s.group.mirror_axes().empty()) d.axis_point = s.group.mirror_axes().front().point;
  for (const auto& a : s.group.mirror_axes()) d.axis_angles.push_back(a.angle);
  d.title = map.source + ": " + group_name(s) + missed;
  return d;
}

void print_human(const std::string& path, const MapSymmetry& s, bool default_tolerance, double coverage,
                 bool grid, std::ostream& out) {
  const SymmetryGroupd& g = s.group;
  out << std::fixed << std::setprecision(4);
  out << "map:            " << path << " (" << s.elements << " elements)\n";
  out << "tolerance:      " << s.tolerance << " m" << (default_tolerance ? " (default)" : "") << "\n";
  out << "symmetry group: " << group_name(s) << "\n";
  out << "rotation order: " << g.order() << (s.continuous ? " (capped: continuous symmetry)" : "") << "\n";
  if (g.order() > 1) {
    out << "centre:         (" << g.center().x() << ", " << g.center().y() << ")\n";
    out << "rotations:      ";
    for (int m = 0; m < g.order(); ++m) out << (m ? ", " : "") << std::setprecision(2) << degrees(2 * pi_v<double> * m / g.order()) << "°";
    out << std::setprecision(4) << "\n";
  }
  out << "mirror axes:    " << g.mirror_axes().size() << "\n";
  for (const auto& a : g.mirror_axes())
    out << "  through (" << a.point.x() << ", " << a.point.y() << ") at " << std::setprecision(3) << degrees(a.angle)
        << "°" << std::setprecision(4) << "\n";
  // What the residual is: the Hausdorff distance, or under --coverage F its F-quantile; for a grid
  // measured between occupied cells.
  std::ostringstream measure;
  if (coverage < 1) measure << std::fixed << std::setprecision(0) << 100 * coverage << " % quantile of the distances";
  else measure << "Hausdorff distance";
  if (grid) measure << " between occupied cells";
  out << "residual:       " << s.residual << " m (largest " << measure.str() << " over the symmetries found)\n";
  if (s.unknown_fraction > 0)
    out << "unknown:        " << std::setprecision(1) << 100 * s.unknown_fraction << std::setprecision(4)
        << " % of the map misses onto unknown cells under some symmetry (excused: neither confirmed nor refuted)\n";
  if (s.nearest_miss)
    out << "nearest miss:   order " << s.nearest_miss->order << " rejected with residual " << s.nearest_miss->residual
        << " m > tolerance\n";
  // A region most elements leave unmatched (a desk) is one line, with how many elements leave it.
  std::vector<std::pair<Mismatch, int>> regions;
  for (const ElementMatch& e : s.element_matches)
    for (const Mismatch& m : e.mismatches) {
      const auto same = std::find_if(regions.begin(), regions.end(), [&](const auto& r) {
        return (r.first.center - m.center).norm() <= s.tolerance;
      });
      if (same == regions.end()) regions.emplace_back(m, 1);
      else ++same->second;
    }
  for (const auto& [m, elements] : regions)
    out << "unmatched:      " << std::setprecision(1) << 100 * m.fraction << " % of the map around (" << std::setprecision(2)
        << m.center.x() << ", " << m.center.y() << "), " << m.extent_m << " m across, by " << elements << " of "
        << s.element_matches.size() << " group elements\n"
        << std::setprecision(4);
  for (const NearestMiss& m : s.nearest_misses)
    if (m.kind == NearestMiss::Kind::mirror)
      out << "missed mirror:  at " << std::setprecision(3) << degrees(m.angle) << "° with residual " << std::setprecision(4)
          << m.residual << " m\n";
}

}  // namespace

std::function<int()> add_analyze_command(CLI::App& app) {
  auto opt = std::make_shared<AnalyzeOptions>();
  CLI::App* cmd = app.add_subcommand("analyze", "Find the symmetry group of a map: rotation order, centre, mirror axes");
  cmd->add_option("MAP", opt->map, "Map file: .wkt, .geojson/.json, or a ROS map_server .yaml with its image")
      ->required();
  cmd->add_option("--tolerance", opt->tolerance,
                  "Symmetry tolerance in metres: the largest allowed distance between the map and its image "
                  "under a symmetry (default: 0.5 % of the bounding-box diagonal, at least two grid cells)");
  cmd->add_option("--max-order", opt->max_order,
                  "Largest rotation order searched; finer symmetry is reported as continuous")
      ->capture_default_str();
  cmd->add_option("--coverage", opt->coverage,
                  "Partial symmetry: a group element holds when at least this fraction of the map lies within the "
                  "tolerance of its image; the unmatched parts are reported (1: every part must match)")
      ->capture_default_str();
  cmd->add_option("--min-blob", opt->min_blob,
                  "ROS grids: occupied blobs of fewer cells are speckle and dropped (1 keeps every cell)")
      ->capture_default_str();
  cmd->add_option("--plot", opt->plot,
                  "Also draw the map as PNG: matched geometry green, unmatched regions red, the centre and the "
                  "mirror axes blue");
  cmd->add_flag("--json", opt->json, "Print one JSON object instead of the human-readable report");
  return [opt, cmd]() {
    GridReadParams grid;
    grid.min_blob_cells = opt->min_blob;
    const Map map = load_map(opt->map, grid);
    AnalyzeParams params;
    const bool user_tolerance = cmd->count("--tolerance") > 0;
    if (user_tolerance) params.tolerance = opt->tolerance;
    params.max_order = opt->max_order;
    params.coverage = opt->coverage;
    const MapSymmetry s = analyze(map, params);
    if (!opt->plot.empty()) plots::write_png(opt->plot, plots::plot_map_symmetry(drawing_of(map, s)));
    if (opt->json) {
      nlohmann::json j = to_json(s);
      j["speckle"] = {{"blobs", map.speckle_blobs}, {"cells", map.speckle_cells}};
      std::cout << j.dump() << "\n";
    } else {
      print_human(opt->map, s, !user_tolerance, params.coverage, map.occupied.has_value(), std::cout);
      if (map.speckle_blobs > 0)
        std::cout << "speckle:        " << map.speckle_blobs << " blobs (" << map.speckle_cells
                  << " cells) smaller than " << opt->min_blob << " cells dropped\n";
    }
    return static_cast<int>(kOk);
  };
}

}  // namespace reorient::cli
