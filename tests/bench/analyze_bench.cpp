// analyze() on growing maps against an O(N log N) floor: sorting the map's N vertices by angle.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "map_builders.hpp"
#include "reorient/map/analyze.hpp"
#include "reorient/map/readers.hpp"
#include "warehouse_grid.hpp"

namespace {

using namespace reorient;

/// A 6-fold map with N elements, 20 m across: replicated random wedges of points and 5 cm segments (a
/// finely digitised map: the element count grows, the drawn length per element does not).
Map six_fold_map(int elements) {
  testing::WedgeSpec spec;
  spec.n = 6;
  spec.seed = 7;
  spec.points = std::max(1, elements / 12);
  spec.segments = std::max(1, elements / 12);
  spec.labels = 3;
  spec.radius = 10;
  spec.segment_length = 0.05;
  return testing::replicated_wedge(spec);
}

void BM_Analyze(benchmark::State& state) {
  const Map map = six_fold_map(static_cast<int>(state.range(0)));
  AnalyzeParams params;
  params.tolerance = 0.01;
  for (auto _ : state) {
    const MapSymmetry s = analyze(map, params);
    if (s.group.order() != 6) state.SkipWithError("wrong order");
    benchmark::DoNotOptimize(s);
  }
  state.SetComplexityN(state.range(0));
}
void BM_AnalyzeBaseline(benchmark::State& state) {
  const Map map = six_fold_map(static_cast<int>(state.range(0)));
  std::vector<double> angles;
  for (const MapElement& e : map.elements)
    for (const auto& v : e.vertices) angles.push_back(std::atan2(v.y(), v.x()));
  for (auto _ : state) {
    std::vector<double> a = angles;
    std::sort(a.begin(), a.end());
    benchmark::DoNotOptimize(a.data());
  }
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_Analyze)->RangeMultiplier(10)->Range(100, 100000)->Unit(benchmark::kMillisecond)->Complexity();
BENCHMARK(BM_AnalyzeBaseline)->RangeMultiplier(10)->Range(100, 100000)->Unit(benchmark::kMillisecond)->Complexity();

/// The warehouse grid (argument 0: plain racks, 1: shelving with bays) written once per process.
std::string warehouse_yaml(bool dense) {
  static std::string paths[2];
  std::string& path = paths[dense ? 1 : 0];
  if (path.empty()) {
    testing::WarehouseGrid spec;
    spec.dense = dense;
    path = testing::write_warehouse(spec, std::filesystem::temp_directory_path() / "reorient_bench_maps",
                                    dense ? "warehouse_dense" : "warehouse");
  }
  return path;
}

/// `reorient analyze --tolerance 0.1` on the 4000 × 4000 warehouse, reading included: C_2, no mirror.
void BM_AnalyzeGrid(benchmark::State& state) {
  const std::string yaml = warehouse_yaml(state.range(0) != 0);
  AnalyzeParams params;
  params.tolerance = 0.1;
  for (auto _ : state) {
    const MapSymmetry s = analyze(read_ros_grid(yaml), params);
    if (s.group.order() != 2 || !s.group.mirror_axes().empty()) state.SkipWithError("wrong group");
    benchmark::DoNotOptimize(s);
  }
}
/// Reading the same grid alone: decoding the image and tracing its contours.
void BM_AnalyzeGridBaseline(benchmark::State& state) {
  const std::string yaml = warehouse_yaml(state.range(0) != 0);
  for (auto _ : state) {
    const Map map = read_ros_grid(yaml);
    benchmark::DoNotOptimize(map.elements.data());
  }
}
BENCHMARK(BM_AnalyzeGrid)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_AnalyzeGridBaseline)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
