// BM_MrptLineStep: one step of MRPT's CMonteCarloLocalization2D with the 60-point field-line percept of
// BM_MclLineStep (tests/bench/line_percept.hpp), at 1000 and 5000 particles. reorient_peer_bench runs both
// and prints MRPT's time over the reference MCL's, exact, with the line distance grid, and with the grid
// and camera_deviation as ours.yaml has them (the named baselines): docs/experiments.md.
#include <benchmark/benchmark.h>

#include "baselines.hpp"
#include "line_percept.hpp"
#include "mrpt_localization.hpp"

namespace {

using namespace reorient;

const bench::NamedBaseline kAgainstReference("BM_MrptLineStep", "BM_MclLineStep");
const bench::NamedBaseline kAgainstGrid("BM_MrptLineStep", "BM_MclGridLineStep");
const bench::NamedBaseline kAgainstOurs("BM_MrptLineStep", "BM_MclCameraDeviationLineStep");

void BM_MrptLineStep(benchmark::State& state) {
  const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
  const SplPercepts<double> z = bench::line_percept(field);
  peers::MrptLocalizationParams p;
  p.particles = static_cast<std::size_t>(state.range(0));
  peers::MrptLocalization mcl(peers::field_line_grid(field, p), p, 2);
  mcl.initialize_around({bench::kTruth}, 0.3, 0.1);
  // The likelihood field fills its cache where it is asked: warm it as a running filter has.
  for (int k = 0; k < 10; ++k) mcl.step(Pose2d(0.01, 0.0, 0.0), z);
  for (auto _ : state) {
    mcl.step(Pose2d(0.01, 0.0, 0.0), z);
    benchmark::DoNotOptimize(mcl.estimate());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_MrptLineStep)->Arg(1000)->Arg(5000)->Unit(benchmark::kMicrosecond);

}  // namespace
