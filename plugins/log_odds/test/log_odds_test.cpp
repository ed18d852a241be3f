#include <gtest/gtest.h>

#include <random>

#include "fusion_test_support.hpp"
#include "log_odds.hpp"
#include "plugin_test_support.hpp"

namespace gridfuse::plugins {
namespace {

using testing::contextFor;
using testing::gridOf;
using testing::paramsFrom;

LogOdds make(int n, const std::string& yaml, const GridGeometry& g) {
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back("S" + std::to_string(i));
  LogOdds lo;
  lo.configure(contextFor(g, names), paramsFrom(logOddsInfo().params, yaml));
  return lo;
}

constexpr int F = kFree, U = kUnknown;

TEST(LogOdds, SymmetricModelCancels) {
  // p_hit = 0.7, p_miss = 0.3: one hit and one miss give log-odds 0, neither above the threshold
  // nor below the free threshold → unknown; two hits occupied, two misses free.
  const std::vector<Grid> in{gridOf(1, 3, {1, 1, F}), gridOf(1, 3, {F, 4, F})};
  LogOdds lo = make(2, "{p_hit: 0.7, p_miss: 0.3}", in[0].geometry());
  const FusionOutput out = lo.fuse({0, in, {}});
  EXPECT_EQ(out.fused, gridOf(1, 3, {U, 1, F}));
  EXPECT_TRUE(out.evidence);
  EXPECT_EQ(out.occupied, 1);  // counted while fusing
  ASSERT_EQ(out.layers.size(), 1u);
  EXPECT_EQ(out.layers[0].name, "log_odds");
  const float l = static_cast<float>(logit(0.7));
  EXPECT_FLOAT_EQ(out.layers[0].grid(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(out.layers[0].grid(0, 1), 2 * l);
  EXPECT_FLOAT_EQ(out.layers[0].grid(0, 2), -2 * l);
  // Without layers (an accumulating instance) the same decision and no layer.
  const FusionOutput bare = lo.fuse({1, in, {}, {}, false});
  EXPECT_EQ(bare.fused, out.fused);
  EXPECT_TRUE(bare.layers.empty());
}

TEST(LogOdds, UnknownCellsContributeNothing) {
  // S0 marks cell 0 and saw cell 1 free; S1 observed nothing. Only S0's evidence counts: cell 0
  // occupied, cell 1 free, cell 2 (nobody saw it) unknown with log-odds exactly 0.
  const std::vector<Grid> in{gridOf(1, 3, {1, F, U}), gridOf(1, 3, {U, U, U})};
  const FusionOutput out = make(2, "{}", in[0].geometry()).fuse({0, in, {}});
  EXPECT_EQ(out.fused, gridOf(1, 3, {1, F, U}));
  EXPECT_FLOAT_EQ(out.layers[0].grid(0, 0), static_cast<float>(logit(0.7)));
  EXPECT_FLOAT_EQ(out.layers[0].grid(0, 1), static_cast<float>(logit(0.4)));
  EXPECT_FLOAT_EQ(out.layers[0].grid(0, 2), 0.0f);
  // `unknown_as: miss` is the binary-grid practice: every unmarked cell is a miss, so one hit
  // against one unobserved cell cancels to 0.7·0.4 odds < 1 → free, and cell 2 is free too.
  const FusionOutput old = make(2, "{unknown_as: miss}", in[0].geometry()).fuse({0, in, {}});
  EXPECT_EQ(old.fused, gridOf(1, 3, {1, F, F}));
}

TEST(LogOdds, FreeThresholdLeavesWeakEvidenceUnknown) {
  // One miss: P = 0.4. With free_threshold 0.3 that is not free enough → unknown.
  const std::vector<Grid> in{gridOf(1, 2, {F, 1})};
  EXPECT_EQ(make(1, "{free_threshold: 0.3}", in[0].geometry()).fuse({0, in, {}}).fused,
            gridOf(1, 2, {U, 1}));
  const auto ctx = contextFor(in[0].geometry(), {"S0"});
  EXPECT_EQ(testing::configureError<LogOdds>(logOddsInfo, ctx, "{free_threshold: 0.6}"),
            "test.yaml:1:26: params.free_threshold: must not exceed threshold");
}

TEST(LogOdds, AccumulatesFreshGridsIntoOneGlobalMap) {
  // A 1 × 2 local grid pasted at the origin of a 1 × 4 global map. Cycle 0: S0 hits cell 0 and
  // sees cell 1 free. Cycle 1: the same grid again but not fresh (the sensor published nothing
  // new) → no change. Cycle 2: fresh again → the log-odds double, up to the clamp.
  const GridGeometry local(1, 2, 5, {0, 0});
  LogOdds lo = make(1, "{clamp_max: 0.9}", local);
  ASSERT_TRUE(lo.canAccumulate());
  GlobalMap global{Grid(GridGeometry(1, 4, 5, {0, 0})), lo.globalLayers()};
  ASSERT_EQ(global.layers.size(), 1u);
  global.layers[0].grid = WeightGrid(global.decision.geometry(), global.layers[0].neutral);
  const std::vector<Grid> in{gridOf(1, 2, {3, F})};
  const std::vector<std::uint8_t> fresh{1}, stale{0};
  const auto step = [&](int cycle, const std::vector<std::uint8_t>& f) {
    const FusionInput input{cycle, in, {}, f};
    lo.accumulate(input, lo.fuse(input), global);
  };
  const float hit = static_cast<float>(logit(0.7)), miss = static_cast<float>(logit(0.4));
  step(0, fresh);
  EXPECT_EQ(global.decision, gridOf(1, 4, {1, F, U, U}));
  EXPECT_FLOAT_EQ(global.layers[0].grid(0, 0), hit);
  step(1, stale);
  EXPECT_FLOAT_EQ(global.layers[0].grid(0, 0), hit);
  EXPECT_FLOAT_EQ(global.layers[0].grid(0, 1), miss);
  step(2, fresh);
  EXPECT_FLOAT_EQ(global.layers[0].grid(0, 0), std::min(2 * hit, static_cast<float>(logit(0.9))));
  EXPECT_FLOAT_EQ(global.layers[0].grid(0, 1), 2 * miss);
  EXPECT_FLOAT_EQ(global.layers[0].grid(0, 2), 0.0f);
  EXPECT_EQ(global.decision, gridOf(1, 4, {1, F, U, U}));
}

TEST(LogOdds, PerSensorMapsAreClampedOnTheirOwnThenSummed) {
  // S0 hits cell 0 four times (its own map clamps at logit 0.9); then S1 sees it free once.
  // Map-level fusion: clamp(clamp(4·hit) + miss) = lmax + miss. One joint map that takes S1's
  // miss first clamps the running sum only at the end: clamp(miss + 4·hit) = lmax.
  const GridGeometry local(1, 1, 5, {0, 0});
  const float hit = static_cast<float>(logit(0.7)), miss = static_cast<float>(logit(0.4));
  const float lmax = static_cast<float>(logit(0.9));
  LogOdds per = make(2, "{clamp_max: 0.9, maps: per_sensor}", local);
  GlobalMap global{Grid(local), per.globalLayers()};
  ASSERT_EQ(global.layers.size(), 3u);
  EXPECT_EQ(global.layers[1].name, "log_odds_1");
  EXPECT_EQ(global.layers[2].kind, Layer::Kind::kState);
  for (Layer& l : global.layers) l.grid = WeightGrid(local, l.neutral);
  const std::vector<Grid> s0{gridOf(1, 1, {1}), gridOf(1, 1, {U})};
  const std::vector<Grid> s1{gridOf(1, 1, {U}), gridOf(1, 1, {F})};
  const std::vector<std::uint8_t> first{1, 0}, second{0, 1};
  for (int c = 0; c < 4; ++c) {
    const FusionInput in{c, s0, {}, first};
    per.accumulate(in, per.fuse(in), global);
  }
  const FusionInput last{4, s1, {}, second};
  per.accumulate(last, per.fuse(last), global);
  EXPECT_FLOAT_EQ(global.layers[1].grid(0, 0), lmax);  // 4·hit = 3.39 clamped at 2.197
  EXPECT_FLOAT_EQ(global.layers[2].grid(0, 0), miss);
  EXPECT_FLOAT_EQ(global.layers[0].grid(0, 0), lmax + miss);
  // The joint map with the miss first: clamp(miss + 3 hits) = lmax.
  LogOdds joint = make(2, "{clamp_max: 0.9}", local);
  GlobalMap j{Grid(local), joint.globalLayers()};
  for (Layer& l : j.layers) l.grid = WeightGrid(local, l.neutral);
  joint.accumulate(last, joint.fuse(last), j);
  for (int c = 0; c < 4; ++c) {
    const FusionInput in{c, s0, {}, first};
    joint.accumulate(in, joint.fuse(in), j);
  }
  EXPECT_FLOAT_EQ(j.layers[0].grid(0, 0), lmax);
  EXPECT_LT(global.layers[0].grid(0, 0), j.layers[0].grid(0, 0));
  // With one sensor the two are the same map.
  LogOdds one = make(1, "{maps: per_sensor}", local), same = make(1, "{}", local);
  GlobalMap a{Grid(local), one.globalLayers()}, b{Grid(local), same.globalLayers()};
  for (GlobalMap* g : {&a, &b})
    for (Layer& l : g->layers) l.grid = WeightGrid(local, l.neutral);
  const std::vector<Grid> only{gridOf(1, 1, {1})};
  const std::vector<std::uint8_t> fresh{1};
  for (int c = 0; c < 5; ++c) {
    const FusionInput in{c, only, {}, fresh};
    one.accumulate(in, one.fuse(in), a);
    same.accumulate(in, same.fuse(in), b);
  }
  EXPECT_EQ(a.layers[0].grid(0, 0), b.layers[0].grid(0, 0));
  EXPECT_EQ(a.decision, b.decision);
  EXPECT_GT(4 * hit, lmax);
}

TEST(LogOdds, ClampingBoundsTheEvidence) {
  // Five misses then two hits: without clamping −5·0.847 + 2·0.847 < 0 (empty); with the lower
  // bound logit(0.3) = −0.847 the misses saturate and two hits win (−0.847 + 1.695 > 0).
  std::vector<Grid> in(5, gridOf(1, 1, {F}));
  in.push_back(gridOf(1, 1, {1}));
  in.push_back(gridOf(1, 1, {1}));
  const GridGeometry g = in[0].geometry();
  EXPECT_EQ(make(7, "{p_hit: 0.7, p_miss: 0.3, clamp_min: 0.3}", g).fuse({0, in, {}}).fused,
            gridOf(1, 1, {1}));
  EXPECT_EQ(make(7, "{p_hit: 0.7, p_miss: 0.3, clamp_min: 0.01}", g).fuse({0, in, {}}).fused,
            gridOf(1, 1, {F}));
}

TEST(LogOdds, MonotoneInTheVotes) {
  const unsigned seed = 6502;  // fixed, printed on failure
  std::mt19937 rng(seed);
  const GridGeometry g(8, 8, 5, {0, 0});
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Grid> in;
    for (int k = 0; k < 5; ++k) {
      Grid x(g);
      for (long c = 0; c < g.cells(); ++c) x.data()(c) = static_cast<int>(rng() % 3) - 1;
      in.push_back(x);
    }
    const std::string yaml = "{p_hit: 0.8, p_miss: 0.35, threshold: 0.6}";
    const Grid before = make(5, yaml, g).fuse({0, in, {}}).fused;
    const int k = static_cast<int>(rng() % 5);
    in[static_cast<std::size_t>(k)].fill(1);  // one sensor now marks every cell
    // Decisions are ordered free < unknown < occupied, and more evidence never moves one down.
    const Grid after = make(5, yaml, g).fuse({0, in, {}}).fused;
    ASSERT_TRUE((after.data() >= before.data()).all()) << "seed " << seed << " trial " << trial;
  }
}

TEST(LogOdds, PerSensorWeightsAndOnlineReliability) {
  const std::vector<Grid> in{gridOf(1, 2, {1, F}), gridOf(1, 2, {1, 1})};
  const GridGeometry g = in[0].geometry();
  // S1 weighted 0: only S0 counts → (occupied, free).
  EXPECT_EQ(make(2, "{sensors: {S1: {weight: 0}}}", g).fuse({0, in, {}}).fused,
            gridOf(1, 2, {1, F}));
  // Online: S0 agrees with the fused map (UM = 1), S1 does not (UM = 0) → S1's weight drops.
  LogOdds lo = make(2, "{reliability: type1_um, sensors: {S1: {weight: 0.2}}}", g);
  (void)lo.fuse({0, in, {}});
  const FusionOutput second = lo.fuse({1, in, {}});
  EXPECT_DOUBLE_EQ(second.sensors[0].weight, 1.0);
  EXPECT_NEAR(second.sensors[1].weight, 0.1, 1e-6);  // (0 + 0.2) / 2
}

TEST(LogOdds, UnknownSensorIsAnError) {
  const auto ctx = contextFor(GridGeometry(1, 1, 5, {0, 0}), {"US1"});
  EXPECT_EQ(
      testing::configureError<LogOdds>(logOddsInfo, ctx, "{sensors: {US9: {weight: 1}}}"),
      "test.yaml:1:20: params.sensors.US9: unknown key (did you mean 'US1'?); allowed keys: 'US1'");
}

TEST(LogOdds, VectorLanesAndTailDecideAlike) {
  testing::expectFusionIndependentOfCellPosition<LogOdds>(logOddsInfo, {"S0", "S1", "S2", "S3"},
                                                          "{p_miss: 0.45}");
}

TEST(LogOdds, ABlockPasteAddsWhatTheCellByCellUpdateAdds) {
  // Local grids at the map's heading are pasted a row of consecutive cells at a time. The same
  // cycles pasted turned by 3e-9 rad (not a block: the general update, cell by cell, through the
  // same cells) must leave the same log-odds and decisions, bit for bit, clamps included.
  const GridGeometry local(37, 29, 5, {-90, -70});
  const GridGeometry global(70, 61, 5, {-200, -150});
  std::mt19937 rng(11);
  const auto run = [&](double yaw) {
    std::mt19937 r = rng;
    LogOdds lo = make(3, "{clamp_min: 0.2, clamp_max: 0.85}", local);
    GlobalMap map{Grid(global), lo.globalLayers()};
    map.layers[0].grid = WeightGrid(global, map.layers[0].neutral);
    for (int cycle = 0; cycle < 8; ++cycle) {
      std::vector<Grid> in(3, Grid(local));
      for (Grid& g : in) {  // each sensor observes a box of its own
        const int r0 = static_cast<int>(r() % 10), c0 = static_cast<int>(r() % 9);
        for (int i = r0; i < r0 + 25; ++i)
          for (int j = c0; j < c0 + 19; ++j) g(i, j) = static_cast<int>(r() % 4) - 1;
      }
      std::vector<std::uint8_t> fresh(3);
      for (auto& f : fresh) f = r() % 4 != 0 ? 1 : 0;
      const Pose2D pose{static_cast<double>(r() % 200) - 100.0 + 0.3,
                        static_cast<double>(r() % 150) - 75.0 - 0.2, yaw};
      const FusionInput input{cycle, in, pose, fresh};
      lo.accumulate(input, lo.fuse(input), map);
    }
    return map;
  };
  ASSERT_TRUE(isBlockPaste(global, local, {0, 0, 0}));
  ASSERT_FALSE(isBlockPaste(global, local, {0, 0, 3e-9}));
  const GlobalMap block = run(0.0), cells = run(3e-9);
  EXPECT_EQ(block.decision, cells.decision);
  EXPECT_EQ(block.layers[0].grid, cells.layers[0].grid);
  const float lmax = static_cast<float>(logit(0.85));
  long occupied = 0, free = 0, clamped = 0;
  for (long c = 0; c < global.cells(); ++c) {
    occupied += block.decision.data()(c) > 0 ? 1 : 0;
    free += block.decision.data()(c) == kFree ? 1 : 0;
    clamped += block.layers[0].grid.data()(c) == lmax ? 1 : 0;
  }
  EXPECT_GT(occupied, 100);
  EXPECT_GT(free, 100);
  EXPECT_GT(clamped, 10);
}

TEST(LogOdds, ObservedWindowsChangeNothing) {
  testing::expectObservedWindowsChangeNothing<LogOdds>(logOddsInfo, {"A", "B", "C"}, "{}");
  testing::expectObservedWindowsChangeNothing<LogOdds>(logOddsInfo, {"A", "B", "C"},
                                                       "{unknown_as: miss}");
  testing::expectObservedWindowsChangeNothing<LogOdds>(logOddsInfo, {"A", "B", "C"},
                                                       "{reliability: type1_um}");
}

}  // namespace
}  // namespace gridfuse::plugins
