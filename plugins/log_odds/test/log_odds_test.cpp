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

TEST(LogOdds, SymmetricModelCancels) {
  // p_hit = 0.7, p_miss = 0.3: one hit and one miss give log-odds 0 = the threshold → empty.
  const std::vector<Grid> in{gridOf(1, 3, {1, 1, 0}), gridOf(1, 3, {0, 4, 0})};
  LogOdds lo = make(2, "{p_hit: 0.7, p_miss: 0.3}", in[0].geometry());
  EXPECT_EQ(lo.fuse({0, in, {}}).fused, gridOf(1, 3, {0, 1, 0}));
}

TEST(LogOdds, ClampingBoundsTheEvidence) {
  // Five misses then two hits: without clamping −5·0.847 + 2·0.847 < 0 (empty); with the lower
  // bound logit(0.3) = −0.847 the misses saturate and two hits win (−0.847 + 1.695 > 0).
  std::vector<Grid> in(5, gridOf(1, 1, {0}));
  in.push_back(gridOf(1, 1, {1}));
  in.push_back(gridOf(1, 1, {1}));
  const GridGeometry g = in[0].geometry();
  EXPECT_EQ(make(7, "{p_hit: 0.7, p_miss: 0.3, clamp_min: 0.3}", g).fuse({0, in, {}}).fused,
            gridOf(1, 1, {1}));
  EXPECT_EQ(make(7, "{p_hit: 0.7, p_miss: 0.3, clamp_min: 0.01}", g).fuse({0, in, {}}).fused,
            gridOf(1, 1, {0}));
}

TEST(LogOdds, MonotoneInTheVotes) {
  const unsigned seed = 6502;  // fixed, printed on failure
  std::mt19937 rng(seed);
  const GridGeometry g(8, 8, 5, {0, 0});
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Grid> in;
    for (int k = 0; k < 5; ++k) {
      Grid x(g);
      for (long c = 0; c < g.cells(); ++c) x.data()(c) = static_cast<int>(rng() % 2);
      in.push_back(x);
    }
    const std::string yaml = "{p_hit: 0.8, p_miss: 0.35, threshold: 0.6}";
    const Grid before = make(5, yaml, g).fuse({0, in, {}}).fused;
    const int k = static_cast<int>(rng() % 5);
    in[static_cast<std::size_t>(k)].fill(1);  // one sensor now marks every cell
    const Grid after = make(5, yaml, g).fuse({0, in, {}}).fused;
    ASSERT_TRUE((after.data() >= before.data()).all()) << "seed " << seed << " trial " << trial;
  }
}

TEST(LogOdds, PerSensorWeightsAndOnlineReliability) {
  const std::vector<Grid> in{gridOf(1, 2, {1, 0}), gridOf(1, 2, {1, 1})};
  const GridGeometry g = in[0].geometry();
  // S1 weighted 0: only S0 counts → (1, 0).
  EXPECT_EQ(make(2, "{sensors: {S1: {weight: 0}}}", g).fuse({0, in, {}}).fused,
            gridOf(1, 2, {1, 0}));
  // Online: S0 agrees with the fused map (UM = 1), S1 does not (UM = 0) → S1's weight drops.
  LogOdds lo = make(2, "{reliability: type1_um, sensors: {S1: {weight: 0.2}}}", g);
  (void)lo.fuse({0, in, {}});
  const FusionOutput second = lo.fuse({1, in, {}});
  EXPECT_DOUBLE_EQ(second.sensors[0].weight, 1.0);
  EXPECT_NEAR(second.sensors[1].weight, 0.1, 1e-6);  // (0 + 0.2) / 2
}

TEST(LogOdds, UnknownSensorIsAnError) {
  const auto ctx = contextFor(GridGeometry(1, 1, 5, {0, 0}), {"US1"});
  EXPECT_EQ(testing::configureError<LogOdds>(logOddsInfo, ctx, "{sensors: {US9: {weight: 1}}}"),
            "test.yaml:1:20: params.sensors.US9: unknown key; allowed keys: 'US1'");
}

TEST(LogOdds, VectorLanesAndTailDecideAlike) {
  testing::expectFusionIndependentOfCellPosition<LogOdds>(logOddsInfo, {"S0", "S1", "S2", "S3"},
                                                          "{p_miss: 0.45}");
}

}  // namespace
}  // namespace gridfuse::plugins
