// Building a rotated paste's plan (`PastePlan`) as the host does each cycle of a real-log replay,
// against the baseline stepping (`forEachPastedRun`, the pairs kept under the same mask) in the
// same run: a 400 x 400 local grid of 5 cm cells observed along 361 rays of up to 10 m, pasted
// into a 1600 x 1600 global map at 64 poses with seeded random headings.
//   taskset -c 1 build/bench/gridfuse_paste_bench   (9 interleaved repetitions by default)
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "gridfuse/grid/paste.hpp"
#include "ratio_reporter.hpp"

namespace gridfuse::bench {
namespace {

const GridGeometry kGlobal(1600, 1600, 5.0, {-4000.0, -4000.0});
const GridGeometry kLocal(400, 400, 5.0, {-1000.0, -1000.0});

// A laser's observed cells: each ray's cells from the robot out to its range (a seeded random
// 1-10 m), as a mask of one byte per local cell, and the window holding them.
struct Scan {
  std::vector<std::uint8_t> mask;
  CellWindow window;
};

Scan scan(std::mt19937& rng) {
  Scan s{std::vector<std::uint8_t>(static_cast<std::size_t>(kLocal.cells()), 0),
         {kLocal.rows(), 0, kLocal.cols(), 0}};
  std::uniform_real_distribution<double> range(100.0, 1000.0);
  for (int b = 0; b <= 360; ++b) {
    const double a = b * M_PI / 180.0, r = range(rng);
    for (double d = 0; d < r; d += 2.5) {
      const std::optional<Index> i = kLocal.indexOf({d * std::cos(a), d * std::sin(a)});
      if (!i) break;
      s.mask[static_cast<std::size_t>(i->row) * kLocal.cols() + i->col] = 1;
      s.window = s.window.united({i->row, i->row + 1, i->col, i->col + 1});
    }
  }
  return s;
}

struct Case {
  Pose2D pose;
  Scan scan;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> all = [] {
    std::mt19937 rng(2007);  // fixed seed
    std::uniform_real_distribution<double> yaw(-M_PI, M_PI), xy(-1500.0, 1500.0);
    std::vector<Case> c;
    for (int k = 0; k < 64; ++k) c.push_back({{xy(rng), xy(rng), yaw(rng), 0.0}, scan(rng)});
    return c;
  }();
  return all;
}

// What the host does: one plan per cycle, masked to the observed cells.
void Plan(benchmark::State& state) {
  long cells = 0;
  for (auto _ : state) {
    for (const Case& c : cases()) {
      const PastePlan plan(kGlobal, kLocal, c.pose, c.scan.window, c.scan.mask);
      cells += plan.size();
      benchmark::DoNotOptimize(cells);
    }
  }
  state.counters["cells/plan"] =
      static_cast<double>(cells) / static_cast<double>(state.iterations() * cases().size());
}

// Baseline: the same pairs from the generic stepping, kept under the same mask.
void Stepping(benchmark::State& state) {
  std::vector<long> global_cells;
  std::vector<std::int32_t> local_cells;
  for (auto _ : state) {
    for (const Case& c : cases()) {
      global_cells.clear();
      local_cells.clear();
      const std::uint8_t* const m = c.scan.mask.data();
      forEachPastedRun(kGlobal, kLocal, c.pose, c.scan.window,
                       [&](long g, const long* l, long count) {
                         for (long k = 0; k < count; ++k) {
                           if (m[l[k]] == 0) continue;
                           global_cells.push_back(g + k);
                           local_cells.push_back(static_cast<std::int32_t>(l[k]));
                         }
                       });
      benchmark::DoNotOptimize(global_cells.data());
    }
  }
}

BENCHMARK(Plan)->Unit(benchmark::kMillisecond);
BENCHMARK(Stepping)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gridfuse::bench

int main(int argc, char** argv) {
  gridfuse::bench::RatioReporter reporter(
      {{"Plan", "Stepping", 0.0, "plan time / baseline stepping time (64 rotated pastes)"}});
  return gridfuse::bench::runWithRatios(argc, argv, reporter);
}
