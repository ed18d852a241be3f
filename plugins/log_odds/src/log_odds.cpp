#include "log_odds.hpp"

#include <cstring>
#include <gridfuse/grid/simd.hpp>
#include <gridfuse/grid/tiles.hpp>
#include <gridfuse/plugin/api.hpp>

namespace gridfuse::plugins {

PluginInfo logOddsInfo() {
  constexpr double kEps = 1e-6;
  return {
      "log_odds",
      PluginKind::kFusion,
      "1.0.0",
      "Bayesian log-odds occupancy fusion with clamping (beyond the thesis)",
      {{"p_hit",
        ParamType::kNumber,
        "probability",
        "0.7",
        0.5 + kEps,
        1 - kEps,
        {},
        "P(occupied) when a sensor marks a cell (default for every sensor)"},
       {"p_miss",
        ParamType::kNumber,
        "probability",
        "0.4",
        kEps,
        0.5,
        {},
        "P(occupied) when a sensor leaves a cell empty (default for every sensor)"},
       {"clamp_min",
        ParamType::kNumber,
        "probability",
        "0.1192",
        kEps,
        0.5,
        {},
        "lower clamping bound"},
       {"clamp_max",
        ParamType::kNumber,
        "probability",
        "0.971",
        0.5,
        1 - kEps,
        {},
        "upper clamping bound"},
       {"threshold",
        ParamType::kNumber,
        "probability",
        "0.5",
        kEps,
        1 - kEps,
        {},
        "a fused cell is occupied when its probability exceeds this"},
       {"sensors",
        ParamType::kTable,
        "",
        "{}",
        std::nullopt,
        std::nullopt,
        {},
        "per logical sensor overrides: {NAME: {p_hit, p_miss, weight}} (weight 0..1, default 1)"},
       {"reliability",
        ParamType::kChoice,
        "",
        "fixed",
        std::nullopt,
        std::nullopt,
        {"fixed", "type1_um"},
        "weights fixed, or learnt online from each sensor's Type I UM against the fused map"}}};
}

void LogOdds::onConfigure(const Params& params) {
  lmin_ = static_cast<float>(logit(params.number("clamp_min")));
  lmax_ = static_cast<float>(logit(params.number("clamp_max")));
  lthreshold_ = static_cast<float>(logit(params.number("threshold")));
  online_ = params.text("reliability") == "type1_um";
  const ConfigNode table = params.node("sensors");
  table.expectMap(context().sensors);
  sensors_.clear();
  for (const std::string& name : context().sensors) {
    const ConfigNode e = table[name];
    double hit = params.number("p_hit"), miss = params.number("p_miss"), weight = 1.0;
    if (e.defined()) {
      e.expectMap({"p_hit", "p_miss", "weight"});
      hit = e.get<double>("p_hit", hit);
      miss = e.get<double>("p_miss", miss);
      weight = e.get<double>("weight", weight);
      if (!(hit > 0.5 && hit < 1)) e["p_hit"].fail("must be within (0.5, 1)");
      if (!(miss > 0 && miss <= 0.5)) e["p_miss"].fail("must be within (0, 0.5]");
      if (weight < 0 || weight > 1) e["weight"].fail("must be within [0, 1]");
    }
    sensors_.push_back(
        {static_cast<float>(logit(hit)), static_cast<float>(logit(miss)), SmoothedMeasure(weight)});
  }
}

namespace {

// One tile: per cell, the sensors' log-odds added in order with clamping after each (prior 0.5),
// then the threshold; 8 cells at a time with the sum in a register. Per cell the same float
// operations in the same order as one sensor after another, so the result does not depend on the
// lane count or the clone. Returns the number of occupied cells.
GRIDFUSE_SIMD_CLONES __attribute__((noinline)) long logOddsTile(
    const std::int32_t* const* __restrict__ grids, int n, long base, long m,
    const float* __restrict__ hit, const float* __restrict__ miss, float lmin, float lmax,
    float threshold, std::int32_t* __restrict__ out) {
  using simd::F8;
  using simd::I8;
  const I8 zero = {};
  const F8 lo = F8{} + lmin, hi = F8{} + lmax, thr = F8{} + threshold;
  I8 occupied = zero;
  long c = 0;
  for (; c + simd::kLanes <= m; c += simd::kLanes) {
    F8 l = {};
    for (int k = 0; k < n; ++k) {
      I8 x;
      std::memcpy(&x, grids[k] + base + c, sizeof x);
      const F8 v = l + (x > zero ? F8{} + hit[k] : F8{} + miss[k]);
      const F8 clamped_low = v < lo ? lo : v;   // std::max(v, lmin)
      l = hi < clamped_low ? hi : clamped_low;  // std::min(…, lmax)
    }
    const I8 o = -(l > thr);
    std::memcpy(out + c, &o, sizeof o);
    occupied += o;
  }
  long total = 0;
  for (int i = 0; i < simd::kLanes; ++i) total += occupied[i];
  for (; c < m; ++c) {
    float l = 0;
    for (int k = 0; k < n; ++k)
      l = std::min(std::max(l + (grids[k][base + c] > 0 ? hit[k] : miss[k]), lmin), lmax);
    out[c] = l > threshold ? 1 : 0;
    total += out[c];
  }
  return total;
}

}  // namespace

FusionOutput LogOdds::fuse(const FusionInput& input) {
  const std::vector<Grid>& grids = *input.grids;
  const std::size_t n = grids.size();
  std::vector<SensorReport> reports(n);
  std::vector<float> hit(n), miss(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float w = static_cast<float>(std::clamp(sensors_[i].reliability.value(), 0.0, 1.0));
    hit[i] = w * sensors_[i].hit;
    miss[i] = w * sensors_[i].miss;
    reports[i].weight = w;
  }
  Grid fused(context().local_grid);
  const std::vector<TypeICounts> counts =
      fuseTiles(grids, fused, online_,
                [&](const std::int32_t* const* in, long base, long m, std::int32_t* out) {
                  return logOddsTile(in, static_cast<int>(n), base, m, hit.data(), miss.data(),
                                     lmin_, lmax_, lthreshold_, out);
                });
  for (std::size_t i = 0; i < counts.size(); ++i)
    sensors_[i].reliability.push(typeIFromCounts(counts[i]).um());
  return {std::move(fused), std::move(reports)};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(Fusion, gridfuse::plugins::LogOdds, gridfuse::plugins::logOddsInfo)
