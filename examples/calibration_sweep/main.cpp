// The camera calibration on simulated head sweeps: for each seed, offsets of the camera's yaw, pitch and
// roll drawn in ±3° and of the neck height in ±10 mm; a NAO standing at the sideline sweeps its head ±90°
// in 8 s at 10 Hz, its vision reporting line pixels (1 px noise, 5 % false points, at most 60 a frame,
// sim::line_pixels); calibrate_camera estimates the offsets. Prints the RMS errors over the seeds as JSON
// (docs/calibration.md).
//
//   reorient_calibration_sweep [--seeds N] [--frames F] [--noise PX] [--false-fraction F] [--width W]
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "reorient/calibration/camera_calibration.hpp"
#include "reorient/sim/line_pixels.hpp"
#include "reorient/sim/random_draws.hpp"
#include "reorient/sim/true_camera.hpp"

using namespace reorient;

int main(int argc, char** argv) {
  int seeds = 50, frames = 200, width = 160;
  sim::LinePixelParams lp;
  CLI::App app{"The camera calibration on simulated head sweeps (docs/calibration.md)"};
  app.add_option("--seeds", seeds, "Sweeps, each with its own offsets")->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_option("--frames", frames, "Frames per sweep (10 Hz)")->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_option("--noise", lp.noise_px, "Line pixel noise, px")->capture_default_str();
  app.add_option("--false-fraction", lp.false_fraction, "False line pixels per true one")->capture_default_str();
  app.add_option("--width", width, "Image width (4:3)")->check(CLI::Range(16, 1280))->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const double deg = pi_v<double> / 180;
    const SplFieldModel<double> field;
    const auto lines = calibration::field_line_segments(field);
    const PinholeCamerad camera = PinholeCamerad::nao_v4(width, width * 3 / 4);
    double se[4] = {0, 0, 0, 0}, sd[4] = {0, 0, 0, 0};
    for (int s = 0; s < seeds; ++s) {
      std::mt19937 rng(static_cast<std::uint32_t>(1000 + s));
      sim::CameraOffsets o;
      o.yaw = (6 * sim::unit(rng) - 3) * deg;
      o.pitch = (6 * sim::unit(rng) - 3) * deg;
      o.roll = (6 * sim::unit(rng) - 3) * deg;
      o.neck_height = 0.02 * sim::unit(rng) - 0.01;
      std::vector<calibration::LineObservationFrame> sweep;
      for (int k = 0; k < frames; ++k) {
        calibration::LineObservationFrame f;
        f.pose = Pose2d(-1.5, -2.0, pi_v<double> / 2);
        f.head_yaw = (pi_v<double> / 2) * std::sin(2 * pi_v<double> * (k / 10.0) / 8.0);
        f.pixels = sim::line_pixels(lines, f.pose, sim::true_extrinsics(CameraMount<double>{}, o, {}, f.head_yaw, 0.0),
                                    camera, lp, rng);
        sweep.push_back(std::move(f));
      }
      const auto c = calibration::calibrate_camera(sweep, lines, CameraMount<double>{}, camera);
      const double e[4] = {c.offsets.yaw - o.yaw, c.offsets.pitch - o.pitch, c.offsets.roll - o.roll,
                           c.offsets.neck_height - o.neck_height};
      const double st[4] = {c.std.yaw, c.std.pitch, c.std.roll, c.std.neck_height};
      for (int k = 0; k < 4; ++k) se[k] += e[k] * e[k], sd[k] += st[k];
      std::cerr << "\rsweeps " << s + 1 << " / " << seeds << std::flush;
    }
    std::cerr << "\n";
    const auto rms = [&](int k, double unit) { return std::sqrt(se[k] / seeds) / unit; };
    const auto mean_std = [&](int k, double unit) { return sd[k] / seeds / unit; };
    std::cout << nlohmann::json{{"seeds", seeds},
                                {"frames", frames},
                                {"rms_error", {{"camera_yaw_deg", rms(0, deg)}, {"camera_pitch_deg", rms(1, deg)},
                                               {"camera_roll_deg", rms(2, deg)}, {"neck_height_m", rms(3, 1.0)}}},
                                {"mean_std", {{"camera_yaw_deg", mean_std(0, deg)}, {"camera_pitch_deg", mean_std(1, deg)},
                                              {"camera_roll_deg", mean_std(2, deg)}, {"neck_height_m", mean_std(3, 1.0)}}}}
                     .dump()
              << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "reorient_calibration_sweep: " << e.what() << "\n";
    return 2;
  }
}
