// `reorient calibrate cylinder STREAM [--json] [--out cylinder.yaml]`: the histogram cylinder's radius,
// height band and wall offset from the training views a stream recorded (calibration::calibrate_cylinder;
// docs/calibration.md, "The cylinder").
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "reorient/calibration/cylinder_calibration.hpp"
#include "reorient/config/robot_config.hpp"
#include "reorient/error.hpp"
#include "reorient/trials/stream.hpp"

namespace reorient::cli {

namespace {

struct CalibrateCylinderOptions {
  std::string stream;
  std::string out;
  bool json{false};
  bool fixed_band{false}, centred{false};
  std::vector<double> elevation_band;
};

/// A robot configuration holding only the fitted `room_awareness.cylinder` (loadable with --config; the
/// rest keeps its defaults or the file it is merged with), the fit's figures as comments.
void write_cylinder_yaml(const std::string& path, const std::string& stream, const calibration::CylinderCalibration& c) {
  std::ostringstream text;
  text << "# The histogram cylinder calibrated from " << stream
       << " (reorient calibrate cylinder; docs/calibration.md):\n"
       << std::setprecision(4) << "# tile spread (mean SSD) " << c.before.mean << " -> " << c.after.mean
       << ", median " << c.before.median << " -> " << c.after.median << " over " << c.after.tiles << " tiles; "
       << c.frames_used << " frames from " << c.places << " places\n";
  if (c.std) {
    text << "# standard deviations: radius " << c.std->radius << " m";
    if (c.std->z_min) text << ", z_min " << *c.std->z_min << " m, z_max " << *c.std->z_max << " m";
    if (c.std->wall_offset)
      text << ", wall_offset [" << c.std->wall_offset->x() << ", " << c.std->wall_offset->y() << "] m";
    text << "\n";
  } else {
    text << "# " << c.std_note << "\n";
  }
  text << "room_awareness:\n  cylinder:\n" << section_to_yaml(c.cylinder, 4);
  const RobotConfig back = parse_robot_config(text.str(), path);
  if (section_to_yaml(back.room_awareness.cylinder) != section_to_yaml(c.cylinder))
    throw InputError("calibrate cylinder: the section written to '" + path + "' does not read back");
  std::ofstream f(path);
  if (!f) throw InputError("calibrate cylinder: cannot write '" + path + "'");
  f << text.str();
  if (!f) throw InputError("calibrate cylinder: writing '" + path + "' failed");
}

nlohmann::json spread_json(const calibration::TileSpread& s) {
  return {{"mean", s.mean}, {"median", s.median}, {"tiles", s.tiles}, {"views", s.views}};
}

}  // namespace

std::function<int()> add_calibrate_cylinder_command(CLI::App& calibrate) {
  auto opt = std::make_shared<CalibrateCylinderOptions>();
  CLI::App* cmd = calibrate.add_subcommand(
      "cylinder", "Fit the histogram cylinder's radius, height band and wall offset to the hall, from the views "
                  "STREAM recorded in a walking training phase (docs/calibration.md)");
  cmd->add_option("STREAM", opt->stream, "Recorded stream file (the stream.bin of `reorient simulate`)")->required();
  cmd->add_flag("--fixed-band", opt->fixed_band, "Keep the recorded height band; fit the radius and offset only");
  cmd->add_flag("--centred", opt->centred, "Keep the walls centred on the symmetry centre (no wall offset)");
  cmd->add_option("--elevation-band", opt->elevation_band,
                  "MIN MAX [rad]: judge the radius and wall offset on tiles cut between these elevations from each "
                  "view's camera, then the band on the wall's tiles (for a walking robot's tilting camera; docs/calibration.md)")
      ->expected(2);
  cmd->add_option("--out", opt->out,
                  "Write the fitted `room_awareness.cylinder` section of a robot configuration here");
  cmd->add_flag("--json", opt->json, "Print one JSON object instead of the human-readable report");
  return [opt]() {
    std::ifstream in(opt->stream, std::ios::binary);
    if (!in) throw InputError("calibrate cylinder: cannot open '" + opt->stream + "'");
    const trials::Stream stream = trials::read_stream(in, opt->stream);
    if (!stream.camera || stream.views.empty())
      throw InputError("calibrate cylinder: '" + opt->stream +
                       "' holds no training views (0 frames with an image; record them with `reorient simulate`)");
    if (stream.segments.empty())
      throw InputError("calibrate cylinder: '" + opt->stream + "' holds no segment, so no cylinder to start from");
    const CylinderParams<double>& initial = stream.segments.front().params.cylinder;
    calibration::CylinderCalibrationParams params;
    params.fit_band = !opt->fixed_band;
    params.fit_offset = !opt->centred;
    if (!opt->elevation_band.empty())
      params.elevation_band =
          calibration::CylinderCalibrationParams::ElevationBand{opt->elevation_band[0], opt->elevation_band[1]};
    calibration::CylinderCalibration c;
    try {
      c = calibration::calibrate_cylinder(stream.views, stream.camera->camera, stream.camera->mount, initial, params);
    } catch (const calibration::CalibrationError& e) {
      std::cerr << "reorient: calibrate cylinder: " << opt->stream << ": " << e.what() << "\n";
      return static_cast<int>(kFailure);
    }
    if (!opt->out.empty()) write_cylinder_yaml(opt->out, opt->stream, c);
    if (opt->json) {
      nlohmann::json j{{"radius", c.cylinder.radius},
                       {"z_min", c.cylinder.z_min},
                       {"z_max", c.cylinder.z_max},
                       {"wall_offset", {c.cylinder.wall_offset.x(), c.cylinder.wall_offset.y()}},
                       {"initial", {{"radius", initial.radius},
                                    {"z_min", initial.z_min},
                                    {"z_max", initial.z_max},
                                    {"wall_offset", {initial.wall_offset.x(), initial.wall_offset.y()}}}},
                       {"ssd_before", spread_json(c.before)},
                       {"ssd_after", spread_json(c.after)},
                       {"frames_used", c.frames_used},
                       {"frames", stream.views.size()},
                       {"places", c.places},
                       {"tiles_used", c.tiles_used},
                       {"grid_radius", c.grid_radius},
                       {"summary", c.summary},
                       {"stream", opt->stream}};
      if (c.std) {
        nlohmann::json s{{"radius", c.std->radius}};
        if (c.std->z_min) s["z_min"] = *c.std->z_min, s["z_max"] = *c.std->z_max;
        if (c.std->wall_offset) s["wall_offset"] = {c.std->wall_offset->x(), c.std->wall_offset->y()};
        j["std"] = s;
      } else {
        j["std"] = nullptr;
        j["std_note"] = c.std_note;
      }
      std::cout << j.dump() << "\n";
      return static_cast<int>(kOk);
    }
    std::cout << std::fixed << std::setprecision(3) << "stream " << opt->stream << ": " << c.frames_used << " of "
              << stream.views.size() << " views from " << c.places << " places, " << c.tiles_used << " tiles\n"
              << "radius      " << initial.radius << " m -> " << c.cylinder.radius << " m";
    if (c.std) std::cout << " ± " << c.std->radius << " m";
    std::cout << "\nband        [" << initial.z_min << ", " << initial.z_max << "] m -> [" << c.cylinder.z_min << ", "
              << c.cylinder.z_max << "] m\n"
              << "wall offset (" << c.cylinder.wall_offset.x() << ", " << c.cylinder.wall_offset.y() << ") m\n"
              << std::setprecision(4) << "tile spread mean SSD " << c.before.mean << " -> " << c.after.mean
              << ", median " << c.before.median << " -> " << c.after.median << "\n";
    if (!c.std) std::cout << c.std_note << "\n";
    if (!opt->out.empty()) std::cout << "cylinder written to " << opt->out << "\n";
    return static_cast<int>(kOk);
  };
}

}  // namespace reorient::cli
