#include "log_odds.hpp"

#include <algorithm>
#include <cstring>
#include <gridfuse/grid/ops.hpp>
#include <gridfuse/grid/paste.hpp>
#include <gridfuse/kernels/fuse_tiles.hpp>
#include <gridfuse/kernels/simd.hpp>
#include <gridfuse/plugin/api.hpp>
#include <optional>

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
               .description = "P(occupied) where a sensor marks a cell occupied (default for every "
                              "sensor)"},
              {.name = "p_miss",
               .type = ParamType::kNumber,
               .unit = "probability",
               .default_value = "0.4",
               .min = kEps,
               .max = 0.5,
               .description = "P(occupied) where a sensor observed a cell free (default for every "
                              "sensor)"},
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
              {.name = "free_threshold",
               .type = ParamType::kNumber,
               .unit = "probability",
               .default_value = "0.5",
               .min = kEps,
               .max = 1 - kEps,
               .description = "a fused cell is free when its probability is below this (cells in "
                              "between, and cells without evidence, are unknown)"},
              {.name = "unknown_as",
               .type = ParamType::kChoice,
               .default_value = "nothing",
               .choices = {"nothing", "miss"},
               .description = "what a cell a sensor did not observe contributes: nothing, or a "
                              "miss as if it had been seen free (binary-grid practice)"},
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
                              "against the fused map"},
              {.name = "maps",
               .type = ParamType::kChoice,
               .default_value = "joint",
               .choices = {"joint", "per_sensor"},
               .description = "update: accumulate: one map that every observation updates "
                              "(joint), or one clamped map per logical sensor whose log-odds are "
                              "summed (and clamped) into the fused map (per_sensor: map-level "
                              "fusion)"}}};
}

LogOddsOptions parseLogOddsOptions(const Params& params, const PluginContext& context) {
  LogOddsOptions o;
  o.lmin = static_cast<float>(logit(params.number("clamp_min")));
  o.lmax = static_cast<float>(logit(params.number("clamp_max")));
  o.lthreshold = static_cast<float>(logit(params.number("threshold")));
  o.lfree_threshold = static_cast<float>(logit(params.number("free_threshold")));
  if (params.number("free_threshold") > params.number("threshold"))
    params.fail("free_threshold", "must not exceed threshold");
  o.unknown_is_miss = params.text("unknown_as") == "miss";
  o.online = params.text("reliability") == "type1_um";
  o.per_sensor = params.text("maps") == "per_sensor";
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

// A cell's decision from its log-odds: occupied (1), free or unknown.
std::int32_t decision(float l, const Thresholds& t) {
  return l > t.occupied ? 1 : (l < t.free ? kFree : kUnknown);
}

// One tile: per cell, the sensors' log-odds added in order with clamping after each (prior 0.5):
// `hit` where a sensor marks the cell occupied, `miss` where it observed it free, `unknown` (0, or
// the miss) where it did not observe it. Then the thresholds: occupied, free or unknown. 8 cells
// at a time with the sum in a register; per cell the same float operations in the same order as
// one sensor after another, so the result does not depend on the lane count or the clone. Writes
// the log-odds to `layer` unless it is null; returns the number of occupied cells.
GRIDFUSE_SIMD_CLONES __attribute__((noinline)) long logOddsTile(
    const std::int32_t* const* __restrict__ grids, int n, long base, long m,
    const float* __restrict__ hit, const float* __restrict__ miss,
    const float* __restrict__ unknown, const Thresholds t, std::int32_t* __restrict__ out,
    float* __restrict__ layer) {
  using simd::F8;
  using simd::I8;
  const I8 zero = {}, one = zero + 1, free = zero + kFree;
  const F8 lo = F8{} + t.lmin, hi = F8{} + t.lmax, thr = F8{} + t.occupied, fthr = F8{} + t.free;
  I8 occupied = zero;
  // Per sensor the three contributions in one vector, indexed by min(cell, 1) + 1: free 0,
  // unknown 1, occupied 2 (one permute instead of two compares and two blends).
  constexpr int kMaxTable = 16;
  F8 table[kMaxTable];
  const bool by_table = n <= kMaxTable;
  for (int k = 0; by_table && k < n; ++k) table[k] = F8{miss[k], unknown[k], hit[k], 0, 0, 0, 0, 0};
  long c = 0;
  for (; c + simd::kLanes <= m; c += simd::kLanes) {
    F8 l = {};
    for (int k = 0; k < n; ++k) {
      I8 x;
      std::memcpy(&x, grids[k] + base + c, sizeof x);
#if defined(__clang__)  // no variable-index shuffle: compares and blends (clang-tidy, clang builds)
      const F8 d = x > zero ? F8{} + hit[k] : (x < zero ? F8{} + miss[k] : F8{} + unknown[k]);
#else
      const F8 d =
          by_table ? __builtin_shuffle(table[k], (x > one ? one : x) + one)
                   : (x > zero ? F8{} + hit[k] : (x < zero ? F8{} + miss[k] : F8{} + unknown[k]));
#endif
      const F8 v = l + d;
      const F8 clamped_low = v < lo ? lo : v;   // std::max(v, lmin)
      l = hi < clamped_low ? hi : clamped_low;  // std::min(…, lmax)
    }
    const I8 occ = l > thr;
    const I8 o = (occ & one) | ((l < fthr) & free);
    std::memcpy(out + c, &o, sizeof o);
    if (layer != nullptr) std::memcpy(layer + c, &l, sizeof l);
    occupied -= occ;
  }
  long total = 0;
  for (int i = 0; i < simd::kLanes; ++i) total += occupied[i];
  for (; c < m; ++c) {
    float l = 0;
    for (int k = 0; k < n; ++k) {
      const std::int32_t x = grids[k][base + c];
      const float d = x > 0 ? hit[k] : (x < 0 ? miss[k] : unknown[k]);
      l = std::min(std::max(l + d, t.lmin), t.lmax);
    }
    out[c] = decision(l, t);
    if (layer != nullptr) layer[c] = l;
    total += out[c] > 0 ? 1 : 0;
  }
  return total;
}

// One sensor's evidence added to `m` consecutive cells of an accumulated layer, clamped. Adding
// the 0 of an unknown cell leaves a value within [lmin, lmax] as it is, so every cell gets
// exactly the additions of the cell-by-cell update, and the loop has no branch.
GRIDFUSE_SIMD_CLONES void addEvidence(const std::int32_t* __restrict__ sensor,
                                      float* __restrict__ layer, long m, float hit, float miss,
                                      float lmin, float lmax) {
  for (long j = 0; j < m; ++j) {
    const std::int32_t x = sensor[j];
    const float d = x > 0 ? hit : (x < 0 ? miss : 0.0f);
    layer[j] = std::min(std::max(layer[j] + d, lmin), lmax);
  }
}

// The decisions of `m` consecutive cells from their log-odds, eight at a time.
GRIDFUSE_SIMD_CLONES void decideCells(const float* __restrict__ layer,
                                      std::int32_t* __restrict__ out, long m, const Thresholds t) {
  using simd::F8;
  using simd::I8;
  const F8 occupied = F8{} + t.occupied, free = F8{} + t.free;
  const I8 one = I8{} + 1, free_cell = I8{} + kFree, unknown = I8{} + kUnknown;
  long j = 0;
  for (; j + simd::kLanes <= m; j += simd::kLanes) {
    F8 l;
    std::memcpy(&l, layer + j, sizeof l);
    const I8 d = l > occupied ? one : (l < free ? free_cell : unknown);
    std::memcpy(out + j, &d, sizeof d);
  }
  for (; j < m; ++j) out[j] = decision(layer[j], t);
}

}  // namespace

FusionOutput LogOdds::fuse(const FusionInput& input) {
  const GridSpan grids = input.grids;
  const std::size_t n = grids.size();
  std::vector<SensorReport> reports(n);
  hit_.resize(n);
  miss_.resize(n);
  unknown_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float w = static_cast<float>(std::clamp(reliability_[i].value(), 0.0, 1.0));
    hit_[i] = w * options_.sensors[i].hit;
    miss_[i] = w * options_.sensors[i].miss;
    unknown_[i] = options_.unknown_is_miss ? miss_[i] : 0.0f;
    reports[i].weight = w;
  }
  const Thresholds t = thresholds();
  // The local log-odds layer only when the host pastes it (not for an accumulating instance).
  Layer layer{"log_odds", Layer::Kind::kLogOdds, 0.0f,
              WeightGrid(input.layers ? context().local_grid : GridGeometry(1, 1, 1.0, {0, 0}))};
  float* const l = input.layers ? layer.grid.data().data() : nullptr;
  // A cell no sensor observed keeps log-odds 0 (the layer's fill) and is unknown (the grid's)
  // when unknown cells add nothing and 0 is neutral: only the observed window is fused then,
  // when the host knows it.
  const bool unknown_adds =
      std::any_of(unknown_.begin(), unknown_.end(), [](float u) { return u != 0.0f; });
  const bool zero_neutral =
      t.lmin <= 0.0f && 0.0f <= t.lmax && !(0.0f > t.occupied) && !(0.0f < t.free);
  std::optional<CellWindow> window;
  if (!unknown_adds && zero_neutral) window = input.knownObservedWindow();
  Grid fused = fusedGridFor(context().local_grid, window, kUnknown, input.spare);
  const FusedCounts counts = fuseTiles(
      grids, fused, options_.online,
      [&](const std::int32_t* const* in, long base, long m, std::int32_t* out) {
        return logOddsTile(in, static_cast<int>(n), base, m, hit_.data(), miss_.data(),
                           unknown_.data(), t, out, l ? l + base : nullptr);
      },
      window);
  for (std::size_t i = 0; i < counts.sensors.size(); ++i)
    reliability_[i].push(typeIFromCounts(counts.sensors[i]).um());
  FusionOutput out{std::move(fused), std::move(reports), {}, true, counts.occupied};
  if (input.layers) out.layers.push_back(std::move(layer));
  return out;
}

std::vector<Layer> LogOdds::globalLayers() const {
  const WeightGrid none(GridGeometry(1, 1, 1.0, {0, 0}));
  std::vector<Layer> layers{{"log_odds", Layer::Kind::kLogOdds, 0.0f, none}};
  if (options_.per_sensor) {
    for (std::size_t k = 0; k < options_.sensors.size(); ++k)
      layers.push_back({"log_odds_" + std::to_string(k + 1), Layer::Kind::kState, 0.0f, none});
  }
  return layers;
}

void LogOdds::accumulate(const FusionInput& input, const FusionOutput& /*local*/,
                         GlobalMap& global) {
  // OctoMap / MRPT practice: one persistent log-odds map; every fresh observation is added once,
  // sensor after sensor, with clamping after each addition.
  const GridGeometry& gg = global.decision.geometry();
  const GridGeometry& lg = context().local_grid;
  float* const fused = global.layers.at(0).grid.data().data();
  const float lmin = options_.lmin, lmax = options_.lmax;
  const bool per_sensor = options_.per_sensor;
  const Thresholds t = thresholds();
  std::int32_t* const out = global.decision.data().data();
  // A cell left at the neutral log-odds 0 keeps its decision when 0 decides "unknown" (as it
  // does unless the thresholds exclude 0); otherwise every covered cell is decided again.
  const bool neutral_unknown = !(0.0f > t.occupied) && !(0.0f < t.free);
  const auto decide = [&](float l) { return decision(l, t); };
  // With the host's plan, one pass over the observed cells: each fresh sensor's evidence in
  // session order, then the cell's decision. Only observed cells change, and every other cell's
  // decision is already that of its log-odds (both start neutral and change only here).
  const bool unknown_adds =
      std::any_of(unknown_.begin(), unknown_.end(), [](float u) { return u != 0.0f; });
  if (!per_sensor && neutral_unknown && !unknown_adds && input.paste != nullptr &&
      input.paste->covers(gg, lg, input.pose, CellWindow{})) {
    std::vector<const std::int32_t*> fresh;
    std::vector<float> hit, miss;
    for (std::size_t k = 0; k < input.grids.size(); ++k) {
      if (!input.isFresh(k)) continue;
      fresh.push_back(input.grids[k].data().data());
      hit.push_back(hit_[k]);
      miss.push_back(miss_[k]);
    }
    const std::size_t n = fresh.size();
    input.paste->forEach([&](long g, long c) {
      float l = fused[g];
      for (std::size_t k = 0; k < n; ++k) {
        const std::int32_t x = fresh[k][c];
        const float d = x > 0 ? hit[k] : (x < 0 ? miss[k] : 0.0f);
        if (d != 0.0f) l = std::min(std::max(l + d, lmin), lmax);
      }
      fused[g] = l;
      out[g] = decide(l);
    });
    return;
  }
  // A block paste (equal cells, the local grid at the map's heading): the same updates a row of
  // consecutive cells at a time, each fresh sensor over its observed window, then the decisions
  // over their union. Needs every value within the clamp to hold 0 (the neutral start).
  if (!per_sensor && neutral_unknown && !unknown_adds && lmin <= 0.0f && 0.0f <= lmax &&
      isBlockPaste(gg, lg, input.pose)) {
    CellWindow changed;
    for (std::size_t k = 0; k < input.grids.size(); ++k) {
      if (!input.isFresh(k)) continue;
      const std::int32_t* const s = input.grids[k].data().data();
      const float hit = hit_[k], miss = miss_[k];
      const CellWindow w = input.observedWindow(k);
      changed = changed.united(w);
      forEachBlockRow(gg, lg, input.pose, w, [&](long g, long c, long m) {
        addEvidence(s + c, fused + g, m, hit, miss, lmin, lmax);
      });
    }
    forEachBlockRow(gg, lg, input.pose, changed,
                    [&](long g, long /*c*/, long m) { decideCells(fused + g, out + g, m, t); });
    return;
  }
  // Where a sensor's unknown cells add nothing (the default), only its observed cells are
  // visited, and only the cells some sensor observed can change their decision.
  CellWindow changed;
  for (std::size_t k = 0; k < input.grids.size(); ++k) {
    if (!input.isFresh(k)) continue;
    const std::int32_t* const s = input.grids[k].data().data();
    const float hit = hit_[k], miss = miss_[k], unknown = unknown_[k];
    const CellWindow w = unknown == 0.0f ? input.observedWindow(k) : CellWindow::all(lg);
    changed = changed.united(w);
    float* const l = per_sensor ? global.layers.at(1 + k).grid.data().data() : fused;
    // An unknown cell adds nothing (d = 0) where w is the observed window.
    input.forEachObservedCell(gg, lg, w, [&](long g, long c) {
      const std::int32_t x = s[c];
      const float d = x > 0 ? hit : (x < 0 ? miss : unknown);
      if (d != 0.0f) l[g] = std::min(std::max(l[g] + d, lmin), lmax);
    });
  }
  if (per_sensor) {
    // Map-level fusion: the sensors' maps summed in session order, clamped after each addition.
    const std::size_t n = input.grids.size();
    std::vector<const float*> maps(n);
    for (std::size_t k = 0; k < n; ++k) maps[k] = global.layers.at(1 + k).grid.data().data();
    input.forEachPastedCell(gg, lg, changed, [&](long g, long /*c*/) {
      float sum = 0.0f;
      for (std::size_t k = 0; k < n; ++k) sum = std::min(std::max(sum + maps[k][g], lmin), lmax);
      fused[g] = sum;
    });
  }
  input.forEachPastedCell(gg, lg, neutral_unknown ? changed : CellWindow::all(lg),
                          [&](long g, long /*c*/) { out[g] = decide(fused[g]); });
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(gridfuse::plugins::LogOdds, gridfuse::plugins::logOddsInfo)
