#include "log_odds.hpp"

#include <cstring>
#include <gridfuse/kernels/fuse_tiles.hpp>
#include <gridfuse/kernels/simd.hpp>
#include <gridfuse/plugin/api.hpp>

namespace gridfuse::plugins {

PluginInfo logOddsInfo() {
  constexpr double kEps = 1e-6;
  return {.name = "log_odds",
          .version = "1.0.0",
          .summary = "Bayesian log-odds occupancy fusion with clamping (beyond the thesis)",
          .params = {
              {.name = "p_hit",
               .type = ParamType::kNumber,
               .unit = "probability",
               .default_value = "0.7",
               .min = 0.5 + kEps,
               .max = 1 - kEps,
               .description = "P(occupied) when a sensor marks a cell (default for every sensor)"},
              {.name = "p_miss",
               .type = ParamType::kNumber,
               .unit = "probability",
               .default_value = "0.4",
               .min = kEps,
               .max = 0.5,
               .description =
                   "P(occupied) when a sensor leaves a cell empty (default for every sensor)"},
              {.name = "clamp_min",
               .type = ParamType::kNumber,
               .unit = "probability",
               .default_value = "0.1192",
               .min = kEps,
               .max = 0.5,
               .description = "lower clamping bound"},
              {.name = "clamp_max",
               .type = ParamType::kNumber,
               .unit = "probability",
               .default_value = "0.971",
               .min = 0.5,
               .max = 1 - kEps,
               .description = "upper clamping bound"},
              {.name = "threshold",
               .type = ParamType::kNumber,
               .unit = "probability",
               .default_value = "0.5",
               .min = kEps,
               .max = 1 - kEps,
               .description = "a fused cell is occupied when its probability exceeds this"},
              {.name = "sensors",
               .type = ParamType::kTable,
               .default_value = "{}",
               .description = "per logical sensor overrides: {NAME: {p_hit, p_miss, weight}} "
                              "(weight 0..1, default 1)"},
              {.name = "reliability",
               .type = ParamType::kChoice,
               .default_value = "fixed",
               .choices = {"fixed", "type1_um"},
               .description = "weights fixed, or learnt online from each sensor's Type I UM "
                              "against the fused map"}}};
}

LogOddsOptions parseLogOddsOptions(const Params& params, const PluginContext& context) {
  LogOddsOptions o;
  o.lmin = static_cast<float>(logit(params.number("clamp_min")));
  o.lmax = static_cast<float>(logit(params.number("clamp_max")));
  o.lthreshold = static_cast<float>(logit(params.number("threshold")));
  o.online = params.text("reliability") == "type1_um";
  const ConfigNode table = params.node("sensors");
  table.expectMap(context.sensors);
  for (const std::string& name : context.sensors) {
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
    o.sensors.push_back({static_cast<float>(logit(hit)), static_cast<float>(logit(miss)), weight});
  }
  return o;
}

void LogOdds::setOptions(LogOddsOptions options) {
  options_ = std::move(options);
  reliability_.clear();
  for (const auto& s : options_.sensors) reliability_.emplace_back(s.weight);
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
  const std::span<const Grid> grids = input.grids;
  const std::size_t n = grids.size();
  std::vector<SensorReport> reports(n);
  std::vector<float> hit(n), miss(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float w = static_cast<float>(std::clamp(reliability_[i].value(), 0.0, 1.0));
    hit[i] = w * options_.sensors[i].hit;
    miss[i] = w * options_.sensors[i].miss;
    reports[i].weight = w;
  }
  Grid fused(context().local_grid);
  const std::vector<TypeICounts> counts =
      fuseTiles(grids, fused, options_.online,
                [&](const std::int32_t* const* in, long base, long m, std::int32_t* out) {
                  return logOddsTile(in, static_cast<int>(n), base, m, hit.data(), miss.data(),
                                     options_.lmin, options_.lmax, options_.lthreshold, out);
                });
  for (std::size_t i = 0; i < counts.size(); ++i)
    reliability_[i].push(typeIFromCounts(counts[i]).um());
  return {std::move(fused), std::move(reports)};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(gridfuse::plugins::LogOdds, gridfuse::plugins::logOddsInfo)
