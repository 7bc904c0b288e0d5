// The whole per-frame cost of ReorientingLocalization on the SPL field (docs/wiring.md, "Timing per
// frame"): one cycle — MCL step with 300 particles, perception of a 320 × 240 YUYV frame, room-awareness,
// controller — against the MCL step alone with the same percepts (BM_LocalizationCycle vs
// BM_LocalizationCycleBaseline). Frames are rendered once beforehand; the benchmark is the robot side.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/behaviour/reorienting_localization.hpp"
#include "reorient/belief/mcl/monte_carlo_localization.hpp"
#include "reorient/belief/mcl/odometry_motion_model.hpp"
#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/belief/mcl/spl_sensor_model.hpp"
#include "reorient/sim/renderer.hpp"
#include "reorient/sim/spl_percept_simulator.hpp"
#include "reorient/vision/opencv_image.hpp"

namespace {

using namespace reorient;
using Mcl = MonteCarloLocalization<double, OdometryMotionModel<double>, SplSensorModel<double>>;

struct Frames {
  std::vector<cv::Mat> yuyv;
  std::vector<double> yaw;
  std::vector<SplPercepts<double>> percepts;
};

const Pose2d kTruth(-1.5, -2.0, 1.5707963267948966);

const Frames& frames() {
  static const Frames f = [] {
    Frames out;
    const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
    const sim::World world(field, sim::Room::generate(field, 1));
    const auto cam = PinholeCamerad::nao_v4(320, 240);
    std::mt19937 rng(1);
    for (int k = 0; k < 16; ++k) {
      const double yaw = 1.5 * std::sin(2 * pi_v<double> * k / 16.0);
      out.yaw.push_back(yaw);
      out.yuyv.push_back(sim::to_yuyv(sim::render(world, kTruth, yaw, 0.0, cam, CameraMount<double>{}, {}, k)));
      SplPercepts<double> z;
      simulate_percepts(field, kTruth, PerceptNoise<double>{}, rng, z, yaw);
      out.percepts.push_back(z);
    }
    return out;
  }();
  return f;
}

Mcl make_mcl(std::mt19937& rng) {
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  Mcl mcl(OdometryMotionModel<double>(), SplSensorModel<double>(field), field.symmetry_group());
  mcl.initialize_around(kTruth, 0.05, 0.03, rng);
  return mcl;
}

void BM_LocalizationCycleBaseline(benchmark::State& state) {
  const Frames& f = frames();
  std::mt19937 rng(2);
  Mcl mcl = make_mcl(rng);
  std::size_t k = 0;
  for (auto _ : state) {
    mcl.step(Pose2d(), f.percepts[k % f.percepts.size()], rng);
    benchmark::DoNotOptimize(mcl.estimate());
    ++k;
  }
}
BENCHMARK(BM_LocalizationCycleBaseline)->Unit(benchmark::kMicrosecond);

void BM_LocalizationCycle(benchmark::State& state) {
  const Frames& f = frames();
  std::mt19937 rng(2);
  ReorientingLocalization<Mcl> robot(make_mcl(rng), PinholeCamerad::nao_v4(320, 240));
  // Train first, so that the measured cycles run the full path (evidence, controller).
  for (int k = 0; k < 200; ++k) {
    LocalizationFrame<double> in;
    const std::size_t i = static_cast<std::size_t>(k) % f.yuyv.size();
    in.image = view_of(f.yuyv[i], PixelFormat::yuyv);
    in.head_yaw = f.yaw[i];
    in.time = 0.1 * k;
    in.pose_trusted = true;
    robot.cycle(in, f.percepts[i], rng);
  }
  std::size_t k = 200;
  for (auto _ : state) {
    LocalizationFrame<double> in;
    const std::size_t i = k % f.yuyv.size();
    in.image = view_of(f.yuyv[i], PixelFormat::yuyv);
    in.head_yaw = f.yaw[i];
    in.time = 0.1 * static_cast<double>(k);
    benchmark::DoNotOptimize(robot.cycle(in, f.percepts[i], rng).decision);
    ++k;
  }
}
BENCHMARK(BM_LocalizationCycle)->Unit(benchmark::kMicrosecond);

}  // namespace
