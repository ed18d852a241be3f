// The session's task pool running batches the way a cycle does — two tasks of a few microseconds
// each, a little work on the caller between batches — with its waiting threads spinning before
// they sleep (`TaskPool::kSpin`, the default) against sleeping at once, in the same run. Needs
// two cores:
//   taskset -c 0,1 build/bench/gridfuse_pool_bench   (9 interleaved repetitions by default)
#include <chrono>
#include <cstddef>
#include <cstdint>

#include "gridfuse/session/task_pool.hpp"
#include "ratio_reporter.hpp"

namespace gridfuse::bench {
namespace {

// About `rounds` dependent multiply-adds: work the compiler cannot drop or shorten.
std::uint64_t work(std::uint64_t seed, int rounds) {
  std::uint64_t x = seed;
  for (int i = 0; i < rounds; ++i) x = x * 6364136223846793005ULL + 1442695040888963407ULL;
  return x;
}

constexpr int kBatches = 1000;
constexpr int kTaskRounds = 20000;    // a task: a few microseconds
constexpr int kCallerRounds = 20000;  // the caller's own work between two batches

void batches(benchmark::State& state, std::chrono::microseconds spin) {
  TaskPool pool(2, spin);
  std::uint64_t out[2] = {1, 2};
  for (auto _ : state) {
    for (int b = 0; b < kBatches; ++b) {
      pool.run(2, [&](std::size_t i) { out[i] = work(out[i], kTaskRounds); });
      out[0] = work(out[0], kCallerRounds);
    }
    benchmark::DoNotOptimize(out);
  }
}

void Spin(benchmark::State& state) { batches(state, TaskPool::kSpin); }
void Sleep(benchmark::State& state) { batches(state, std::chrono::microseconds(0)); }

BENCHMARK(Spin)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(Sleep)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace gridfuse::bench

int main(int argc, char** argv) {
  gridfuse::bench::RatioReporter reporter(
      {{"Spin", "Sleep", 0.0,
        "spinning pool time / sleeping pool time (1,000 batches of 2 tasks)"}});
  return gridfuse::bench::runWithRatios(argc, argv, reporter);
}
