// Reorientation commands on N particles against the raw loops they perform.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "reorient/belief/reorientation.hpp"

namespace {

using namespace reorient;

std::vector<Particlef> belief(int count) {
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0.0f, 0.2f);
  std::vector<Particlef> out;
  for (int i = 0; i < count; ++i) {
    const float side = i % 5 == 0 ? -1.0f : 1.0f;  // a fifth of the belief on the twin
    out.push_back({Pose2f(side * (2.0f + n(rng)), side * (1.0f + n(rng)), (side > 0 ? 0.3f : 0.3f - pi_v<float>) + n(rng)),
                   1.0f / static_cast<float>(count)});
  }
  return out;
}

void BM_SplitByReflection(benchmark::State& state) {
  const SymmetryGroupf field(2, Eigen::Vector2f::Zero());
  const auto b = belief(static_cast<int>(state.range(0)));
  const Pose2f estimate(2.0f, 1.0f, 0.3f);
  for (auto _ : state) benchmark::DoNotOptimize(split_by_twin(b, field, estimate));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
/// Floor: for each particle, squared distances to the two twins of the estimate, precomputed, on raw floats.
void BM_SplitByReflectionBaseline(benchmark::State& state) {
  const auto b = belief(static_cast<int>(state.range(0)));
  std::vector<float> x, y, t;
  for (const auto& p : b) {
    x.push_back(p.pose.x());
    y.push_back(p.pose.y());
    t.push_back(p.pose.heading());
  }
  const float tw[2][3] = {{2.0f, 1.0f, 0.3f}, {-2.0f, -1.0f, 0.3f - pi_v<float>}};
  for (auto _ : state) {
    std::vector<int> split(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      float best = 1e30f;
      for (int m = 0; m < 2; ++m) {
        const float dth = wrap_angle(t[i] - tw[m][2]);
        const float d = (x[i] - tw[m][0]) * (x[i] - tw[m][0]) + (y[i] - tw[m][1]) * (y[i] - tw[m][1]) + dth * dth;
        if (d < best) {
          best = d;
          split[i] = m;
        }
      }
    }
    benchmark::DoNotOptimize(split.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SplitByReflection)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK(BM_SplitByReflectionBaseline)->Arg(100)->Arg(1000)->Arg(10000);

void BM_Flip(benchmark::State& state) {
  const SymmetryGroupf field(2, Eigen::Vector2f::Zero());
  auto b = belief(static_cast<int>(state.range(0)));
  const std::vector<int> split(b.size(), 0);
  for (auto _ : state) {
    flip(b, field, 1, split, 0);
    benchmark::DoNotOptimize(b.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
/// Floor: negate x and y and add π to the heading of every particle, no checks.
void BM_FlipBaseline(benchmark::State& state) {
  auto b = belief(static_cast<int>(state.range(0)));
  std::vector<float> x, y, t;
  for (const auto& p : b) {
    x.push_back(p.pose.x());
    y.push_back(p.pose.y());
    t.push_back(p.pose.heading());
  }
  for (auto _ : state) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] = -x[i];
      y[i] = -y[i];
      t[i] = wrap_angle(t[i] + pi_v<float>);
    }
    benchmark::DoNotOptimize(x.data());
    benchmark::DoNotOptimize(t.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Flip)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK(BM_FlipBaseline)->Arg(100)->Arg(1000)->Arg(10000);

}  // namespace
