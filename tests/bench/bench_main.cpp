// reorient_bench: Google Benchmark suite. After the usual table it prints, for every benchmark that names
// a baseline (see baseline_of), the ratio of its time to the baseline's time measured in the same run —
// ratios travel between machines, absolute times do not.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "baselines.hpp"

namespace {

/// "BM_Orbit/12" → {"BM_OrbitBaseline/12"}: every benchmark X has its floor in XBaseline with the same
/// args, unless it names others (baselines.hpp).
std::vector<std::string> baselines_of(const std::string& name) {
  const auto slash = name.find('/');
  const std::string head = name.substr(0, slash), tail = slash == std::string::npos ? "" : name.substr(slash);
  const auto [first, last] = reorient::bench::named_baselines().equal_range(head);
  if (first == last) return {head + "Baseline" + tail};
  std::vector<std::string> out;
  for (auto it = first; it != last; ++it) out.push_back(it->second + tail);
  return out;
}

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (!r.error_occurred && r.run_type == Run::RT_Iteration) times_[r.benchmark_name()] = r.GetAdjustedCPUTime();
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nratios to the baseline measured in this run (CPU time):\n");
    for (const auto& [name, t] : times_) {
      if (name.find("Baseline") != std::string::npos) continue;
      for (const std::string& baseline : baselines_of(name)) {
        const auto base = times_.find(baseline);
        if (base == times_.end() || base->second <= 0) continue;
        std::printf("  %-40s %8.2f x %s\n", name.c_str(), t / base->second, base->first.c_str());
      }
    }
  }

 private:
  std::map<std::string, double> times_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
