// SymmetryGroup per-call costs against the raw Eigen arithmetic they wrap.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include "reorient/symmetry/symmetry_group.hpp"

namespace {

using reorient::Pose2d;
using reorient::SymmetryGroupd;

/// The m-th twin of a pose through SymmetryGroup (validated Pose2 construction, wrapped heading).
void BM_Reflection(benchmark::State& state) {
  const SymmetryGroupd g(static_cast<int>(state.range(0)), Eigen::Vector2d(0.3, -0.2));
  Pose2d p(1.0, 2.0, 0.5);
  int m = 1;
  for (auto _ : state) {
    p = g.apply(m, p);
    m = g.compose(m, 1);
    benchmark::DoNotOptimize(p);
  }
}
/// Floor: one 2×2 rotation about a centre and a heading add, no checks, no wrapping.
void BM_ReflectionBaseline(benchmark::State& state) {
  const Eigen::Vector2d c(0.3, -0.2);
  Eigen::Vector2d t(1.0, 2.0);
  double th = 0.5;
  const double a = 2 * M_PI / static_cast<double>(state.range(0));
  const Eigen::Rotation2Dd r(a);
  for (auto _ : state) {
    t = r * (t - c) + c;
    th += a;
    benchmark::DoNotOptimize(t);
    benchmark::DoNotOptimize(th);
  }
}
BENCHMARK(BM_Reflection)->Arg(2)->Arg(6);
BENCHMARK(BM_ReflectionBaseline)->Arg(2)->Arg(6);

/// The orbit-nearest element (n pose-metric evaluations), the inner loop of cluster assignment.
void BM_ClosestElement(benchmark::State& state) {
  const SymmetryGroupd g(static_cast<int>(state.range(0)), Eigen::Vector2d::Zero());
  const Pose2d p(1.0, 2.0, 0.5), q(-1.1, -1.9, -2.6);
  for (auto _ : state) benchmark::DoNotOptimize(g.closest_element(p, q));
}
/// Floor: n squared distances between precomputed poses.
void BM_ClosestElementBaseline(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<Eigen::Vector3d> orbit(static_cast<std::size_t>(n), Eigen::Vector3d(1, 2, 0.5));
  const Eigen::Vector3d q(-1.1, -1.9, -2.6);
  for (auto _ : state) {
    int best = 0;
    double bd = 1e300;
    for (int m = 0; m < n; ++m) {
      const double d = (orbit[static_cast<std::size_t>(m)] - q).squaredNorm();
      if (d < bd) { bd = d; best = m; }
    }
    benchmark::DoNotOptimize(best);
  }
}
BENCHMARK(BM_ClosestElement)->Arg(2)->Arg(6);
BENCHMARK(BM_ClosestElementBaseline)->Arg(2)->Arg(6);

}  // namespace
