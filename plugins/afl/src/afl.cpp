#include "afl.hpp"

#include <cstring>
#include <gridfuse/kernels/fuse_tiles.hpp>
#include <gridfuse/kernels/simd.hpp>
#include <gridfuse/plugin/api.hpp>
#include <set>

namespace gridfuse::plugins {

PluginInfo aflInfo() {
  return {
      .name = "afl",
      .version = "1.0.0",
      .summary = "adaptive fuzzy logic (Cohen): Mamdani rules on each sensor's Type I rates",
      .params = {{.name = "initial",
                  .type = ParamType::kTable,
                  .description = "initial rates per logical sensor: {NAME: {tt: 0..1, ff: 0..1}} "
                                 "(every sensor required)"},
                 {.name = "defuzzify",
                  .type = ParamType::kChoice,
                  .default_value = "centroid",
                  .choices = {"centroid", "area_weighted_sum"},
                  .description = "Mamdani centroid, or the thesis code's unnormalised sum of "
                                 "area × centroid"},
                 {.name = "sets",
                  .type = ParamType::kTable,
                  .default_value = "{low: [0, 0, 0.3, 0.45], average: [0.4, 0.45, 0.55, 0.6], "
                                   "high: [0.55, 0.7, 1, 1]}",
                  .description = "trapezoids (a, b, c, d) shared by all inputs and outputs"},
                 {.name = "smoothing",
                  .type = ParamType::kChoice,
                  .default_value = "two_point",
                  .choices = {"two_point", "exponential"},
                  .description = "rates used = mean of the last two measured (prose), or "
                                 "r = (measured + previous r) / 2 (appendix code)"}}};
}

AflCrisp aflInfer(const FuzzySets& s, const TypeIRates& r, Defuzzify how) {
  // One clipped consequent per rule, in the order of the rule table (afl.hpp).
  const std::array<Clipped, 6> occupy{{{s.low, s.low(r.tt)},
                                       {s.average, s.average(r.tt)},
                                       {s.high, s.high(r.tt)},
                                       {s.high, s.low(r.tf)},
                                       {s.average, s.average(r.tf)},
                                       {s.low, s.high(r.tf)}}};
  const std::array<Clipped, 6> empty{{{s.low, s.low(r.ff)},
                                      {s.average, s.average(r.ff)},
                                      {s.high, s.high(r.ff)},
                                      {s.high, s.low(r.ft)},
                                      {s.average, s.average(r.ft)},
                                      {s.low, s.high(r.ft)}}};
  if (how == Defuzzify::kCentroid) return {centroid(occupy), centroid(empty)};
  // Thesis code (algorithms.md §11.4): Σ over rules of area × centroid = Σ of each clipped set's
  // moment.
  AflCrisp out;
  for (const Clipped& c : occupy) out.occupy += integrate(std::span(&c, 1)).moment;
  for (const Clipped& c : empty) out.empty += integrate(std::span(&c, 1)).moment;
  return out;
}

namespace {

Trapezoid parseSet(const ConfigNode& n) {
  if (!n.isSequence() || n.size() != 4) n.fail("expected [a, b, c, d]");
  Trapezoid t{n[0].as<double>(), n[1].as<double>(), n[2].as<double>(), n[3].as<double>()};
  if (!(0 <= t.a && t.a <= t.b && t.b <= t.c && t.c <= t.d && t.d <= 1)) {
    n.fail("expected 0 <= a <= b <= c <= d <= 1");
  }
  return t;
}

}  // namespace

AflOptions parseAflOptions(const Params& params, const PluginContext& context) {
  AflOptions o;
  o.defuzzify =
      params.text("defuzzify") == "centroid" ? Defuzzify::kCentroid : Defuzzify::kAreaWeightedSum;
  o.smoothing = *parseSmoothing(params.text("smoothing"));
  const ConfigNode sets = params.node("sets");
  sets.expectMap({"low", "average", "high"});
  if (sets["low"].defined()) o.sets.low = parseSet(sets["low"]);
  if (sets["average"].defined()) o.sets.average = parseSet(sets["average"]);
  if (sets["high"].defined()) o.sets.high = parseSet(sets["high"]);

  const ConfigNode init = params.node("initial");
  init.expectMap(context.sensors);
  for (const std::string& name : context.sensors) {
    const ConfigNode e = init[name];
    if (!e.defined()) e.fail("no initial rates for logical sensor '" + name + "' (required)");
    e.expectMap({"tt", "ff"});
    const double tt = e.require<double>("tt"), ff = e.require<double>("ff");
    if (tt < 0 || tt > 1) e["tt"].fail("must be within [0, 1]");
    if (ff < 0 || ff > 1) e["ff"].fail("must be within [0, 1]");
    // The thesis's table of initial rates swaps its OE/EO columns; their definitions give
    // TF = 1 − FF and FT = 1 − TT.
    o.initial.push_back({tt, ff, 1 - ff, 1 - tt});
  }
  return o;
}

void Afl::setOptions(AflOptions options) {
  options_ = std::move(options);
  rates_.clear();
  for (const TypeIRates& r : options_.initial) {
    const Smoothing sm = options_.smoothing;
    rates_.push_back({SmoothedMeasure(r.tt, sm), SmoothedMeasure(r.ff, sm),
                      SmoothedMeasure(r.tf, sm), SmoothedMeasure(r.ft, sm)});
  }
}

namespace {

typedef std::int32_t I4 __attribute__((vector_size(16)));
typedef std::int64_t L4 __attribute__((vector_size(32)));
typedef double D4 __attribute__((vector_size(32)));

// One tile of the decision: per cell, the Occupy values of the sensors that mark it against the
// Empty values of those that do not, summed in sensor order in double precision (per cell the same
// additions as one sensor after another, so no clone or lane count changes a result). Four cells
// at a time with the sums in registers. Returns the number of occupied cells.
GRIDFUSE_SIMD_CLONES __attribute__((noinline)) long aflTile(
    const std::int32_t* const* __restrict__ grids, int n, long base, long m,
    const double* __restrict__ occ, const double* __restrict__ emp,
    std::int32_t* __restrict__ out) {
  const I4 zero = {};
  const D4 none = {};
  L4 occupied = {};
  long c = 0;
  for (; c + 4 <= m; c += 4) {
    D4 o = none, e = none;
    for (int k = 0; k < n; ++k) {
      I4 x;
      std::memcpy(&x, grids[k] + base + c, sizeof x);
      const L4 marked = __builtin_convertvector(x > zero, L4);
      o += marked ? none + occ[k] : none;
      e += marked ? none : none + emp[k];
    }
    const L4 decided = o > e;  // tie → empty (algorithms.md §11.5)
    const I4 d = -__builtin_convertvector(decided, I4);
    std::memcpy(out + c, &d, sizeof d);
    occupied -= decided;
  }
  long total = occupied[0] + occupied[1] + occupied[2] + occupied[3];
  for (; c < m; ++c) {
    double o = 0, e = 0;
    for (int k = 0; k < n; ++k) {
      const bool marked = grids[k][base + c] > 0;
      o += marked ? occ[k] : 0.0;
      e += marked ? 0.0 : emp[k];
    }
    out[c] = o > e ? 1 : 0;
    total += out[c];
  }
  return total;
}

}  // namespace

FusionOutput Afl::fuse(const FusionInput& input) {
  const GridSpan grids = input.grids;
  const std::size_t n = grids.size();
  std::vector<SensorReport> reports(n);
  std::vector<double> occ(n), emp(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Rates& r = rates_[i];
    const TypeIRates used{r.tt.value(), r.ff.value(), r.tf.value(), r.ft.value()};
    // The inference runs once per sensor and cycle: independent of the grid size.
    const AflCrisp crisp = aflInfer(options_.sets, used, options_.defuzzify);
    occ[i] = crisp.occupy;
    emp[i] = crisp.empty;
    reports[i].values = {{"occupy", crisp.occupy}, {"empty", crisp.empty}, {"tt_used", used.tt},
                         {"ff_used", used.ff},     {"tf_used", used.tf},   {"ft_used", used.ft}};
  }
  // Per cell only a sum over sensors, then the feedback counts, in one tiled pass.
  Grid fused = Grid::uninitialized(context().local_grid);  // the tiles write every cell
  const FusedCounts counts = fuseTiles(
      grids, fused, true, [&](const std::int32_t* const* in, long base, long m, std::int32_t* out) {
        return aflTile(in, static_cast<int>(n), base, m, occ.data(), emp.data(), out);
      });
  for (std::size_t i = 0; i < n; ++i) {
    const TypeIRates fb = typeIFromCounts(counts.sensors[i]);
    rates_[i].tt.push(fb.tt);
    rates_[i].ff.push(fb.ff);
    rates_[i].tf.push(fb.tf);
    rates_[i].ft.push(fb.ft);
  }
  return {std::move(fused), std::move(reports), {}, false, counts.occupied};
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(gridfuse::plugins::Afl, gridfuse::plugins::aflInfo)
