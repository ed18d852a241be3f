#include "evidential.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <gridfuse/grid/ops.hpp>
#include <gridfuse/grid/paste.hpp>
#include <gridfuse/kernels/fuse_tiles.hpp>
#include <gridfuse/kernels/simd.hpp>
#include <gridfuse/plugin/api.hpp>

namespace gridfuse::plugins {

PluginInfo evidentialInfo() {
  constexpr double kEps = 1e-6;
  return {
      .name = "evidential",
      .version = "1.0.0",
      .summary =
          "Dempster-Shafer evidence grids: Dempster, Yager or PCR6 combination, "
          "reliability discounting fixed or learnt online (beyond the thesis)",
      .params = {
          {.name = "rule",
           .type = ParamType::kChoice,
           .default_value = "dempster",
           .choices = {"dempster", "yager", "pcr6"},
           .description = "combination rule: normalised (Dempster), conflict to ignorance "
                          "(Yager), or proportional redistribution of each conflict (PCR6)"},
          {.name = "parameterisation",
           .type = ParamType::kChoice,
           .default_value = "direct",
           .choices = {"direct", "matched"},
           .description = "masses given directly (m_occupied, m_free), or matched to a Bayesian "
                          "model so that BetP equals its per-observation probability (l_hit, "
                          "l_free)"},
          {.name = "m_occupied",
           .type = ParamType::kNumber,
           .unit = "mass",
           .default_value = "0.7616",
           .min = 0,
           .max = 1,
           .description = "m(O) where a sensor marks a cell occupied (direct)"},
          {.name = "m_free",
           .type = ParamType::kNumber,
           .unit = "mass",
           .default_value = "0.2449",
           .min = 0,
           .max = 1,
           .description = "m(F) where a sensor observed a cell free (direct)"},
          {.name = "l_hit",
           .type = ParamType::kNumber,
           .unit = "log-odds",
           .default_value = "2.0",
           .min = 0,
           .max = 20,
           .description = "matched: log-odds of an occupied observation; m(O) = tanh(l_hit / 2)"},
          {.name = "l_free",
           .type = ParamType::kNumber,
           .unit = "log-odds",
           .default_value = "-0.5",
           .min = -20,
           .max = 0,
           .description = "matched: log-odds of a free observation; m(F) = tanh(-l_free / 2)"},
          {.name = "sensors",
           .type = ParamType::kTable,
           .default_value = "{}",
           .description = "per logical sensor overrides: {NAME: {m_occupied, m_free, "
                          "reliability}} (reliability 1 - alpha in [0, 1], default 1)"},
          {.name = "discounting",
           .type = ParamType::kChoice,
           .default_value = "fixed",
           .choices = {"fixed", "type1_um"},
           .description = "reliabilities fixed, or learnt online from each sensor's smoothed "
                          "Type I UM against the fused map"},
          {.name = "decision",
           .type = ParamType::kChoice,
           .default_value = "betp",
           .choices = {"betp", "max_plausibility"},
           .description = "pignistic probability against the thresholds, or the larger "
                          "plausibility (ties unknown)"},
          {.name = "threshold",
           .type = ParamType::kNumber,
           .unit = "probability",
           .default_value = "0.5",
           .min = kEps,
           .max = 1 - kEps,
           .description = "betp: occupied when BetP(O) exceeds this"},
          {.name = "free_threshold",
           .type = ParamType::kNumber,
           .unit = "probability",
           .default_value = "0.5",
           .min = kEps,
           .max = 1 - kEps,
           .description = "betp: free when BetP(O) is below this"},
          {.name = "forgetting",
           .type = ParamType::kNumber,
           .unit = "fraction",
           .default_value = "0.02",
           .min = 0,
           .max = 1 - kEps,
           .description = "update: accumulate: the stored masses are discounted by this before "
                          "each new observation is combined (lets the map change)"},
          {.name = "maps",
           .type = ParamType::kChoice,
           .default_value = "joint",
           .choices = {"joint", "per_sensor"},
           .description = "update: accumulate: one mass map that every observation updates "
                          "(joint), or one mass map per logical sensor, the maps combined by the "
                          "rule into the fused map (per_sensor: map-level fusion)"}}};
}

EvidentialOptions parseEvidentialOptions(const Params& params, const PluginContext& context) {
  EvidentialOptions o;
  const std::string rule = params.text("rule");
  o.rule = rule == "yager"  ? CombinationRule::kYager
           : rule == "pcr6" ? CombinationRule::kPcr6
                            : CombinationRule::kDempster;
  if (o.rule == CombinationRule::kPcr6 &&
      context.sensors.size() > static_cast<std::size_t>(kMaxPcr6Sources)) {
    params.fail("rule", "pcr6 combines at most " + std::to_string(kMaxPcr6Sources) +
                            " logical sensors exactly; the session has " +
                            std::to_string(context.sensors.size()));
  }
  double mo = params.number("m_occupied"), mf = params.number("m_free");
  if (params.text("parameterisation") == "matched") {
    mo = std::tanh(params.number("l_hit") / 2.0);
    mf = std::tanh(-params.number("l_free") / 2.0);
  }
  o.learn_reliability = params.text("discounting") == "type1_um";
  o.max_plausibility = params.text("decision") == "max_plausibility";
  o.threshold = params.number("threshold");
  o.free_threshold = params.number("free_threshold");
  if (o.free_threshold > o.threshold) params.fail("free_threshold", "must not exceed threshold");
  o.forgetting = params.number("forgetting");
  o.per_sensor = params.text("maps") == "per_sensor";
  const ConfigNode table = params.node("sensors");
  table.expectMap(context.sensors);
  for (const std::string& name : context.sensors) {
    EvidentialOptions::Sensor s{mo, mf, 1.0};
    const ConfigNode e = table[name];
    if (e.defined()) {
      e.expectMap({"m_occupied", "m_free", "reliability"});
      s.m_occupied = e.get<double>("m_occupied", s.m_occupied);
      s.m_free = e.get<double>("m_free", s.m_free);
      s.reliability = e.get<double>("reliability", s.reliability);
      if (s.m_occupied < 0 || s.m_occupied > 1) e["m_occupied"].fail("must be within [0, 1]");
      if (s.m_free < 0 || s.m_free > 1) e["m_free"].fail("must be within [0, 1]");
      if (s.reliability < 0 || s.reliability > 1) e["reliability"].fail("must be within [0, 1]");
    }
    o.sensors.push_back(s);
  }
  return o;
}

void Evidential::setOptions(EvidentialOptions options) {
  options_ = std::move(options);
  reliability_.clear();
  for (const auto& s : options_.sensors) reliability_.emplace_back(s.reliability);
  r_.assign(options_.sensors.size(), 1.0);
}

std::int32_t Evidential::decide(const Mass& m) const {
  if (options_.max_plausibility) {
    // Pl(O) = m(O) + m(Ω) against Pl(F) = m(F) + m(Ω).
    return m.o > m.f ? 1 : (m.f > m.o ? kFree : kUnknown);
  }
  const double p = m.betP();
  return p > options_.threshold ? 1 : (p < options_.free_threshold ? kFree : kUnknown);
}

namespace {

// How many combinations of states (occupied, free, unknown) `sensors` sensors have: 3^sensors.
long stateCount(std::size_t sensors) {
  long states = 1;
  for (std::size_t i = 0; i < sensors; ++i) states *= 3;
  return states;
}

long cellsIn(const CellWindow& w) {
  return w.empty() ? 0 : static_cast<long>(w.row1 - w.row0) * (w.col1 - w.col0);
}

// A cell's sensor states as a base-3 number: digit i is 2 (occupied), 1 (free) or 0 (unknown).
long stateCode(GridSpan grids, long c) {
  long code = 0;
  for (std::size_t i = grids.size(); i-- > 0;) {
    const std::int32_t x = grids[i].data().data()[c];
    code = 3 * code + (x > 0) + (x != kUnknown);
  }
  return code;
}

// A tile of `m` cells decided by their state codes (`stateCode`'s digits, eight cells at a time
// without a branch): `out[c] = decision[code]`, the codes kept in `codes`. Returns how many cells
// it made occupied.
GRIDFUSE_SIMD_CLONES __attribute__((noinline)) long decideByStates(
    const std::int32_t* const* __restrict__ in, int n, long base, long m,
    const std::int32_t* __restrict__ decision, std::int32_t* __restrict__ out,
    std::int32_t* __restrict__ codes) {
  using simd::I8;
  const I8 zero = {};
  long c = 0;
  for (; c + simd::kLanes <= m; c += simd::kLanes) {
    I8 code = zero;
    for (int i = n; i-- > 0;) {
      I8 x;
      std::memcpy(&x, in[i] + base + c, sizeof x);
      code = code * 3 - (x > zero) - (x != zero);  // comparisons give −1 where true
    }
    std::memcpy(codes + c, &code, sizeof code);
  }
  for (; c < m; ++c) {
    std::int32_t code = 0;
    for (int i = n; i-- > 0;) {
      const std::int32_t x = in[i][base + c];
      code = 3 * code + (x > 0) + (x != kUnknown);
    }
    codes[c] = code;
  }
  long occupied = 0;
  for (c = 0; c < m; ++c) {
    const std::int32_t d = decision[codes[c]];
    out[c] = d;
    occupied += d > 0 ? 1 : 0;
  }
  return occupied;
}

}  // namespace

template <typename Value>
Mass Evidential::massOf(Value&& value, const std::vector<std::uint8_t>& use) const {
  const std::size_t n = options_.sensors.size();
  // Dempster and Yager stream the sources through the conjunctive rule; PCR6 needs them all only
  // where occupied and free sources meet.
  Mass m;
  bool any_o = false, any_f = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use.empty() && use[i] == 0) continue;
    const std::int32_t x = value(i);
    if (x == kUnknown) continue;
    const EvidentialOptions::Sensor& sensor = options_.sensors[i];
    const double a = r_[i] * (x > 0 ? sensor.m_occupied : sensor.m_free);
    if (a <= 0) continue;
    conjoin(m, a, x > 0);
    (x > 0 ? any_o : any_f) = true;
  }
  if (options_.rule != CombinationRule::kPcr6) return resolveConflict(m, options_.rule);
  if (!(any_o && any_f)) return m;
  // On the stack: a cell's sources are at most the sensors, at most kMaxPcr6Sources for PCR6.
  std::array<Source, kMaxPcr6Sources> sources;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use.empty() && use[i] == 0) continue;
    const std::int32_t x = value(i);
    if (x == kUnknown) continue;
    const EvidentialOptions::Sensor& sensor = options_.sensors[i];
    const double a = r_[i] * (x > 0 ? sensor.m_occupied : sensor.m_free);
    if (a > 0) sources.at(count++) = {a, x > 0};
  }
  return combineSources({sources.data(), count}, options_.rule);
}

bool Evidential::tabulates(std::size_t sensors, long cells) {
  if (sensors > kMaxTabulated) return false;
  return sensors <= kTabulated || stateCount(sensors) <= cells / kCellsPerEntry;
}

std::vector<Mass> Evidential::massTable(const std::vector<std::uint8_t>& use, long cells) const {
  const std::size_t n = options_.sensors.size();
  if (!tabulates(n, cells)) return {};
  const long states = stateCount(n);
  std::vector<Mass> table(static_cast<std::size_t>(states));
  // The codes in order, each sensor's state as a cell value: digit i of the code (least
  // significant first) is sensor i's state, counted up like an odometer.
  std::vector<std::int32_t> state(n, kUnknown);
  for (long code = 0; code < states; ++code) {
    table[static_cast<std::size_t>(code)] = massOf([&](std::size_t i) { return state[i]; }, use);
    for (std::int32_t& s : state) {
      if (s != 1) {
        s = s == kUnknown ? kFree : 1;  // digit 0 → 1 → 2
        break;
      }
      s = kUnknown;  // 2 → 0, carried to the next sensor
    }
  }
  return table;
}

Mass Evidential::massAt(const std::vector<Mass>& table, GridSpan grids, long c,
                        const std::vector<std::uint8_t>& use) const {
  return table.empty() ? cellMass(grids, c, use)
                       : table[static_cast<std::size_t>(stateCode(grids, c))];
}

Mass Evidential::cellMass(GridSpan grids, long c, const std::vector<std::uint8_t>& use) const {
  return massOf([&](std::size_t i) { return grids[i].data().data()[c]; }, use);
}

FusionOutput Evidential::fuse(const FusionInput& input) {
  const GridSpan grids = input.grids;
  const std::size_t n = grids.size();
  std::vector<SensorReport> reports(n);
  for (std::size_t i = 0; i < n; ++i) {
    r_[i] = std::clamp(reliability_[i].value(), 0.0, 1.0);
    reports[i].weight = r_[i];
  }
  const GridGeometry& g = context().local_grid;
  // The local layers only when the host pastes them (not for an accumulating instance).
  const GridGeometry& lg = input.layers ? g : GridGeometry(1, 1, 1.0, {0, 0});
  Layer probability{"probability", Layer::Kind::kProbability, 0.5f, WeightGrid(lg, 0.5f)};
  Layer conflict{"conflict", Layer::Kind::kFraction, 0.0f, WeightGrid(lg, 0.0f)};
  float* const bet = input.layers ? probability.grid.data().data() : nullptr;
  float* const con = input.layers ? conflict.grid.data().data() : nullptr;
  // Cells no sensor observed are vacuous: unknown, and the layers' fill. When the host knows the
  // inputs' observed windows, only their box is decided.
  const std::optional<CellWindow> window = input.knownObservedWindow();
  const std::vector<std::uint8_t> all;
  const std::vector<Mass> table = massTable(all, cellsIn(window.value_or(CellWindow::all(g))));
  Grid fused = fusedGridFor(g, window, kUnknown, input.spare);
  FusedCounts counts;
  if (!table.empty()) {
    // Each combination of sensor states decided once; cells are then a table lookup. A cell no
    // sensor observed (state 0) stays unknown, vacuous: BetP 0.5, no conflict (the layers' fill).
    std::vector<std::int32_t> decision(table.size(), kUnknown);
    for (std::size_t code = 1; code < table.size(); ++code) decision[code] = decide(table[code]);
    const std::int32_t* const dec = decision.data();
    counts = fuseTiles(
        grids, fused, options_.learn_reliability,
        [&](const std::int32_t* const* in, long base, long m, std::int32_t* out) {
          alignas(64) std::int32_t codes[kTileCells];
          const long occupied = decideByStates(in, static_cast<int>(n), base, m, dec, out, codes);
          for (long c = 0; bet != nullptr && c < m; ++c) {
            const auto code = static_cast<std::size_t>(codes[c]);
            if (code == 0) continue;
            bet[base + c] = static_cast<float>(table[code].betP());
            con[base + c] = static_cast<float>(table[code].k);
          }
          return occupied;
        },
        window);
  } else {
    counts = fuseTiles(
        grids, fused, options_.learn_reliability,
        [&](const std::int32_t* const* in, long base, long m, std::int32_t* out) {
          long occupied = 0;
          for (long c = 0; c < m; ++c) {
            bool observed = false;
            for (std::size_t i = 0; i < n && !observed; ++i) observed = in[i][base + c] != kUnknown;
            if (!observed) {
              out[c] = kUnknown;  // vacuous: BetP 0.5, no conflict (the layers' fill)
              continue;
            }
            const Mass mass = cellMass(grids, base + c, all);
            out[c] = decide(mass);
            if (bet != nullptr) {
              bet[base + c] = static_cast<float>(mass.betP());
              con[base + c] = static_cast<float>(mass.k);
            }
            occupied += out[c] > 0 ? 1 : 0;
          }
          return occupied;
        },
        window);
  }
  for (std::size_t i = 0; i < counts.sensors.size(); ++i)
    reliability_[i].push(typeIFromCounts(counts.sensors[i]).um());
  FusionOutput out{std::move(fused), std::move(reports), {}, true, counts.occupied};
  if (input.layers) {
    out.layers.push_back(std::move(probability));
    out.layers.push_back(std::move(conflict));
  }
  return out;
}

std::vector<Layer> Evidential::globalLayers() const {
  const WeightGrid none(GridGeometry(1, 1, 1.0, {0, 0}));
  std::vector<Layer> layers{{"m_occupied", Layer::Kind::kState, 0.0f, none},
                            {"m_free", Layer::Kind::kState, 0.0f, none},
                            {"probability", Layer::Kind::kProbability, 0.5f, none},
                            {"conflict", Layer::Kind::kFraction, 0.0f, none}};
  if (options_.per_sensor) {
    for (std::size_t k = 0; k < options_.sensors.size(); ++k) {
      layers.push_back({"m_occupied_" + std::to_string(k + 1), Layer::Kind::kState, 0.0f, none});
      layers.push_back({"m_free_" + std::to_string(k + 1), Layer::Kind::kState, 0.0f, none});
    }
  }
  return layers;
}

void Evidential::accumulate(const FusionInput& input, const FusionOutput& /*local*/,
                            GlobalMap& global) {
  // One persistent mass map: each cycle the fresh sensors' combined evidence on a cell is
  // combined with the stored masses, after those are discounted by `forgetting`.
  const std::size_t n = input.grids.size();
  std::vector<std::uint8_t> fresh(n);
  bool any = false;
  for (std::size_t i = 0; i < n; ++i) {
    fresh[i] = input.isFresh(i) ? 1 : 0;
    any = any || fresh[i] != 0;
  }
  if (!any) return;
  if (options_.per_sensor) {
    accumulatePerSensor(input, fresh, global);
    return;
  }
  float* const mo = global.layers.at(0).grid.data().data();
  float* const mf = global.layers.at(1).grid.data().data();
  float* const bet = global.layers.at(2).grid.data().data();
  float* const con = global.layers.at(3).grid.data().data();
  std::int32_t* const out = global.decision.data().data();
  const double keep = 1.0 - options_.forgetting;
  // Only cells some fresh sensor observed change: visit their window.
  CellWindow window;
  for (std::size_t i = 0; i < n; ++i) {
    if (fresh[i] == 0) continue;
    window = window.united(input.observedWindow(i));
  }
  const std::vector<Mass> table = massTable(fresh, cellsIn(window));
  // Cells no fresh sensor observed are left as they are. The cell's state code (`stateCode`) and
  // whether a fresh sensor observed it come from one pass over the sensors (the code is used only
  // with a table; without one it may wrap around, defined for an unsigned).
  std::vector<const std::int32_t*> grids(n);
  for (std::size_t i = 0; i < n; ++i) grids[i] = input.grids[i].data().data();
  // Inlined into both loops (the replayed plan and the stepped paste): not inlined, the call per
  // cell took about a tenth of the accumulation's time on the Intel replay.
  input.forEachObservedCell(
      global.decision.geometry(), context().local_grid,
      window, [&](long g, long c) __attribute__((always_inline)) {
        std::size_t code = 0;
        bool observed = false;
        for (std::size_t i = n; i-- > 0;) {
          const std::int32_t x = grids[i][c];
          code = 3 * code + (x > 0 ? 1 : 0) + (x != kUnknown ? 1 : 0);
          observed = observed || (fresh[i] != 0 && x != kUnknown);
        }
        if (!observed) return;
        const Mass now = table.empty() ? cellMass(input.grids, c, fresh) : table[code];
        const Mass stored = discount({mo[g], mf[g], 1.0 - mo[g] - mf[g], 0.0}, keep);
        const Mass m = combinePair(stored, now, options_.rule);
        mo[g] = static_cast<float>(m.o);
        mf[g] = static_cast<float>(m.f);
        bet[g] = static_cast<float>(m.betP());
        con[g] = static_cast<float>(m.k);
        out[g] = decide(m);
      });
}

void Evidential::accumulatePerSensor(const FusionInput& input,
                                     const std::vector<std::uint8_t>& fresh, GlobalMap& global) {
  // Each fresh sensor's evidence goes into its own mass map (as the joint map would take it);
  // the fused map is then the rule's combination of all the sensors' maps on the cells that
  // changed: the conjunctive part over every map, the conflict resolved once.
  const std::size_t n = input.grids.size();
  const GridGeometry& gg = global.decision.geometry();
  const GridGeometry& lg = context().local_grid;
  const double keep = 1.0 - options_.forgetting;
  CellWindow window;
  for (std::size_t i = 0; i < n; ++i) {
    if (fresh[i] == 0) continue;
    const CellWindow w = input.observedWindow(i);
    window = window.united(w);
    float* const mo = global.layers.at(4 + 2 * i).grid.data().data();
    float* const mf = global.layers.at(5 + 2 * i).grid.data().data();
    std::vector<std::uint8_t> only(n, 0);
    only[i] = 1;
    const std::vector<Mass> table = massTable(only, cellsIn(w));
    const std::int32_t* const s = input.grids[i].data().data();
    input.forEachObservedCell(gg, lg, w, [&](long g, long c) {
      if (s[c] == kUnknown) return;
      const Mass now = massAt(table, input.grids, c, only);
      const Mass stored = discount({mo[g], mf[g], 1.0 - mo[g] - mf[g], 0.0}, keep);
      const Mass m = combinePair(stored, now, options_.rule);
      mo[g] = static_cast<float>(m.o);
      mf[g] = static_cast<float>(m.f);
    });
  }
  std::vector<const float*> mos(n), mfs(n);
  for (std::size_t i = 0; i < n; ++i) {
    mos[i] = global.layers.at(4 + 2 * i).grid.data().data();
    mfs[i] = global.layers.at(5 + 2 * i).grid.data().data();
  }
  float* const mo = global.layers.at(0).grid.data().data();
  float* const mf = global.layers.at(1).grid.data().data();
  float* const bet = global.layers.at(2).grid.data().data();
  float* const con = global.layers.at(3).grid.data().data();
  std::int32_t* const out = global.decision.data().data();
  input.forEachPastedCell(gg, lg, window, [&](long g, long /*c*/) {
    std::vector<Mass> maps(n);
    for (std::size_t i = 0; i < n; ++i) {
      maps[i] = {mos[i][g], mfs[i][g], 1.0 - mos[i][g] - mfs[i][g], 0.0};
    }
    const Mass m = combineMaps(maps, options_.rule);
    mo[g] = static_cast<float>(m.o);
    mf[g] = static_cast<float>(m.f);
    bet[g] = static_cast<float>(m.betP());
    con[g] = static_cast<float>(m.k);
    out[g] = decide(m);
  });
}

}  // namespace gridfuse::plugins

GRIDFUSE_PLUGIN(gridfuse::plugins::Evidential, gridfuse::plugins::evidentialInfo)
