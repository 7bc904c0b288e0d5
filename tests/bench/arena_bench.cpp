// The hexagonal arena (docs/simulator.md, docs/localization.md): a 160 × 120 arena frame against the SPL
// field frame rendered in the same run (BM_RenderArena vs BM_RenderArenaBaseline), and one landmark MCL
// cycle with 300 particles against the same cycle's likelihood evaluations alone
// (BM_LandmarkMclStep vs BM_LandmarkMclStepBaseline: predict, update, resampling and injection on top
// of the 300 log_likelihood calls).
#include <benchmark/benchmark.h>

#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "belief/landmark_arena.hpp"
#include "reorient/belief/mcl/landmark_sensor_model.hpp"
#include "reorient/belief/mcl/monte_carlo_localization.hpp"
#include "reorient/belief/mcl/odometry_motion_model.hpp"
#include "reorient/map/readers.hpp"
#include "reorient/sim/arena_map.hpp"
#include "reorient/sim/landmark_percept_simulator.hpp"
#include "reorient/sim/renderer.hpp"

namespace {

using namespace reorient;

const sim::RenderParams kParams{};
const CameraMount<double> kMount{};

void BM_RenderArenaBaseline(benchmark::State& state) {
  const SplFieldModel<double> field;
  const sim::World w(field, sim::Room::generate(field, 7));
  const auto cam = PinholeCamerad::nao_v4(160, 120);
  std::uint32_t k = 0;
  for (auto _ : state) {
    cv::Mat img = sim::render(w, Pose2d(-1.5, -0.5, 0.4), 0.3 * std::sin(0.1 * k), 0.1, cam, kMount, kParams, k);
    benchmark::DoNotOptimize(img.data);
    ++k;
  }
}
BENCHMARK(BM_RenderArenaBaseline)->Unit(benchmark::kMicrosecond);

void BM_RenderArena(benchmark::State& state) {
  const auto a =
      sim::arena_geometry(load_map(std::string(REORIENT_SOURCE_DIR) + "/examples/maps/hexagon_arena.geojson"));
  const auto w = sim::World::arena(a, sim::Room::generate(a.half_extent(), a.center(), 7));
  const auto cam = PinholeCamerad::nao_v4(160, 120);
  std::uint32_t k = 0;
  for (auto _ : state) {
    cv::Mat img = sim::render(w, Pose2d(2.0, 1.0, 2.0), 0.3 * std::sin(0.1 * k), 0.1, cam, kMount, kParams, k);
    benchmark::DoNotOptimize(img.data);
    ++k;
  }
}
BENCHMARK(BM_RenderArena)->Unit(benchmark::kMicrosecond);

using LandmarkMcl = MonteCarloLocalization<double, OdometryMotionModel<double>, LandmarkSensorModel<double>>;

/// A filter of 300 particles around a pose and a few frames of percepts seen from it.
struct MclRig {
  SymmetryGroupd group = testing::arena_group();
  LandmarkMcl mcl{OdometryMotionModel<double>(), LandmarkSensorModel<double>(testing::exact_arena(group)), group};
  Pose2d truth{2.5, 2.0, 1.0};
  std::vector<LandmarkPercepts<double>> frames;
  std::mt19937 rng{3};

  MclRig() {
    mcl.initialize_around(truth, 0.1, 0.1, rng);
    for (int k = 0; k < 16; ++k)
      frames.push_back(simulate_landmark_percepts(mcl.sensor_model().map(), truth, LandmarkNoise<double>(), rng,
                                                  std::sin(0.4 * k)));
    const Pose2d e = truth;
    mcl.set_injection_hook([this, e](const Pose2d& p) -> std::optional<int> { return group.closest_element(p, e); });
  }
};

void BM_LandmarkMclStepBaseline(benchmark::State& state) {
  MclRig rig;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& z = rig.frames[k++ % rig.frames.size()];
    double s = 0;
    for (const auto& p : rig.mcl.particles()) s += rig.mcl.sensor_model().log_likelihood(p.pose, z);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_LandmarkMclStepBaseline)->Unit(benchmark::kMicrosecond);

void BM_LandmarkMclStep(benchmark::State& state) {
  MclRig rig;
  std::size_t k = 0;
  const Pose2d still(0, 0, 0);
  for (auto _ : state) {
    const auto st = rig.mcl.step(still, rig.frames[k++ % rig.frames.size()], rig.rng);
    benchmark::DoNotOptimize(st.update.effective_sample_size);
  }
}
BENCHMARK(BM_LandmarkMclStep)->Unit(benchmark::kMicrosecond);

}  // namespace
