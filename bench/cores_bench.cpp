// What handing data from one core to the other costs on this machine now: a session on two
// threads hands every cycle's local grids, mask, plan and fused grids between its cores, and a
// shared machine's two vCPUs are sometimes far apart. Three measures, the writer pinned to the
// first and the reader to the second core the process may use (needs two):
//   RewriteReadHere       overwrite a local grid's 640 KB that the same core read in between
//   RewriteReadElsewhere  the same, the other core having read it in between
//   LineRoundTrip         one cache line to the other core and back (time per round trip)
// The ratio of the first two is the cost of a hand-over; bench/replay_timing.sh prints these
// next to the replay's times, so each of its runs says which state the machine was in.
//   build/bench/gridfuse_cores_bench   (9 interleaved repetitions by default)
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "ratio_reporter.hpp"

namespace gridfuse::bench {
namespace {

constexpr std::size_t kBufferInts = 400 * 400;  // a 400 × 400 local grid of 32-bit cells

// The first two CPUs this process may run on.
std::optional<std::pair<int, int>> twoCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return std::nullopt;
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE && cpus.size() < 2; ++c) {
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  }
  if (cpus.size() < 2) return std::nullopt;
  return std::pair{cpus[0], cpus[1]};
}

void pinTo(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

// Restores the calling thread's CPUs when it goes.
class PinnedScope {
 public:
  explicit PinnedScope(int cpu) {
    CPU_ZERO(&saved_);
    pthread_getaffinity_np(pthread_self(), sizeof saved_, &saved_);
    pinTo(cpu);
  }
  PinnedScope(const PinnedScope&) = delete;
  PinnedScope& operator=(const PinnedScope&) = delete;
  ~PinnedScope() { pthread_setaffinity_np(pthread_self(), sizeof saved_, &saved_); }

 private:
  cpu_set_t saved_;
};

std::int64_t readAll(const std::vector<std::int32_t>& buffer) {
  std::int64_t sum = 0;
  for (std::size_t i = 0; i < buffer.size(); i += 16) sum += buffer[i];  // one read per line
  return sum;
}

// Each iteration's time is the overwrite alone; the read in between is on this core (`elsewhere`
// false) or on the other, handed over and back through a flag.
void rewrite(benchmark::State& state, bool elsewhere) {
  const auto cpus = twoCpus();
  if (!cpus) {
    state.SkipWithError("needs two CPUs");
    return;
  }
  const PinnedScope pinned(cpus->first);
  std::vector<std::int32_t> buffer(kBufferInts, 0);
  std::atomic<int> turn{0};  // 1: the reader's turn, 2: stop
  std::int64_t sum = 0;
  std::thread reader;
  if (elsewhere) {
    reader = std::thread([&, cpu = cpus->second] {
      pinTo(cpu);
      while (true) {
        int t = 0;
        while ((t = turn.load(std::memory_order_acquire)) == 0) {
        }
        if (t == 2) return;
        sum += readAll(buffer);
        turn.store(0, std::memory_order_release);
      }
    });
  }
  int value = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    std::memset(buffer.data(), ++value & 1, buffer.size() * sizeof(std::int32_t));
    state.SetIterationTime(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (elsewhere) {
      turn.store(1, std::memory_order_release);
      while (turn.load(std::memory_order_acquire) != 0) {
      }
    } else {
      sum += readAll(buffer);
    }
  }
  if (elsewhere) {
    turn.store(2, std::memory_order_release);
    reader.join();
  }
  benchmark::DoNotOptimize(sum);
}

void RewriteReadHere(benchmark::State& state) { rewrite(state, false); }
void RewriteReadElsewhere(benchmark::State& state) { rewrite(state, true); }

// One iteration: this core writes an odd number into a line, the other answers with the next.
void LineRoundTrip(benchmark::State& state) {
  const auto cpus = twoCpus();
  if (!cpus) {
    state.SkipWithError("needs two CPUs");
    return;
  }
  const PinnedScope pinned(cpus->first);
  alignas(64) std::atomic<std::int64_t> line{0};
  std::atomic<bool> stop{false};
  std::thread other([&, cpu = cpus->second] {
    pinTo(cpu);
    std::int64_t seen = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      const std::int64_t v = line.load(std::memory_order_acquire);
      if (v != seen && (v & 1) == 1) {
        line.store(v + 1, std::memory_order_release);
        seen = v + 1;
      }
    }
  });
  std::int64_t v = 0;
  for (auto _ : state) {
    line.store(++v, std::memory_order_release);  // odd: the other's turn
    ++v;
    while (line.load(std::memory_order_acquire) != v) {
    }
  }
  stop.store(true);
  other.join();
}

BENCHMARK(RewriteReadHere)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(RewriteReadElsewhere)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(LineRoundTrip)->Unit(benchmark::kNanosecond)->UseRealTime();

}  // namespace
}  // namespace gridfuse::bench

int main(int argc, char** argv) {
  gridfuse::bench::RatioReporter reporter(
      {{"RewriteReadElsewhere", "RewriteReadHere", 0.0,
        "overwrite after the other core read / after this core read (640 KB)"}});
  return gridfuse::bench::runWithRatios(argc, argv, reporter);
}
