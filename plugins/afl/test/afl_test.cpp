#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "afl.hpp"
#include "fusion_test_support.hpp"
#include "plugin_test_support.hpp"

namespace gridfuse::plugins {
namespace {

using testing::contextFor;
using testing::gridOf;
using testing::paramsFrom;

const FuzzySets kSets;

TEST(Trapezoid, MembershipAtCornersAndInside) {
  EXPECT_DOUBLE_EQ(kSets.low(0.0), 1.0);
  EXPECT_DOUBLE_EQ(kSets.low(0.3), 1.0);
  EXPECT_DOUBLE_EQ(kSets.low(0.375), 0.5);
  EXPECT_DOUBLE_EQ(kSets.low(0.45), 0.0);
  EXPECT_DOUBLE_EQ(kSets.average(0.4), 0.0);
  EXPECT_NEAR(kSets.average(0.425), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(kSets.average(0.45), 1.0);
  EXPECT_DOUBLE_EQ(kSets.average(0.55), 1.0);
  EXPECT_NEAR(kSets.average(0.575), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(kSets.average(0.6), 0.0);
  EXPECT_DOUBLE_EQ(kSets.high(0.55), 0.0);
  EXPECT_NEAR(kSets.high(0.625), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(kSets.high(0.7), 1.0);
  EXPECT_DOUBLE_EQ(kSets.high(1.0), 1.0);
}

TEST(Centroid, SingleClippedSetsByHand) {
  const Clipped avg{kSets.average, 1.0};
  const AreaMoment a = integrate(std::span(&avg, 1));
  EXPECT_NEAR(a.area, 0.15, 1e-12);
  EXPECT_NEAR(centroid(std::span(&avg, 1)), 0.5, 1e-12);
  // Low: 0.3 of plateau + a 0.15 ramp: area 0.375, moment 0.045 + 0.02625.
  const Clipped low{kSets.low, 1.0};
  EXPECT_NEAR(integrate(std::span(&low, 1)).area, 0.375, 1e-12);
  EXPECT_NEAR(centroid(std::span(&low, 1)), 0.07125 / 0.375, 1e-12);
  // High clipped at 0.5: ramp 0.55–0.625 (area 0.01875, moment 0.01125) + plateau 0.625–1.
  const Clipped high{kSets.high, 0.5};
  const AreaMoment h = integrate(std::span(&high, 1));
  EXPECT_NEAR(h.area, 0.20625, 1e-12);
  EXPECT_NEAR(h.moment, 0.01125 + 0.15234375, 1e-12);
  const Clipped none{kSets.high, 0.0};
  EXPECT_DOUBLE_EQ(centroid(std::span(&none, 1)), 0.0);
}

TEST(Centroid, AggregatesByHand) {
  // Low and High at full strength do not overlap: symmetric, centroid 0.5, area 0.75.
  const std::vector<Clipped> lh{{kSets.low, 1.0}, {kSets.high, 1.0}};
  EXPECT_NEAR(integrate(lh).area, 0.75, 1e-12);
  EXPECT_NEAR(centroid(lh), 0.5, 1e-12);
  // Average and High overlap on [0.55, 0.6]; their edges cross at 0.5875 with height 0.25.
  const std::vector<Clipped> ah{{kSets.average, 1.0}, {kSets.high, 1.0}};
  EXPECT_NEAR(integrate(ah).area, 0.15 + 0.375 - 0.5 * 0.05 * 0.25, 1e-12);
  // Independent check of the moment by a fine midpoint rule.
  double area = 0, moment = 0;
  const int n = 2000000;
  for (int k = 0; k < n; ++k) {
    const double y = (k + 0.5) / n;
    const double m = std::max(std::min(0.7, kSets.average(y)), std::min(0.3, kSets.low(y)));
    area += m / n;
    moment += y * m / n;
  }
  const std::vector<Clipped> al{{kSets.average, 0.7}, {kSets.low, 0.3}};
  EXPECT_NEAR(integrate(al).area, area, 1e-9);
  EXPECT_NEAR(centroid(al), moment / area, 1e-9);
}

TEST(Rules, FireAsTabled) {
  const double cLow = 0.07125 / 0.375, cHigh = 0.30375 / 0.375;  // centroids of Low, High
  auto occ = [](double tt, double tf) {
    return aflInfer(kSets, {tt, 0.5, tf, 0.5}, Defuzzify::kCentroid).occupy;
  };
  auto emp = [](double ff, double ft) {
    return aflInfer(kSets, {0.5, ff, 0.5, ft}, Defuzzify::kCentroid).empty;
  };
  EXPECT_NEAR(occ(0.9, 0.1), cHigh, 1e-12);  // TT High → High, TF Low → High
  EXPECT_NEAR(occ(0.2, 0.8), cLow, 1e-12);   // TT Low → Low, TF High → Low
  EXPECT_NEAR(occ(0.5, 0.5), 0.5, 1e-12);    // both Average → Average
  EXPECT_NEAR(occ(0.2, 0.2), 0.5, 1e-12);    // TT Low → Low, TF Low → High: symmetric
  EXPECT_NEAR(emp(0.9, 0.1), cHigh, 1e-12);  // FF High → High, FT Low → High
  EXPECT_NEAR(emp(0.2, 0.8), cLow, 1e-12);
  EXPECT_NEAR(emp(0.5, 0.5), 0.5, 1e-12);
  EXPECT_NEAR(emp(0.9, 0.9), 0.5, 1e-12);  // FF High → High, FT High → Low
}

TEST(Rules, AreaWeightedSumIsTheUnnormalisedSumOfMoments) {
  // TT = 0.9 fires Occupy High (1), TF = 0.1 fires Occupy High (1): two moments of High.
  const AflCrisp c = aflInfer(kSets, {0.9, 0.9, 0.1, 0.1}, Defuzzify::kAreaWeightedSum);
  EXPECT_NEAR(c.occupy, 2 * 0.30375, 1e-12);
  EXPECT_NEAR(c.empty, 2 * 0.30375, 1e-12);
}

const char* kInit3 =
    "{initial: {A: {tt: 0.9, ff: 0.9}, B: {tt: 0.2, ff: 0.2}, C: {tt: 0.2, ff: 0.2}}}";

TEST(Rules, OccupyEqualsEmptyWheneverTheRatesAreNormalised) {
  // Type I rates always satisfy TF = 1 − FF and FT = 1 − TT, and the Low and High sets mirror each
  // other about 0.5 (Average is symmetric): then the Occupy rules on (TT, TF) and the Empty rules
  // on (FF, FT) aggregate the same clipped sets, and Occupy = Empty for every sensor. AFL's
  // decision is then a weighted vote (docs/results.md). Random rates, fixed seed.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const FuzzySets sets;
  for (int k = 0; k < 500; ++k) {
    const double tt = u(rng), ff = u(rng);
    for (const Defuzzify how : {Defuzzify::kCentroid, Defuzzify::kAreaWeightedSum}) {
      const AflCrisp c = aflInfer(sets, {tt, ff, 1 - ff, 1 - tt}, how);
      ASSERT_NEAR(c.occupy, c.empty, 1e-12) << "tt " << tt << " ff " << ff << " seed 7";
    }
  }
  // With rates that break the normalisation the two differ: the property is not vacuous.
  const AflCrisp c = aflInfer(sets, {0.9, 0.9, 0.9, 0.1}, Defuzzify::kCentroid);
  EXPECT_GT(std::abs(c.occupy - c.empty), 0.1);
}

TEST(Afl, DecisionOnThreeByThreeWithThreeSensors) {
  // Crisp values: A → Occupy = Empty = 0.81; B, C → 0.19 each.
  Afl afl;
  const GridGeometry g(3, 3, 5, {0, 0});
  afl.configure(contextFor(g, {"A", "B", "C"}), paramsFrom(aflInfo().params, kInit3));
  const std::vector<Grid> in{gridOf(3, 3, {1, 0, 1, 0, 0, 4, 0, 0, 0}),
                             gridOf(3, 3, {0, 2, 1, 0, 3, 0, 5, 0, 0}),
                             gridOf(3, 3, {0, 2, 1, 0, 0, 0, 0, 0, 0})};
  const FusionOutput out = afl.fuse({0, in, {}});
  // (0,0) A alone: 0.81 > 0.38 → 1.  (0,1) B+C: 0.38 < 0.81 → 0.  (0,2) all: 1.19 > 0 → 1.
  // (1,1) B alone: 0.19 < 1.0 → 0.    (1,2) A alone → 1.           (2,0) B alone → 0.
  EXPECT_EQ(out.fused, gridOf(3, 3, {1, 0, 1, 0, 0, 1, 0, 0, 0}));
  ASSERT_EQ(out.sensors.size(), 3u);
  EXPECT_NEAR(out.sensors[0].values[0].second, 0.81, 1e-12);
  EXPECT_EQ(out.sensors[0].values[0].first, "occupy");
}

TEST(Afl, TieIsEmpty) {
  Afl afl;
  const GridGeometry g(1, 2, 5, {0, 0});
  afl.configure(
      contextFor(g, {"A", "B"}),
      paramsFrom(aflInfo().params, "{initial: {A: {tt: 0.5, ff: 0.5}, B: {tt: 0.5, ff: 0.5}}}"));
  const std::vector<Grid> in{gridOf(1, 2, {1, 1}), gridOf(1, 2, {0, 1})};
  EXPECT_EQ(afl.fuse({0, in, {}}).fused, gridOf(1, 2, {0, 1}));  // 0.5 vs 0.5 → empty
}

TEST(Afl, FeedbackSmoothsWithTheInitialValues) {
  Afl afl;
  const GridGeometry g(3, 3, 5, {0, 0});
  afl.configure(contextFor(g, {"A", "B", "C"}), paramsFrom(aflInfo().params, kInit3));
  const std::vector<Grid> in{gridOf(3, 3, {1, 0, 1, 0, 0, 4, 0, 0, 0}),
                             gridOf(3, 3, {0, 2, 1, 0, 3, 0, 5, 0, 0}),
                             gridOf(3, 3, {0, 2, 1, 0, 0, 0, 0, 0, 0})};
  const Grid fused = afl.fuse({0, in, {}}).fused;
  const FusionOutput second = afl.fuse({1, in, {}});
  for (std::size_t i = 0; i < 3; ++i) {
    const TypeIRates fb = typeI(in[i], fused);
    const double tt0 = i == 0 ? 0.9 : 0.2;
    EXPECT_NEAR(second.sensors[i].values[2].second, 0.5 * (fb.tt + tt0), 1e-12) << i;
    EXPECT_NEAR(second.sensors[i].values[5].second, 0.5 * (fb.ft + (1 - tt0)), 1e-12) << i;
  }
  // A agrees perfectly with the fused map: TT = FF = 1 → smoothed 0.95.
  EXPECT_NEAR(second.sensors[0].values[2].second, 0.95, 1e-12);
}

TEST(Afl, MissingOrUnknownInitialEntriesAreErrors) {
  const auto ctx = contextFor(GridGeometry(1, 1, 5, {0, 0}), {"US1", "US2"});
  EXPECT_EQ(testing::configureError<Afl>(aflInfo, ctx, "{initial: {US1: {tt: 0.85, ff: 0.9}}}"),
            "test.yaml:1:19: params.initial.US2: no initial rates for logical sensor 'US2' "
            "(required)");
  EXPECT_EQ(testing::configureError<Afl>(
                aflInfo, ctx, "{initial: {US1: {tt: 0.85, ff: 0.9}, US3: {tt: 1, ff: 1}}}"),
            "test.yaml:1:46: params.initial.US3: unknown key (did you mean 'US1'?); allowed keys: "
            "'US1', 'US2'");
  EXPECT_EQ(
      testing::configureError<Afl>(aflInfo, ctx, "{}"),
      "test.yaml:1:9: params.initial: required parameter is missing (initial rates per logical "
      "sensor: {NAME: {tt: 0..1, ff: 0..1}} (every sensor required))");
}

TEST(Afl, VectorLanesAndTailDecideAlike) {
  testing::expectFusionIndependentOfCellPosition<Afl>(aflInfo, {"A", "B", "C"}, kInit3);
}

TEST(Afl, ObservedWindowsChangeNothing) {
  testing::expectObservedWindowsChangeNothing<Afl>(
      aflInfo, {"A", "B", "C"},
      "{initial: {A: {tt: 0.9, ff: 0.9}, B: {tt: 0.2, ff: 0.2}, C: {tt: 0.6, ff: 0.4}}}");
}

}  // namespace
}  // namespace gridfuse::plugins
