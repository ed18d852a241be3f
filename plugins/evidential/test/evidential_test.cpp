#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

#include "evidential.hpp"
#include "fusion_test_support.hpp"
#include "masses.hpp"
#include "plugin_test_support.hpp"

namespace gridfuse::plugins {
namespace {

using testing::contextFor;
using testing::gridOf;
using testing::paramsFrom;

constexpr int F = kFree, U = kUnknown;
constexpr double kTol = 1e-12;

void expectMass(const Mass& m, double o, double f, double u, double k) {
  EXPECT_NEAR(m.o, o, kTol);
  EXPECT_NEAR(m.f, f, kTol);
  EXPECT_NEAR(m.u, u, kTol);
  EXPECT_NEAR(m.k, k, kTol);
  EXPECT_NEAR(m.o + m.f + m.u, 1.0, kTol);
}

// m1 = (O 0.6, Ω 0.4), m2 = (F 0.5, Ω 0.5). Conjunctive: O 0.3, F 0.2, Ω 0.2, ∅ (conflict) 0.3.
const std::vector<Source> kTwo{{0.6, true}, {0.5, false}};

TEST(Masses, DempsterNormalisesTheConflictAway) {
  expectMass(combineSources(kTwo, CombinationRule::kDempster), 0.3 / 0.7, 0.2 / 0.7, 0.2 / 0.7,
             0.3);
}

TEST(Masses, YagerGivesTheConflictToIgnorance) {
  expectMass(combineSources(kTwo, CombinationRule::kYager), 0.3, 0.2, 0.5, 0.3);
}

TEST(Masses, Pcr6ReturnsTheConflictToItsSources) {
  // The product 0.6 · 0.5 goes back in proportion 0.6 : 0.5.
  expectMass(combineSources(kTwo, CombinationRule::kPcr6), 0.3 + 0.3 * 0.6 / 1.1,
             0.2 + 0.3 * 0.5 / 1.1, 0.2, 0.3);
  // Three sources (O 0.6, O 0.5, F 0.4), every product by hand: the non-conflicting ones give
  // Ω 0.12, O 0.18 + 0.12 + 0.18, F 0.08; the conflicting {1,3} (0.12, Ω of source 2 0.5 in the
  // denominator 1.5), {2,3} (0.08, denominator 0.4 + 0.5 + 0.4) and {1,2,3} (0.12, 1.5) go back.
  const std::vector<Source> three{{0.6, true}, {0.5, true}, {0.4, false}};
  const double o = 0.18 + 0.12 + 0.18 + 0.12 * 0.6 / 1.5 + 0.08 * 0.5 / 1.3 + 0.12 * 1.1 / 1.5;
  const double f = 0.08 + 0.12 * 0.4 / 1.5 + 0.08 * 0.4 / 1.3 + 0.12 * 0.4 / 1.5;
  const double u = 0.12 + 0.12 * 0.5 / 1.5 + 0.08 * 0.4 / 1.3;
  expectMass(combineSources(three, CombinationRule::kPcr6), o, f, u, 0.32);
  // Without conflict PCR6 is the conjunctive rule: O 0.6 and O 0.5 → O 0.8.
  const std::vector<Source> agree{{0.6, true}, {0.5, true}};
  expectMass(combineSources(agree, CombinationRule::kPcr6), 0.8, 0, 0.2, 0);
}

TEST(Masses, TotalConflict) {
  const std::vector<Source> certain{{1.0, true}, {1.0, false}};
  // Dempster cannot normalise: vacuous, K = 1. Yager: all to ignorance. PCR6: half each.
  expectMass(combineSources(certain, CombinationRule::kDempster), 0, 0, 1, 1);
  expectMass(combineSources(certain, CombinationRule::kYager), 0, 0, 1, 1);
  expectMass(combineSources(certain, CombinationRule::kPcr6), 0.5, 0.5, 0, 1);
  expectMass(combinePair({1, 0, 0, 0}, {0, 1, 0, 0}, CombinationRule::kDempster), 0, 0, 1, 1);
}

TEST(Masses, PairMatchesSourcesAndDiscounting) {
  for (const auto rule :
       {CombinationRule::kDempster, CombinationRule::kYager, CombinationRule::kPcr6}) {
    const std::vector<Source> first{kTwo[0]}, second{kTwo[1]};
    const Mass a = combineSources(first, rule), b = combineSources(second, rule);
    const Mass pair = combinePair(a, b, rule), direct = combineSources(kTwo, rule);
    expectMass(pair, direct.o, direct.f, direct.u, direct.k);
  }
  expectMass(discount({0.6, 0.2, 0.2, 0}, 0.5), 0.3, 0.1, 0.6, 0);
  expectMass(discount({0.6, 0.2, 0.2, 0}, 0.0), 0, 0, 1, 0);
}

Evidential make(int n, const std::string& yaml, const GridGeometry& g) {
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back("S" + std::to_string(i));
  Evidential e;
  e.configure(contextFor(g, names), paramsFrom(evidentialInfo().params, yaml));
  return e;
}

TEST(Evidential, FusesEvidenceGridsWithEachRule) {
  // Cell 0: S0 occupied against S1 free (the example above); cell 1: both free; cell 2: nobody
  // observed it; cell 3: S0 occupied only.
  const std::vector<Grid> in{gridOf(1, 4, {1, F, U, 7}), gridOf(1, 4, {F, F, U, U})};
  const GridGeometry g = in[0].geometry();
  const auto run = [&](const std::string& rule) {
    return make(2, "{m_occupied: 0.6, m_free: 0.5, rule: " + rule + "}", g).fuse({0, in, {}});
  };
  const FusionOutput d = run("dempster"), y = run("yager"), p = run("pcr6");
  for (const FusionOutput* o : {&d, &y, &p}) {
    EXPECT_TRUE(o->evidence);
    EXPECT_EQ(o->occupied, countOccupied(o->fused));  // counted while fusing
    ASSERT_EQ(o->layers.size(), 2u);
    EXPECT_EQ(o->layers[0].name, "probability");
    EXPECT_EQ(o->layers[1].name, "conflict");
    EXPECT_EQ(o->fused, gridOf(1, 4, {1, F, U, 1}));
    EXPECT_FLOAT_EQ(o->layers[0].grid(0, 1), 0.125f);  // two free sources: F 0.75, Ω 0.25
    EXPECT_FLOAT_EQ(o->layers[0].grid(0, 2), 0.5f);    // vacuous
    EXPECT_FLOAT_EQ(o->layers[0].grid(0, 3), 0.8f);    // 0.6 + 0.4 / 2
    EXPECT_FLOAT_EQ(o->layers[1].grid(0, 0), 0.3f);
    EXPECT_FLOAT_EQ(o->layers[1].grid(0, 1), 0.0f);
  }
  // BetP = m(O) + m(Ω) / 2 of each rule's result on cell 0.
  EXPECT_FLOAT_EQ(d.layers[0].grid(0, 0), static_cast<float>(0.3 / 0.7 + 0.1 / 0.7));
  EXPECT_FLOAT_EQ(y.layers[0].grid(0, 0), 0.55f);
  EXPECT_FLOAT_EQ(p.layers[0].grid(0, 0), static_cast<float>(0.3 + 0.18 / 1.1 + 0.1));
  // Without layers (an accumulating instance) the same decision and no layer.
  const FusionOutput bare =
      make(2, "{m_occupied: 0.6, m_free: 0.5}", g).fuse({0, in, {}, {}, false});
  EXPECT_EQ(bare.fused, d.fused);
  EXPECT_TRUE(bare.layers.empty());
  // A stricter threshold leaves the conflicting cell unknown (BetP 0.57 < 0.6).
  EXPECT_EQ(make(2, "{m_occupied: 0.6, m_free: 0.5, threshold: 0.6}", g).fuse({0, in, {}}).fused,
            gridOf(1, 4, {U, F, U, 1}));
}

TEST(Evidential, DiscountingFixedAndLearnt) {
  // Reliability 0.5 halves the committed mass: m(O) = 0.4, BetP = 0.4 + 0.6 / 2 = 0.7.
  const std::vector<Grid> one{gridOf(1, 1, {1})};
  const FusionOutput o =
      make(1, "{m_occupied: 0.8, sensors: {S0: {reliability: 0.5}}}", one[0].geometry())
          .fuse({0, one, {}});
  EXPECT_FLOAT_EQ(o.layers[0].grid(0, 0), 0.7f);
  EXPECT_DOUBLE_EQ(o.sensors[0].weight, 0.5);
  // Learnt: S0 agrees with the fused map (UM 1), S1 marks a cell the fusion leaves free (its
  // UM is 0), so S1's reliability falls from 0.2 towards 0 as AdpWA's weights do.
  const std::vector<Grid> in{gridOf(1, 2, {1, F}), gridOf(1, 2, {1, 1})};
  Evidential e = make(2, "{discounting: type1_um, m_free: 0.9, sensors: {S1: {reliability: 0.2}}}",
                      in[0].geometry());
  (void)e.fuse({0, in, {}});
  const FusionOutput second = e.fuse({1, in, {}});
  EXPECT_DOUBLE_EQ(second.sensors[0].weight, 1.0);
  EXPECT_NEAR(second.sensors[1].weight, 0.1, 1e-12);  // two-point mean of 0.2 and 0
}

TEST(Evidential, MatchedParameterisationEqualsTheBayesianProbability) {
  // l_hit 2.0 → m(O) = tanh(1) = 0.7616, l_free −0.5 → m(F) = tanh(0.25) = 0.2449; one
  // observation's BetP is then the logistic of its log-odds.
  const std::vector<Grid> in{gridOf(1, 2, {1, F})};
  const FusionOutput o = make(1, "{parameterisation: matched}", in[0].geometry()).fuse({0, in, {}});
  const auto sigmoid = [](double l) { return 1.0 / (1.0 + std::exp(-l)); };
  EXPECT_NEAR(o.layers[0].grid(0, 0), sigmoid(2.0), 1e-6);
  EXPECT_NEAR(o.layers[0].grid(0, 1), sigmoid(-0.5), 1e-6);
  EXPECT_NEAR(std::tanh(1.0), 0.7616, 1e-4);
  EXPECT_NEAR(std::tanh(0.25), 0.2449, 1e-4);
}

TEST(Evidential, AccumulatesWithForgetting) {
  const GridGeometry local(1, 1, 5, {0, 0});
  Evidential e = make(1, "{m_occupied: 0.6, forgetting: 0.5}", local);
  GlobalMap global{Grid(GridGeometry(1, 2, 5, {0, 0})), e.globalLayers()};
  ASSERT_EQ(global.layers.size(), 4u);
  for (Layer& l : global.layers) l.grid = WeightGrid(global.decision.geometry(), l.neutral);
  const std::vector<Grid> in{gridOf(1, 1, {1})};
  const auto step = [&](std::uint8_t fresh) {
    const std::vector<std::uint8_t> f{fresh};
    const FusionInput input{0, in, {}, f};
    e.accumulate(input, e.fuse(input), global);
  };
  step(1);  // vacuous map, discounted, combined with O 0.6 → O 0.6
  EXPECT_FLOAT_EQ(global.layers[0].grid(0, 0), 0.6f);
  EXPECT_EQ(global.decision, gridOf(1, 2, {1, U}));
  step(0);  // nothing new: unchanged
  EXPECT_FLOAT_EQ(global.layers[0].grid(0, 0), 0.6f);
  step(1);  // O 0.3 after forgetting half, with O 0.6: 0.3 + 0.7 · 0.6 = 0.72
  EXPECT_FLOAT_EQ(global.layers[0].grid(0, 0), 0.72f);
  EXPECT_FLOAT_EQ(global.layers[2].grid(0, 0), 0.86f);  // BetP
  EXPECT_FLOAT_EQ(global.layers[2].grid(0, 1), 0.5f);   // never observed
}

TEST(Masses, MapsCombineConjunctivelyThenResolveOnce) {
  // Three maps of one cell: (O .6), (F .5), (O .3). Dempster's rule is associative, so one
  // combination of all three equals pairwise combination; Yager's is not: the conflict of the
  // first pair goes to Ω before the third map sees it.
  const std::vector<Mass> maps{{0.6, 0, 0.4, 0}, {0, 0.5, 0.5, 0}, {0.3, 0, 0.7, 0}};
  const Mass d = combineMaps(maps, CombinationRule::kDempster);
  const Mass dp = combinePair(combinePair(maps[0], maps[1], CombinationRule::kDempster), maps[2],
                              CombinationRule::kDempster);
  EXPECT_NEAR(d.o, dp.o, kTol);
  EXPECT_NEAR(d.f, dp.f, kTol);
  // Conjunctive over all three: O = 1 − 0.4·0.7 = 0.72 before F, times 0.5 → 0.36; F 0.5·0.28 =
  // 0.14; Ω 0.14; ∅ 0.36. Yager: Ω 0.14 + 0.36 = 0.5.
  const Mass y = combineMaps(maps, CombinationRule::kYager);
  expectMass(y, 0.36, 0.14, 0.5, 0.36);
  const Mass yp = combinePair(combinePair(maps[0], maps[1], CombinationRule::kYager), maps[2],
                              CombinationRule::kYager);
  EXPECT_GT(std::abs(yp.o - y.o), 0.01);
  expectMass(combineMaps({}, CombinationRule::kYager), 0, 0, 1, 0);
}

TEST(Evidential, PerSensorMapsCombineAtTheEnd) {
  // S0 marks the cell occupied, S1 free, in separate cycles; each has its own map and the fused
  // map is their combination (Yager: the conflict to Ω), whatever order they came in.
  const GridGeometry local(1, 1, 5, {0, 0});
  Evidential e = make(2,
                      "{rule: yager, m_occupied: 0.6, m_free: 0.5, forgetting: 0, "
                      "maps: per_sensor}",
                      local);
  GlobalMap global{Grid(local), e.globalLayers()};
  ASSERT_EQ(global.layers.size(), 8u);
  EXPECT_EQ(global.layers[6].name, "m_occupied_2");
  for (Layer& l : global.layers) l.grid = WeightGrid(local, l.neutral);
  const std::vector<Grid> a{gridOf(1, 1, {1}), gridOf(1, 1, {U})};
  const std::vector<Grid> b{gridOf(1, 1, {U}), gridOf(1, 1, {F})};
  const std::vector<std::uint8_t> first{1, 0}, second{0, 1};
  const FusionInput in0{0, a, {}, first}, in1{1, b, {}, second};
  e.accumulate(in0, e.fuse(in0), global);
  EXPECT_FLOAT_EQ(global.layers[0].grid(0, 0), 0.6f);
  e.accumulate(in1, e.fuse(in1), global);
  EXPECT_FLOAT_EQ(global.layers[4].grid(0, 0), 0.6f);   // S0's own map
  EXPECT_FLOAT_EQ(global.layers[7].grid(0, 0), 0.5f);   // S1's own map: m(F)
  EXPECT_FLOAT_EQ(global.layers[0].grid(0, 0), 0.3f);   // O .6 · Ω .5
  EXPECT_FLOAT_EQ(global.layers[1].grid(0, 0), 0.2f);   // Ω .4 · F .5
  EXPECT_FLOAT_EQ(global.layers[3].grid(0, 0), 0.3f);   // conflict .6 · .5
  EXPECT_FLOAT_EQ(global.layers[2].grid(0, 0), 0.55f);  // BetP = 0.3 + 0.5 / 2
}

TEST(Evidential, ConfigurationErrors) {
  const auto ctx = contextFor(GridGeometry(1, 1, 5, {0, 0}), {"US1"});
  EXPECT_EQ(testing::configureError<Evidential>(evidentialInfo, ctx,
                                                "{sensors: {US1: {reliability: 2}}}"),
            "test.yaml:1:39: params.sensors.US1.reliability: must be within [0, 1]");
  EXPECT_EQ(testing::configureError<Evidential>(evidentialInfo, ctx, "{free_threshold: 0.7}"),
            "test.yaml:1:26: params.free_threshold: must not exceed threshold");
}

// `n` random grids (cells from kFree to `max_count`), and the same after `silent` grids that
// observe nothing (first: PCR6 combines per-sensor maps pairwise in order, and the conflict it
// reports is the last pair's).
std::pair<std::vector<Grid>, std::vector<Grid>> withSilent(std::mt19937& rng, int n, int silent,
                                                           int max_count, const GridGeometry& g) {
  std::uniform_int_distribution<int> cell(kFree, max_count);
  std::vector<Grid> some;
  for (int k = 0; k < n; ++k) {
    Grid grid(g);
    for (long c = 0; c < grid.data().size(); ++c) grid.data().data()[c] = cell(rng);
    some.push_back(grid);
  }
  std::vector<Grid> more(static_cast<std::size_t>(silent), Grid(g));
  more.insert(more.end(), some.begin(), some.end());
  return {some, more};
}

// Two instances, one over `n` sensors and one over the same and `silent` sensors that observe
// nothing, fused or accumulated with each rule on the same cells: a sensor that observes nothing
// adds nothing, so both must give the same bits (with learnt reliabilities, different per sensor
// after a cycle; and, accumulating, some sensors stale). Used with one instance taking the table
// of sensor states and the other combining the sensors cell by cell.
void expectTableAndDirectAlike(int n, int silent, const GridGeometry& g) {
  std::mt19937 rng(5);
  const auto [some, more] = withSilent(rng, n, silent, 3, g);
  const long cells = static_cast<long>(g.rows()) * g.cols();
  ASSERT_NE(Evidential::tabulates(static_cast<std::size_t>(n), cells),
            Evidential::tabulates(static_cast<std::size_t>(n + silent), cells));
  for (const char* rule : {"dempster", "yager", "pcr6"}) {
    const std::string yaml = std::string("{rule: ") + rule + ", discounting: type1_um}";
    Evidential a = make(n, yaml, g), b = make(n + silent, yaml, g);
    for (int cycle = 0; cycle < 3; ++cycle) {
      const FusionOutput x = a.fuse({cycle, some, {}}), y = b.fuse({cycle, more, {}});
      EXPECT_EQ(x.fused, y.fused) << rule << " cycle " << cycle;
      ASSERT_EQ(x.layers.size(), y.layers.size());
      for (std::size_t l = 0; l < x.layers.size(); ++l)
        EXPECT_TRUE(x.layers[l].grid == y.layers[l].grid) << rule << " layer " << l;
    }
  }
  for (const char* rule : {"dempster", "yager", "pcr6"}) {
    for (const char* maps : {"joint", "per_sensor"}) {
      const std::string yaml =
          std::string("{rule: ") + rule + ", forgetting: 0.2, maps: " + maps + "}";
      Evidential a = make(n, yaml, g), b = make(n + silent, yaml, g);
      GlobalMap ga{Grid(g), a.globalLayers()}, gb{Grid(g), b.globalLayers()};
      for (Layer& l : ga.layers) l.grid = WeightGrid(g, l.neutral);
      for (Layer& l : gb.layers) l.grid = WeightGrid(g, l.neutral);
      for (int cycle = 0; cycle < 4; ++cycle) {
        const auto [fresh_some, fresh_more] = withSilent(rng, n, silent, 2, g);
        std::vector<std::uint8_t> fresh_a(static_cast<std::size_t>(n), 1);
        fresh_a[1] = 0;
        fresh_a[static_cast<std::size_t>(n) - 2] = static_cast<std::uint8_t>(cycle % 2);
        std::vector<std::uint8_t> fresh_b(static_cast<std::size_t>(silent), 1);
        fresh_b.insert(fresh_b.end(), fresh_a.begin(), fresh_a.end());
        const FusionInput x{cycle, fresh_some, {}, fresh_a}, y{cycle, fresh_more, {}, fresh_b};
        a.accumulate(x, a.fuse(x), ga);
        b.accumulate(y, b.fuse(y), gb);
        EXPECT_TRUE(ga.decision == gb.decision) << rule << " " << maps << " cycle " << cycle;
        // Every layer; the per-sensor maps of b begin with the silent sensors'.
        for (std::size_t l = 0; l < ga.layers.size(); ++l) {
          const std::size_t lb = l < 4 ? l : l + 2 * static_cast<std::size_t>(silent);
          EXPECT_TRUE(ga.layers[l].grid == gb.layers[lb].grid) << rule << " " << maps << " " << l;
        }
      }
    }
  }
}

TEST(Evidential, TabulatesForFewSensorsOrManyCells) {
  EXPECT_TRUE(Evidential::tabulates(6, 1));
  EXPECT_FALSE(Evidential::tabulates(7, 28L * 48));  // 2,187 states, 1,344 cells
  EXPECT_TRUE(Evidential::tabulates(7, 2187L * 8));  // eight cells per state
  EXPECT_FALSE(Evidential::tabulates(7, 2187L * 8 - 1));
  EXPECT_TRUE(Evidential::tabulates(10, 1000L * 1000));   // 59,049 states
  EXPECT_FALSE(Evidential::tabulates(11, 4000L * 4000));  // past kMaxTabulated
}

TEST(Evidential, TabulatedStatesGiveTheDirectMasses) {
  // Six sensors through the table, seven (one silent) directly, on a small grid; seven through
  // the table, eleven (four silent) directly, on a grid of more cells than 8 × 3^7.
  expectTableAndDirectAlike(6, 1, GridGeometry(9, 13, 5.0, {0.0, 0.0}));
  expectTableAndDirectAlike(7, 4, GridGeometry(140, 130, 5.0, {0.0, 0.0}));
}

TEST(Evidential, VectorLanesAndTailDecideAlike) {
  for (const char* rule : {"{rule: dempster}", "{rule: yager}", "{rule: pcr6}"}) {
    testing::expectFusionIndependentOfCellPosition<Evidential>(evidentialInfo,
                                                               {"S0", "S1", "S2", "S3"}, rule);
  }
}

TEST(Evidential, ObservedWindowsChangeNothing) {
  testing::expectObservedWindowsChangeNothing<Evidential>(evidentialInfo, {"A", "B", "C"},
                                                          "{rule: dempster}");
  testing::expectObservedWindowsChangeNothing<Evidential>(evidentialInfo, {"A", "B", "C"},
                                                          "{rule: pcr6, discounting: type1_um}");
}

}  // namespace
}  // namespace gridfuse::plugins
