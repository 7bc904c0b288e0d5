// The cylinder calibration in generated halls (walls 2–4 m beyond the carpet, each wall on its own): for each
// hall seed a walking training's views — `--places` places drawn on the thesis' 6 m × 4 m field, at each a
// full turn of the body in `--per-place` steps with the head swept ±60° — fit the cylinder; the tile spread
// (mean SSD of a tile's histograms to their mean, eq. 3.21) is then measured on views from other places
// the fit did not see, with r = 4 m and with the fitted cylinder. Prints one JSON object per hall and the
// means over the halls (docs/calibration.md, "The cylinder").
//
//   reorient_cylinder_fit [--seeds N] [--first-seed S] [--places P] [--per-place K] [--width W] [--people N]
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "reorient/calibration/cylinder_calibration.hpp"
#include "reorient/sim/random_draws.hpp"
#include "reorient/sim/renderer.hpp"

using namespace reorient;

namespace {

/// Views of a walk: `places` places drawn uniformly on the field inside 0.3 m of its lines, at each a full
/// turn of the body in `per_place` steps, the head at a drawn yaw in ±60°. `people` people stand at drawn
/// places beside the field for the whole walk (0: an empty hall).
std::vector<calibration::ViewFrame> walk(const sim::World& world, int places, int per_place, int people,
                                         const PinholeCamerad& camera, std::mt19937& rng) {
  const double pi = pi_v<double>;
  const double hx = world.field.half_length() - 0.3, hy = world.field.half_width() - 0.3;
  std::vector<sim::Person> crowd;
  for (int k = 0; k < people; ++k) {
    sim::Person p;
    const double side = sim::unit(rng) < 0.5 ? -1 : 1;
    p.center = Eigen::Vector2d((2 * sim::unit(rng) - 1) * (hx + 0.3), side * (hy + 0.3 + 0.6 + sim::unit(rng)));
    p.trousers = sim::Bgr{90, 60, 40};
    p.shirt = sim::Bgr{255 * sim::unit(rng), 255 * sim::unit(rng), 255 * sim::unit(rng)};
    p.head = sim::Bgr{120, 150, 190};
    crowd.push_back(p);
  }
  std::vector<calibration::ViewFrame> out;
  for (int p = 0; p < places; ++p) {
    const double x = (2 * sim::unit(rng) - 1) * hx, y = (2 * sim::unit(rng) - 1) * hy;
    const double start = 2 * pi * sim::unit(rng);
    for (int k = 0; k < per_place; ++k) {
      const Pose2d pose(x, y, start + 2 * pi * k / per_place);
      const double head_yaw = (2 * sim::unit(rng) - 1) * pi / 3;
      const cv::Mat yuyv = sim::to_yuyv(sim::render(world, pose, head_yaw, 0.0, camera, CameraMount<double>{},
                                                    sim::RenderParams{}, static_cast<std::uint32_t>(rng()), crowd));
      out.push_back(calibration::view_frame(pose, head_yaw, 0.0, yuyv.cols, yuyv.rows, yuyv.data));
    }
  }
  return out;
}

/// m, the distance from the field centre to the hall's walls averaged over the polar angle, and its range.
nlohmann::json wall_distances(const sim::Room& room) {
  double sum = 0, lo = 1e9, hi = 0;
  const int n = 3600;
  for (int k = 0; k < n; ++k) {
    const double t = room.distance_to_wall(Eigen::Vector2d::Zero(), 2 * pi_v<double> * (k + 0.5) / n);
    sum += t;
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  return {{"mean", sum / n}, {"min", lo}, {"max", hi}};
}

nlohmann::json spread_json(const calibration::TileSpread& s) {
  return {{"mean", s.mean}, {"median", s.median}, {"tiles", s.tiles}, {"views", s.views}};
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 10, first = 1, places = 5, per_place = 16, width = 160, people = 0;
  CLI::App app{"The cylinder calibration in generated halls (docs/calibration.md)"};
  app.add_option("--seeds", seeds, "Halls")->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_option("--first-seed", first, "Room seed of the first hall")->capture_default_str();
  app.add_option("--places", places, "Places of the training walk (and of the held-out walk)")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--per-place", per_place, "Views per place")->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--width", width, "Image width (4:3)")->check(CLI::Range(16, 1280))->capture_default_str();
  app.add_option("--people", people, "People standing beside the field")->check(CLI::Range(0, 100))->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const SplFieldModel<double> field;
    const PinholeCamerad camera = PinholeCamerad::nao_v4(width, width * 3 / 4);
    const calibration::CylinderCalibrationParams params;
    double fit_before = 0, fit_after = 0, held_before = 0, held_after = 0, held_median_before = 0,
           held_median_after = 0;
    int fitted = 0;
    nlohmann::json halls = nlohmann::json::array();
    for (int s = 0; s < seeds; ++s) {
      const auto seed = static_cast<std::uint32_t>(first + s);
      const sim::Room room = sim::Room::generate(field, seed);
      const sim::World world(field, room);
      std::mt19937 rng(seed * 7919u + 17u);
      const auto train = walk(world, places, per_place, people, camera, rng);
      const auto held = walk(world, places, per_place, people, camera, rng);
      nlohmann::json j{{"room_seed", seed},
                       {"hall", {{"x", {room.x_min(), room.x_max()}}, {"y", {room.y_min(), room.y_max()}},
                                 {"center", {room.center().x(), room.center().y()}}}},
                       {"wall_distance", wall_distances(room)}};
      try {
        const auto c = calibration::calibrate_cylinder(train, camera, CameraMount<double>{}, {}, params);
        const auto hb = calibration::tile_spread(held, camera, CameraMount<double>{}, {}, params.perception);
        const auto ha = calibration::tile_spread(held, camera, CameraMount<double>{}, c.cylinder, params.perception);
        j["fit"] = {{"radius", c.cylinder.radius},
                    {"grid_radius", c.grid_radius},
                    {"z_min", c.cylinder.z_min},
                    {"z_max", c.cylinder.z_max},
                    {"wall_offset", {c.cylinder.wall_offset.x(), c.cylinder.wall_offset.y()}},
                    {"std_radius", c.std ? nlohmann::json(c.std->radius) : nlohmann::json(nullptr)},
                    {"frames_used", c.frames_used},
                    {"tiles_used", c.tiles_used},
                    {"summary", c.summary}};
        j["ssd_training"] = {{"before", spread_json(c.before)}, {"after", spread_json(c.after)}};
        j["ssd_held_out"] = {{"before", spread_json(hb)}, {"after", spread_json(ha)}};
        fit_before += c.before.mean;
        fit_after += c.after.mean;
        held_before += hb.mean;
        held_after += ha.mean;
        held_median_before += hb.median;
        held_median_after += ha.median;
        ++fitted;
      } catch (const calibration::CalibrationError& e) {
        j["refused"] = e.what();
      }
      std::cout << j.dump() << "\n";
      halls.push_back(j);
    }
    const double n = std::max(1, fitted);
    std::cout << nlohmann::json{{"halls", seeds},
                                {"fitted", fitted},
                                {"ssd_training_mean", {{"before", fit_before / n}, {"after", fit_after / n}}},
                                {"ssd_held_out_mean", {{"before", held_before / n}, {"after", held_after / n}}},
                                {"ssd_held_out_median", {{"before", held_median_before / n},
                                                         {"after", held_median_after / n}}}}
                     .dump()
              << "\n";
  } catch (const std::exception& e) {
    std::cerr << "reorient_cylinder_fit: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
