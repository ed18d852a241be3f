// Fusion algorithms per cycle for 7 logical sensors, on the thesis grid (28 x 48) and on
// 1000 x 1000 cells, next to a STREAM-style copy of the same input bytes in the same run.
//   taskset -c 1 build/bench/gridfuse_fusion_bench   (9 interleaved repetitions by default)
#include <cstring>
#include <random>

#include "adpwa.hpp"
#include "afl.hpp"
#include "evidential.hpp"
#include "log_odds.hpp"
#include "plugin_test_support.hpp"
#include "ratio_reporter.hpp"
#include "vote.hpp"

namespace gridfuse::bench {
namespace {

const std::vector<std::string> kSensors{"US1", "US2", "CAM1", "CAM2", "CAM3", "LASER1", "LASER2"};

GridGeometry geometry(int side) {
  return side == 28 ? GridGeometry::centred(140, 240, 5) : GridGeometry(side, side, 5, {0, -2500});
}

std::vector<Grid> inputs(const GridGeometry& g) {
  std::mt19937 rng(2007);  // fixed seed
  std::vector<Grid> in;
  for (std::size_t k = 0; k < kSensors.size(); ++k) {
    Grid x(g);
    for (long c = 0; c < g.cells(); ++c)
      // Evidence grids like the lab's: a fifth occupied (counts up to 39), the rest half free
      // (beams, cone interiors, floor) and half unknown.
      x.data()(c) = rng() % 5 == 0 ? static_cast<int>(rng() % 40) : (rng() % 2 ? kFree : kUnknown);
    in.push_back(x);
  }
  return in;
}

template <typename Plugin, typename InfoFn>
void fuseBench(benchmark::State& state, InfoFn info, const std::string& params,
               bool layers = true) {
  const GridGeometry g = geometry(static_cast<int>(state.range(0)));
  const std::vector<Grid> in = inputs(g);
  Plugin p;
  p.configure(testing::contextFor(g, kSensors), testing::paramsFrom(info().params, params));
  int cycle = 0;
  for (auto _ : state) {
    FusionOutput out = p.fuse({cycle++, in, {}, {}, layers});
    benchmark::DoNotOptimize(out.fused.data().data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(kSensors.size()) *
                          g.cells() * 4);
}

// Baseline: copy the seven input grids (the bytes every algorithm must read) into a buffer.
void copyBench(benchmark::State& state) {
  const GridGeometry g = geometry(static_cast<int>(state.range(0)));
  const std::vector<Grid> in = inputs(g);
  std::vector<std::int32_t> dst(static_cast<std::size_t>(g.cells()) * in.size());
  for (auto _ : state) {
    for (std::size_t k = 0; k < in.size(); ++k) {
      std::memcpy(dst.data() + k * static_cast<std::size_t>(g.cells()), in[k].data().data(),
                  static_cast<std::size_t>(g.cells()) * 4);
    }
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(in.size()) * g.cells() *
                          4);
}

const char* kAfl =
    "{initial: {US1: {tt: 0.85, ff: 0.90}, US2: {tt: 0.78, ff: 0.91}, CAM1: {tt: 0.80, ff: 0.70}, "
    "CAM2: {tt: 0.60, ff: 0.90}, CAM3: {tt: 0.88, ff: 0.91}, LASER1: {tt: 0.92, ff: 0.95}, "
    "LASER2: {tt: 0.93, ff: 0.95}}}";
const std::string kW =
    "initial_weights: {US1: 0.3, US2: 0.3, CAM1: 0.1, CAM2: 0.1, CAM3: 0.1, LASER1: 1.0, LASER2: "
    "1.0}";

void Copy(benchmark::State& s) { copyBench(s); }
void Or(benchmark::State& s) { fuseBench<plugins::Vote>(s, plugins::voteInfo, "{min_votes: 1}"); }
void Most(benchmark::State& s) {
  fuseBench<plugins::Vote>(s, plugins::voteInfo, "{min_votes: majority}");
}
void Afl(benchmark::State& s) { fuseBench<plugins::Afl>(s, plugins::aflInfo, kAfl); }
void AdpWA1(benchmark::State& s) {
  fuseBench<plugins::AdpWa>(s, plugins::adpwaInfo, "{" + kW + "}");
}
void AdpWA2(benchmark::State& s) {
  fuseBench<plugins::AdpWa>(s, plugins::adpwaInfo, "{performance_measure: type2, " + kW + "}");
}
void AdpWA3(benchmark::State& s) {
  fuseBench<plugins::AdpWa>(s, plugins::adpwaInfo, "{enhancement: true, " + kW + "}");
}
// The enhancement pass alone (algorithms.md §6.4) over the seven inputs, into reused grids.
void Enhance(benchmark::State& state) {
  const GridGeometry g = geometry(static_cast<int>(state.range(0)));
  const std::vector<Grid> in = inputs(g);
  std::vector<Grid> out(in.size(), Grid(g));
  for (auto _ : state) {
    for (std::size_t k = 0; k < in.size(); ++k) plugins::enhanceInto(in[k], out[k]);
    benchmark::DoNotOptimize(out.back().data().data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(in.size()) * g.cells() *
                          4);
}
void LogOdds(benchmark::State& s) { fuseBench<plugins::LogOdds>(s, plugins::logOddsInfo, "{}"); }
// The decision alone, as an accumulating instance computes it (no local layer).
void LogOddsNoLayer(benchmark::State& s) {
  fuseBench<plugins::LogOdds>(s, plugins::logOddsInfo, "{}", false);
}
void Evidential(benchmark::State& s) {
  fuseBench<plugins::Evidential>(s, plugins::evidentialInfo, "{rule: dempster}");
}
void EvidentialPcr6(benchmark::State& s) {
  fuseBench<plugins::Evidential>(s, plugins::evidentialInfo, "{rule: pcr6}");
}

BENCHMARK(Copy)->Arg(28)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(Or)->Arg(28)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(Most)->Arg(28)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(Afl)->Arg(28)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(AdpWA1)->Arg(28)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(AdpWA2)->Arg(28)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(AdpWA3)->Arg(28)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(Enhance)->Arg(28)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(LogOdds)->Arg(28)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(LogOddsNoLayer)->Arg(28)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(Evidential)->Arg(28)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(EvidentialPcr6)->Arg(28)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gridfuse::bench

int main(int argc, char** argv) {
  using P = gridfuse::bench::RatioReporter::Pair;
  std::vector<P> pairs;
  for (const char* name : {"Or", "Most", "Afl", "AdpWA1", "AdpWA2", "AdpWA3", "Enhance", "LogOdds",
                           "LogOddsNoLayer", "Evidential", "EvidentialPcr6"}) {
    const std::string n = name;
    const double target = n == "Or" || n == "Most" || n == "AdpWA1" || n == "AdpWA2" ? 2.0
                          : n == "Enhance"                                           ? 3.0
                                                                                     : 0.0;
    pairs.push_back({n + "/1000", "Copy/1000", target, "fusion time / copy time"});
    pairs.push_back({n + "/28", "Copy/28", 0.0, "fusion time / copy time"});
  }
  gridfuse::bench::RatioReporter reporter(pairs);
  return gridfuse::bench::runWithRatios(argc, argv, reporter);
}
