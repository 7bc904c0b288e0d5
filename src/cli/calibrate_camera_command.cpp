// `reorient calibrate camera STREAM [--body-turn] [--json] [--out mount.yaml]`: the camera's yaw, pitch and
// roll in the head and the neck height from the line pixels a stream recorded in its training phase
// (calibration::calibrate_camera; docs/calibration.md, "The camera on the head").
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "reorient/calibration/camera_calibration.hpp"
#include "reorient/config/robot_config.hpp"
#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/trials/simulate.hpp"
#include "reorient/trials/stream.hpp"

namespace reorient::cli {

namespace {

struct CalibrateCameraOptions {
  std::string stream;
  std::string out;
  bool body_turn{false};
  bool no_search{false};
  std::optional<double> tilt_sigma;
  std::optional<double> neck_sigma;
  std::optional<double> shift_sigma;
  bool json{false};
};

constexpr double kDeg = 180.0 / pi_v<double>;

/// The offsets under the keys of simulate's truth.json (degrees, metres).
nlohmann::json offsets_json(const calibration::MountOffsets& o) {
  return nlohmann::json::parse(trials::camera_offsets_json(o));
}

/// The `mount` section of a robot configuration (loadable with --config), its standard deviations as
/// comments.
void write_mount_yaml(const std::string& path, const std::string& stream, const calibration::CameraCalibration& c) {
  std::ofstream f(path);
  if (!f) throw InputError("calibrate camera: cannot write '" + path + "'");
  f << "# The camera's mount calibrated from " << stream << " (reorient calibrate camera; docs/calibration.md):\n"
    << std::setprecision(3) << "# standard deviations: camera_yaw " << c.std.yaw * kDeg << " deg, camera_pitch "
    << c.std.pitch * kDeg << " deg, camera_roll " << c.std.roll * kDeg << " deg, neck_height "
    << c.std.neck_height * 1000 << " mm; " << c.frames_used << " frames, " << c.points_used << " line pixels, RMS "
    << c.rms_px << " px\n"
    << "mount:\n"
    << section_to_yaml(c.mount, 2);
  if (!f) throw InputError("calibrate camera: writing '" + path + "' failed");
}

}  // namespace

std::function<int()> add_calibrate_camera_command(CLI::App& calibrate) {
  auto opt = std::make_shared<CalibrateCameraOptions>();
  CLI::App* cmd = calibrate.add_subcommand(
      "camera", "Estimate the camera's yaw, pitch and roll in the head and the neck height from the field-line "
                "pixels STREAM recorded in its training phase (docs/calibration.md)");
  cmd->add_option("STREAM", opt->stream, "Recorded stream file (the stream.bin of `reorient simulate`)")->required();
  cmd->add_flag("--body-turn", opt->body_turn,
                "Give every frame its own small turn of the body (a walking training: sway, heading error)");
  cmd->add_option("--tilt-sigma", opt->tilt_sigma,
                  "With --body-turn: the prior's standard deviation of each frame's pitch and roll [rad] "
                  "(BodyTurnParams::tilt_sigma)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--body-shift", opt->shift_sigma,
                  "Give every frame its own shift on the ground under a prior of this standard deviation [m] per "
                  "axis (a walking training: the localization's position error; BodyShiftParams)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--neck-sigma", opt->neck_sigma,
                  "Hold the neck height to the nominal one under a prior of this standard deviation [m] (a walking "
                  "training, whose stance trades the neck height for the pitch)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-search", opt->no_search,
                "Start the solve at the nominal mount instead of the best point of a grid over yaw and pitch "
                "(CameraCalibrationParams::initial_search)");
  cmd->add_option("--out", opt->out, "Write the calibrated `mount` section of a robot configuration here");
  cmd->add_flag("--json", opt->json, "Print one JSON object instead of the human-readable report");
  return [opt]() {
    std::ifstream in(opt->stream, std::ios::binary);
    if (!in) throw InputError("calibrate camera: cannot open '" + opt->stream + "'");
    const trials::Stream stream = trials::read_stream(in, opt->stream);
    if (!stream.camera || stream.lines.empty())
      throw InputError("calibrate camera: '" + opt->stream +
                       "' holds no line observations (0 frames with line pixels; record them with `reorient "
                       "simulate` on the SPL field)");
    if (stream.camera->lines.empty())
      throw InputError("calibrate camera: '" + opt->stream + "' names no field lines the pixels lie on");
    calibration::CameraCalibrationParams params;
    if (opt->tilt_sigma && !opt->body_turn)
      throw InputError("calibrate camera: --tilt-sigma needs --body-turn (it is the body turns' prior)");
    if (opt->body_turn) params.body_turn.emplace();
    if (opt->tilt_sigma) params.body_turn->tilt_sigma = *opt->tilt_sigma;
    if (opt->shift_sigma) params.body_shift = calibration::BodyShiftParams{*opt->shift_sigma};
    if (opt->no_search) params.initial_search.reset();
    if (opt->neck_sigma) params.neck_height_prior = calibration::NeckHeightPrior{*opt->neck_sigma};
    calibration::CameraCalibration c;
    try {
      c = calibration::calibrate_camera(stream.lines, stream.camera->lines, stream.camera->mount,
                                        stream.camera->camera, params);
    } catch (const calibration::CalibrationError& e) {
      std::cerr << "reorient: calibrate camera: " << opt->stream << ": " << e.what() << "\n";
      return static_cast<int>(kFailure);
    }
    if (!opt->out.empty()) write_mount_yaml(opt->out, opt->stream, c);
    if (opt->json) {
      nlohmann::json j = offsets_json(c.offsets);
      j["std"] = offsets_json(c.std);
      j["frames_used"] = c.frames_used;
      j["frames"] = stream.lines.size();
      j["points_used"] = c.points_used;
      j["rms_px"] = c.rms_px;
      j["summary"] = c.summary;
      j["stream"] = opt->stream;
      std::cout << j.dump() << "\n";
      return static_cast<int>(kOk);
    }
    std::cout << std::fixed << std::setprecision(3) << "stream " << opt->stream << ": " << c.frames_used << " of "
              << stream.lines.size() << " frames, " << c.points_used << " line pixels, RMS " << c.rms_px << " px\n"
              << "camera yaw   " << c.offsets.yaw * kDeg << "° ± " << c.std.yaw * kDeg << "°\n"
              << "camera pitch " << c.offsets.pitch * kDeg << "° ± " << c.std.pitch * kDeg << "°\n"
              << "camera roll  " << c.offsets.roll * kDeg << "° ± " << c.std.roll * kDeg << "°\n"
              << "neck height  " << c.offsets.neck_height * 1000 << " mm ± " << c.std.neck_height * 1000 << " mm"
              << "  (offsets from the recorded nominal mount)\n";
    if (!opt->out.empty()) std::cout << "mount written to " << opt->out << "\n";
    return static_cast<int>(kOk);
  };
}

}  // namespace reorient::cli
