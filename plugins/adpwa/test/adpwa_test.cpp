#include <gtest/gtest.h>

#include <random>

#include "adpwa.hpp"
#include "fusion_test_support.hpp"
#include "plugin_test_support.hpp"

namespace gridfuse::plugins {
namespace {

using testing::contextFor;
using testing::gridOf;
using testing::paramsFrom;

AdpWa make(const GridGeometry& g, std::vector<std::string> names, const std::string& yaml) {
  AdpWa a;
  a.configure(contextFor(g, std::move(names)), paramsFrom(adpwaInfo().params, yaml));
  return a;
}

TEST(Enhancement, ThesisFigure6WithTheSpecCorrection) {
  const Grid in =
      gridOf(5, 5, {10, 5, 0, 0, 0, 5, 0, 0, 10, 5, 12, 9, 0, 7, 6, 0, 0, 5, 0, 0, 0, 0, 12, 5, 0});
  const Grid expected = gridOf(
      5, 5, {15, 0, 0, 0, 0, 14, 0, 0, 0, 13, 0, 0, 0, 14, 14, 0, 0, 14, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(enhance(in), expected);  // row 2, column 1 is 5 + ⌈36/4⌉ = 14, not the figure's 13
}

// The rule of algorithms.md §6.4 cell by cell, as written: what the shifted-sum pass must equal.
Grid enhanceByDefinition(const Grid& g) {
  Grid out(g.geometry());
  for (int i = 0; i < g.rows(); ++i) {
    for (int j = 0; j < g.cols(); ++j) {
      if (g(i, j) <= 0) continue;
      int n = 0, m = 0;
      std::int64_t sum = 0;
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          const int ii = i + di, jj = j + dj;
          if ((di == 0 && dj == 0) || ii < 0 || jj < 0 || ii >= g.rows() || jj >= g.cols())
            continue;
          ++n;
          if (g(ii, jj) > 0) {
            ++m;
            sum += g(ii, jj);
          }
        }
      }
      if (m > 0 && 2 * m >= n) out(i, j) = g(i, j) + static_cast<std::int32_t>((sum + m - 1) / m);
    }
  }
  return out;
}

TEST(Enhancement, EqualsTheDefinitionOnEveryShapeAndValue) {
  std::mt19937 rng(6);
  for (const auto [rows, cols] :
       {std::pair{1, 1}, {1, 7}, {9, 1}, {2, 2}, {3, 5}, {28, 48}, {64, 33}, {101, 100}}) {
    for (int trial = 0; trial < 20; ++trial) {
      Grid g(GridGeometry(rows, cols, 5.0, {0.0, 0.0}));
      const int density = 1 + trial % 5;  // from sparse to nearly full
      for (long c = 0; c < g.data().size(); ++c) {
        const unsigned u = rng() % 6;
        g.data()(c) = static_cast<int>(u) < density ? static_cast<int>(1 + rng() % 40)
                      : u % 2                       ? kFree
                                                    : kUnknown;
        // values at the single-precision quotient's bound (2^16: sums near 2^19), sums beyond
        // its exact range (the double-precision quotient), beyond the packed sums' range, then
        // beyond 32 bits (the wide path)
        if (trial == 16 && rng() % 2 == 0) g.data()(c) = (1 << 16) - static_cast<int>(rng() % 3);
        if (trial == 17 && rng() % 7 == 0) g.data()(c) = (1 << 20) + static_cast<int>(rng() % 99);
        if (trial == 18 && rng() % 7 == 0) g.data()(c) = (1 << 25) + static_cast<int>(rng() % 99);
        if (trial == 19 && rng() % 7 == 0) g.data()(c) = 1 << 28;
      }
      ASSERT_EQ(enhance(g), enhanceByDefinition(g)) << rows << " x " << cols << " trial " << trial;
    }
  }
}

TEST(AdpWa, AverageIsTruncated) {
  const GridGeometry g(1, 2, 5, {0, 0});
  AdpWa a = make(g, {"A", "B", "C"}, "{initial_weights: {A: 1, B: 1, C: 1}}");
  const std::vector<Grid> in{gridOf(1, 2, {7, 1}), gridOf(1, 2, {4, 0}), gridOf(1, 2, {0, 2})};
  // Avg(0,0) = (7 + 4) / 2 = 5 (5.5 truncated); Avg(0,1) = (1 + 2) / 2 = 1.
  EXPECT_EQ(a.fuse({0, in, {}}).fused, gridOf(1, 2, {5, 1}));
}

TEST(AdpWa, TypeIIKeepsThePreviousValueWhenNothingIsCoOccupied) {
  // Cycle 0: A and B each mark one cell alone with weight 0.6 (W = 1.2 < Avg = 2): the fused map
  // is empty and both Type II sums are 0. Cycles 1 and 2: both mark cells 0 and 1 alike.
  const GridGeometry g(1, 4, 5, {0, 0});
  const std::vector<Grid> apart{gridOf(1, 4, {2, 0, 0, 0}), gridOf(1, 4, {0, 0, 0, 2})};
  const std::vector<Grid> together{gridOf(1, 4, {2, 2, 0, 0}), gridOf(1, 4, {2, 2, 0, 0})};
  const std::string base = "{performance_measure: type2, initial_weights: {A: 0.6, B: 0.6}, ";
  AdpWa keep = make(g, {"A", "B"}, base + "type2_zero_error: keep_previous}");
  AdpWa zero = make(g, {"A", "B"}, base + "type2_zero_error: zero}");
  EXPECT_EQ(keep.fuse({0, apart, {}}).fused, gridOf(1, 4, {0, 0, 0, 0}));
  EXPECT_EQ(zero.fuse({0, apart, {}}).fused, gridOf(1, 4, {0, 0, 0, 0}));
  // Kept: the weights stay 0.6, W = 2.4 ≥ 2; zeroed: (0 + 0.6) / 2 = 0.3, W = 1.2 < 2.
  const FusionOutput k1 = keep.fuse({1, together, {}}), z1 = zero.fuse({1, together, {}});
  EXPECT_DOUBLE_EQ(k1.sensors[0].weight, 0.6);
  EXPECT_DOUBLE_EQ(z1.sensors[0].weight, 0.3);
  EXPECT_EQ(k1.fused, gridOf(1, 4, {2, 2, 0, 0}));
  EXPECT_EQ(z1.fused, gridOf(1, 4, {0, 0, 0, 0}));
  // Cycle 2: the zero rule has locked every weight at 0 and the map empty for good.
  const FusionOutput k2 = keep.fuse({2, together, {}}), z2 = zero.fuse({2, together, {}});
  EXPECT_EQ(k2.fused, gridOf(1, 4, {2, 2, 0, 0}));
  EXPECT_DOUBLE_EQ(z2.sensors[0].weight, 0.0);
  EXPECT_EQ(z2.fused, gridOf(1, 4, {0, 0, 0, 0}));
}

TEST(AdpWa, ExponentialTypeIIAveragesTheRawSumThenNormalises) {
  // The appendix code: w ← (raw + w) / 2 per sensor, then all divided by the largest.
  const GridGeometry g(1, 2, 5, {0, 0});
  AdpWa a = make(g, {"A", "B"},
                 "{performance_measure: type2, smoothing: exponential, "
                 "initial_weights: {A: 1, B: 1}}");
  // Fused: Avg of (4, 2) = 3 with W = 6 ≥ 3 in cell 0; raw A = (1/3)², raw B = (1/3)².
  const std::vector<Grid> in{gridOf(1, 2, {4, 0}), gridOf(1, 2, {2, 0})};
  (void)a.fuse({0, in, {}});
  // Both (1/9 + 1) / 2, equal, normalised to 1.
  const FusionOutput second = a.fuse({1, in, {}});
  EXPECT_DOUBLE_EQ(second.sensors[0].weight, 1.0);
  EXPECT_DOUBLE_EQ(second.sensors[1].weight, 1.0);
}

TEST(AdpWa, KnifeEdgeOfAFullSensorWithWeightOneInTheFirstCycle) {
  // A marks every cell (a `full` fault) and has initial weight 1: W = Avg = 1 wherever A is alone.
  const GridGeometry g(2, 2, 5, {0, 0});
  const std::vector<Grid> in{Grid(g, 1), Grid(g, 0)};
  const std::string base = "{initial_weights: {A: 1.0, B: 0.3}, first_cycle: ";
  EXPECT_EQ(make(g, {"A", "B"}, base + "same}").fuse({0, in, {}}).fused, Grid(g, 1))
      << "W >= Avg keeps the full map";
  EXPECT_EQ(make(g, {"A", "B"}, base + "strict}").fuse({0, in, {}}).fused, Grid(g, 0))
      << "W > Avg in the first cycle";
  EXPECT_EQ(make(g, {"A", "B"}, base + "weight_sum_divisor}").fuse({0, in, {}}).fused, Grid(g, 0))
      << "W = 1 / 1.3 < 1";
  // The divisor is the first cycle's only: afterwards D = 1 again (two sensors, each weight 1,
  // both marking with 1: W = 2 ≥ 1).
  AdpWa later = make(g, {"A", "B"},
                     "{initial_weights: {A: 1.0, B: 1.0}, first_cycle: "
                     "weight_sum_divisor}");
  const std::vector<Grid> both{Grid(g, 1), Grid(g, 1)};
  EXPECT_EQ(later.fuse({0, both, {}}).fused, Grid(g, 1));  // W = 2 / 2 = 1 ≥ 1
  EXPECT_DOUBLE_EQ(later.fuse({1, both, {}}).sensors[0].weight, 1.0);
}

struct KeepCase {
  const char* keep;
  const char* normalize;
  std::initializer_list<int> expected;
};

TEST(AdpWa, KeepRulesTimesNormalisations) {
  // Weights (1, 0.5). Cells: (10,0) (0,10) (10,10) (7,4) (0,0).
  //   Avg:         10     10     10      5     0
  //   W, none:     10      5     15      9     0
  //   W, all:    6.67   3.33     10      6     0
  const std::vector<Grid> in{gridOf(1, 5, {10, 0, 10, 7, 0}), gridOf(1, 5, {0, 10, 10, 4, 0})};
  for (const KeepCase& k : {KeepCase{"weighted_at_least_average", "none", {10, 0, 10, 5, 0}},
                            KeepCase{"weighted_at_least_average", "all_sensors", {0, 0, 10, 5, 0}},
                            KeepCase{"average_above_weighted", "none", {0, 10, 0, 0, 0}},
                            KeepCase{"average_above_weighted", "all_sensors", {10, 10, 0, 0, 0}}}) {
    AdpWa a = make(in[0].geometry(), {"A", "B"},
                   std::string("{initial_weights: {A: 1.0, B: 0.5}, keep: ") + k.keep +
                       ", normalize: " + k.normalize + "}");
    EXPECT_EQ(a.fuse({0, in, {}}).fused, gridOf(1, 5, k.expected))
        << k.keep << " / " << k.normalize;
  }
}

TEST(AdpWa, AllZeroWeightsWithAllSensorsFallBackToEqualWeights) {
  const std::vector<Grid> in{gridOf(1, 2, {10, 10}), gridOf(1, 2, {0, 10})};
  AdpWa a =
      make(in[0].geometry(), {"A", "B"}, "{initial_weights: {A: 0, B: 0}, normalize: all_sensors}");
  const FusionOutput out = a.fuse({0, in, {}});
  EXPECT_EQ(out.fused, gridOf(1, 2, {0, 10}));  // W = mean: 5 < 10, 10 ≥ 10
  EXPECT_DOUBLE_EQ(out.sensors[0].weight, 0.5);
  EXPECT_DOUBLE_EQ(out.sensors[1].weight, 0.5);
}

TEST(AdpWa, ThreeCyclesOfFeedbackByHand) {
  // A = [5 5 0 0], B = [0 5 5 0], initial weights (1, 0.3), Type I UM, keep W ≥ Avg, D = 1.
  // Cycle 0: W = (5, 6.5, 1.5, 0) vs Avg 5 → F = [5 5 0 0] = A. UM(A) = 1, UM(B) = 0.5+0.5−1 = 0.
  // Cycle 1: w = ((1+1)/2, (0+0.3)/2) = (1, 0.15) → F = [5 5 0 0] again; UM = (1, 0).
  // Cycle 2: w = (1, (0+0)/2) = (1, 0): B no longer counts.
  const std::vector<Grid> in{gridOf(1, 4, {5, 5, 0, 0}), gridOf(1, 4, {0, 5, 5, 0})};
  AdpWa a = make(in[0].geometry(), {"A", "B"}, "{initial_weights: {A: 1.0, B: 0.3}}");
  const std::vector<std::pair<double, double>> weights{{1.0, 0.3}, {1.0, 0.15}, {1.0, 0.0}};
  for (int cycle = 0; cycle < 3; ++cycle) {
    const FusionOutput out = a.fuse({cycle, in, {}});
    EXPECT_EQ(out.fused, gridOf(1, 4, {5, 5, 0, 0})) << cycle;
    EXPECT_DOUBLE_EQ(out.sensors[0].weight, weights[cycle].first) << cycle;
    EXPECT_NEAR(out.sensors[1].weight, weights[cycle].second, 1e-12) << cycle;
    EXPECT_DOUBLE_EQ(out.sensors[0].values[0].second, 1.0);
    EXPECT_DOUBLE_EQ(out.sensors[1].values[0].second, 0.0);
  }
}

TEST(AdpWa, NegativeMeasureGivesWeightZero) {
  // B is the inverse of the fused map: UM = −1 → smoothed (−1 + 0.3)/2 < 0 → clamped to 0.
  const std::vector<Grid> in{gridOf(1, 2, {5, 0}), gridOf(1, 2, {0, 5})};
  AdpWa a = make(in[0].geometry(), {"A", "B"}, "{initial_weights: {A: 1.0, B: 0.3}}");
  (void)a.fuse({0, in, {}});
  EXPECT_DOUBLE_EQ(a.fuse({1, in, {}}).sensors[1].weight, 0.0);
}

TEST(AdpWa, AgreementMeasureScoresAPerfectSensorOne) {
  const std::vector<Grid> in{gridOf(1, 3, {5, 0, 2}), gridOf(1, 3, {0, 9, 0})};
  AdpWa a = make(in[0].geometry(), {"A", "B"},
                 "{initial_weights: {A: 1.0, B: 0.0}, performance_measure: agreement}");
  const FusionOutput out = a.fuse({0, in, {}});
  EXPECT_EQ(out.fused, in[0]);
  EXPECT_DOUBLE_EQ(out.sensors[0].values[0].second, 1.0);
  EXPECT_LT(out.sensors[1].values[0].second, 1.0);
}

TEST(AdpWa, Deterministic) {
  const std::vector<Grid> in{gridOf(2, 2, {5, 1, 0, 3}), gridOf(2, 2, {0, 2, 7, 3})};
  for (const char* pm : {"type1", "type2", "agreement"}) {
    const std::string y =
        std::string(
            "{initial_weights: {A: 0.7, B: 0.4}, enhancement: true, performance_measure: ") +
        pm + "}";
    AdpWa a = make(in[0].geometry(), {"A", "B"}, y), b = make(in[0].geometry(), {"A", "B"}, y);
    for (int c = 0; c < 4; ++c) {
      const FusionOutput x = a.fuse({c, in, {}}), z = b.fuse({c, in, {}});
      ASSERT_EQ(x.fused, z.fused);
      ASSERT_EQ(x.sensors[1].weight, z.sensors[1].weight);
    }
  }
}

TEST(AdpWa, MissingInitialWeightIsAnError) {
  const auto ctx = contextFor(GridGeometry(1, 1, 5, {0, 0}), {"US1", "US2"});
  EXPECT_EQ(testing::configureError<AdpWa>(adpwaInfo, ctx, "{initial_weights: {US1: 0.3}}"),
            "test.yaml:1:27: params.initial_weights.US2: no initial weight for logical sensor "
            "'US2' (required)");
}

TEST(AdpWa, VectorLanesAndTailDecideAlike) {
  // Three sensors take the fused 8-lane kernel, nine the general per-sensor path.
  for (const char* keep : {"weighted_at_least_average", "average_above_weighted"}) {
    testing::expectFusionIndependentOfCellPosition<AdpWa>(
        adpwaInfo, {"A", "B", "C"},
        std::string("{keep: ") + keep + ", initial_weights: {A: 1, B: 0.4, C: 0.7}}");
  }
  std::vector<std::string> nine;
  std::string weights;
  for (int k = 0; k < 9; ++k) {
    nine.push_back("S" + std::to_string(k));
    weights += (k ? ", S" : "S") + std::to_string(k) + ": " + std::to_string(0.1 * (k + 1));
  }
  testing::expectFusionIndependentOfCellPosition<AdpWa>(adpwaInfo, nine,
                                                        "{initial_weights: {" + weights + "}}");
}

TEST(AdpWa, ObservedWindowsChangeNothing) {
  // Type I without enhancement fuses only the observed rows; the others take every cell.
  for (const char* options : {"performance_measure: type1",
                              "performance_measure: type1, "
                              "keep: average_above_weighted",
                              "performance_measure: type2", "performance_measure: agreement",
                              "performance_measure: type1, enhancement: true"}) {
    testing::expectObservedWindowsChangeNothing<AdpWa>(
        adpwaInfo, {"A", "B", "C"},
        std::string("{") + options + ", initial_weights: {A: 1, B: 0.4, C: 0.7}}");
  }
}

}  // namespace
}  // namespace gridfuse::plugins
