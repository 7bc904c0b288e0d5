// One step of the reference MCL on the SPL field with a field-line percept of 60 points (3 cm noise), at
// 1000 and 5000 particles (BM_MclLineStep), against the step's likelihood evaluations alone
// (BM_MclLineStepBaseline: N evaluations of the same percept): what prediction, weighting, resampling,
// injection and the estimate add on top of the sensor model. BM_MclGridLineStep is the same step with the
// sensor model's line_distance_grid component (2 cm cells), against the exact step and against its own
// likelihoods (BM_MclGridLineStepBaseline). BM_MclCameraDeviationLineStep adds the camera_deviation
// component (the frame weighed at 13 pitches, docs/localization.md) to the gridded step, against it.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "reorient/belief/mcl/monte_carlo_localization.hpp"
#include "reorient/belief/mcl/odometry_motion_model.hpp"
#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/belief/mcl/spl_sensor_model.hpp"
#include "reorient/world/spl_field.hpp"
#include "baselines.hpp"
#include "line_percept.hpp"

namespace {

using namespace reorient;
using reorient::bench::kTruth;
using reorient::bench::line_percept;
using Mcl = MonteCarloLocalization<double, OdometryMotionModel<double>, SplSensorModel<double>>;

const bench::NamedBaseline kGridAgainstExact("BM_MclGridLineStep", "BM_MclLineStep");
const bench::NamedBaseline kGridAgainstItsLikelihoods("BM_MclGridLineStep", "BM_MclGridLineStepBaseline");
const bench::NamedBaseline kDeviationAgainstGrid("BM_MclCameraDeviationLineStep", "BM_MclGridLineStep");

void line_step(benchmark::State& state, const SplSensorParams<double>& sensor) {
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  const SplPercepts<double> z = line_percept(field);
  MclParams<double> params;
  params.particle_count = static_cast<std::size_t>(state.range(0));
  Mcl mcl(OdometryMotionModel<double>(), SplSensorModel<double>(field, sensor), field.symmetry_group(), params);
  std::mt19937 rng(2);
  mcl.initialize_around(kTruth, 0.3, 0.1, rng);
  for (auto _ : state) {
    mcl.step(Pose2d(0.01, 0.0, 0.0), z, rng);
    benchmark::DoNotOptimize(mcl.estimate());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_MclLineStep(benchmark::State& state) { line_step(state, {}); }
BENCHMARK(BM_MclLineStep)->Arg(1000)->Arg(5000)->Unit(benchmark::kMicrosecond);

void BM_MclGridLineStep(benchmark::State& state) {
  SplSensorParams<double> sensor;
  sensor.line_distance_grid.emplace();
  line_step(state, sensor);
}
BENCHMARK(BM_MclGridLineStep)->Arg(1000)->Arg(5000)->Unit(benchmark::kMicrosecond);

void BM_MclCameraDeviationLineStep(benchmark::State& state) {
  SplSensorParams<double> sensor;
  sensor.line_distance_grid.emplace();
  sensor.camera_deviation.emplace();
  line_step(state, sensor);
}
BENCHMARK(BM_MclCameraDeviationLineStep)->Arg(1000)->Arg(5000)->Unit(benchmark::kMicrosecond);

void line_likelihoods(benchmark::State& state, const SplSensorParams<double>& sensor_params) {
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  const SplPercepts<double> z = line_percept(field);
  const SplSensorModel<double> sensor(field, sensor_params);
  // The poses the step weighs: the filter's particles after a few steps from the same start.
  MclParams<double> params;
  params.particle_count = static_cast<std::size_t>(state.range(0));
  Mcl mcl(OdometryMotionModel<double>(), sensor, field.symmetry_group(), params);
  std::mt19937 rng(2);
  mcl.initialize_around(kTruth, 0.3, 0.1, rng);
  for (int k = 0; k < 10; ++k) mcl.step(Pose2d(0.01, 0.0, 0.0), z, rng);
  std::vector<Pose2d> poses;
  for (const auto& p : mcl.particles()) poses.push_back(p.pose);
  std::vector<double> ll(poses.size());
  for (auto _ : state) {
    sensor.log_likelihoods(poses.size(), [&](std::size_t i) -> const Pose2d& { return poses[i]; }, z, ll.data());
    benchmark::DoNotOptimize(ll.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
void BM_MclLineStepBaseline(benchmark::State& state) { line_likelihoods(state, {}); }
BENCHMARK(BM_MclLineStepBaseline)->Arg(1000)->Arg(5000)->Unit(benchmark::kMicrosecond);

void BM_MclGridLineStepBaseline(benchmark::State& state) {
  SplSensorParams<double> sensor;
  sensor.line_distance_grid.emplace();
  line_likelihoods(state, sensor);
}
BENCHMARK(BM_MclGridLineStepBaseline)->Arg(1000)->Arg(5000)->Unit(benchmark::kMicrosecond);

}  // namespace
