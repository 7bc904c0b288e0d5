#pragma once
// Baselines named explicitly, for benchmarks whose floor is not their own XBaseline (bench_main.cpp): a
// peer's step measured against the reference MCL's in the same run.

#include <map>
#include <string>

namespace reorient::bench {

/// Benchmark name (without its arguments) → the names of its baselines (one ratio printed per baseline).
inline std::multimap<std::string, std::string>& named_baselines() {
  static std::multimap<std::string, std::string> m;
  return m;
}

/// Registers `baseline` as a baseline of `benchmark` (a namespace-scope constant in the benchmark's file).
struct NamedBaseline {
  NamedBaseline(const std::string& benchmark, const std::string& baseline) {
    named_baselines().emplace(benchmark, baseline);
  }
};

}  // namespace reorient::bench
