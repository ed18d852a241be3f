#pragma once

// A console reporter that also prints, after the run, each benchmark's time as a ratio against a
// named baseline measured in the same run (so targets are checked as ratios, not absolute times).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace gridfuse::bench {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  /// `pairs`: (benchmark name, baseline name, target ratio or 0 for none).
  struct Pair {
    std::string name, baseline;
    double target = 0;
    const char* meaning = "time / baseline time";
  };
  explicit RatioReporter(std::vector<Pair> pairs) : pairs_(std::move(pairs)) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration || r.aggregate_name == "median") {
        times_[r.run_name.function_name + (r.run_name.args.empty() ? "" : "/" + r.run_name.args)] =
            r.GetAdjustedRealTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\n%-48s %-36s %9s %8s\n", "benchmark", "baseline", "ratio", "target");
    int missed = 0;
    for (const Pair& p : pairs_) {
      const auto a = times_.find(p.name), b = times_.find(p.baseline);
      if (a == times_.end() || b == times_.end()) continue;
      const double ratio = a->second / b->second;
      const bool ok = p.target <= 0 || ratio <= p.target;
      missed += !ok;
      std::printf("%-48s %-36s %9.3f %8s %s\n", p.name.c_str(), p.baseline.c_str(), ratio,
                  p.target > 0 ? ("<= " + std::to_string(p.target).substr(0, 4)).c_str() : "-",
                  p.target > 0 ? (ok ? "met" : "MISSED") : "");
    }
    std::printf("(ratio = %s; %d target(s) missed)\n", pairs_.empty() ? "" : pairs_.front().meaning,
                missed);
  }

 private:
  std::vector<Pair> pairs_;
  std::map<std::string, double> times_;
};

/// Runs the registered benchmarks with `reporter`. Unless the command line says otherwise, each
/// benchmark is repeated 9 times with the repetitions of all benchmarks randomly interleaved, so a
/// ratio's two medians are sampled across the same stretch of a noisy machine.
inline int runWithRatios(int argc, char** argv, RatioReporter& reporter) {
  std::vector<char*> args{argv[0]};
  std::string defaults[] = {"--benchmark_repetitions=9",
                            "--benchmark_enable_random_interleaving=true",
                            "--benchmark_report_aggregates_only=true"};
  for (std::string& d : defaults) args.push_back(d.data());
  args.insert(args.end(), argv + 1, argv + argc);  // later flags win
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace gridfuse::bench
