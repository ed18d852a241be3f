#include <gtest/gtest.h>

#include "plugin_test_support.hpp"
#include "sonar_grid.hpp"

namespace gridfuse::plugins {
namespace {

using testing::contextFor;
using testing::paramsFrom;

const GridGeometry kLocal = GridGeometry::centred(140, 240, 5);
const GridGeometry kLogm = GridGeometry::centred(140, 240, 10);  // 14 x 24

TEST(SonarMap, SingleBearingHandComputed) {
  // Mount at the origin looking along X, r = 30 cm: d = 1..30 empty, d = 31..40 occupied.
  const Grid::Array m = sonarMap(kLogm, {0, 0, 0}, 30, {0, 1, 1, 10}, true);
  // y = 0 lies on the boundary of columns 11 | 12 and belongs to column 12.
  EXPECT_EQ(m(0, 12), 0);
  EXPECT_EQ(m(1, 12), 0);
  EXPECT_EQ(m(2, 12), 0);
  EXPECT_EQ(m(3, 12), 9);  // d = 30 empty (UNKNOWN → 0), then d = 31..39: +1 each
  EXPECT_EQ(m(4, 12), 1);  // d = 40: UNKNOWN → 1
  EXPECT_EQ((m != kSonarUnknown).count(), 5);
}

TEST(SonarMap, ThreeBearingsShareColumnsAndCounts) {
  // Bearings −1°, 0°, +1°: x = d·cos(1°) puts d = 10, 20, 30, 40 just below the row boundaries.
  const Grid::Array m = sonarMap(kLogm, {0, 0, 0}, 30, {1, 1, 1, 10}, true);
  EXPECT_EQ(m(3, 11), 10);  // −1°: d = 31..40 all in row 3
  EXPECT_EQ(m(4, 11), kSonarUnknown);
  EXPECT_EQ(m(3, 12), 19);  // 0°: 9 (d = 31..39); +1°: 10 more (d = 31..40)
  EXPECT_EQ(m(4, 12), 1);   // 0°: d = 40
  for (int row = 0; row < 3; ++row) {
    EXPECT_EQ(m(row, 11), 0);
    EXPECT_EQ(m(row, 12), 0);
  }
  EXPECT_EQ((m != kSonarUnknown).count(), 9);
}

TEST(SonarMap, EmptyEvidenceDecrementsButNotBelowZero) {
  // Mount at y = −0.3 cm so all three bearings stay in column 11; r = 5 cm, arc 10 cm.
  //  −1°: row 0: d 1..5 empty → 0, d 6..10 → 5;  row 1: d 11..15 → UNKNOWN→1, then 5.
  //   0°: row 0: five decrements → 0, d 6..9 → 4;  row 1: d 10..15 → 11.
  //  +1°: row 0: 4 − 5 → 0 (floored), d 6..10 → 5; row 1: d 11..15 → 16.
  const Grid::Array m = sonarMap(kLogm, {0, -0.3, 0}, 5, {1, 1, 1, 10}, true);
  EXPECT_EQ(m(0, 11), 5);
  EXPECT_EQ(m(1, 11), 16);
  EXPECT_EQ((m != kSonarUnknown).count(), 2);
}

TEST(SonarMap, ZeroRangeIsAnArcAtTheTransducer) {
  const Grid::Array m = sonarMap(kLogm, {0, 0, 0}, 0, {0, 1, 1, 10}, true);
  EXPECT_EQ(m(0, 12), 9);  // d = 1..9
  EXPECT_EQ(m(1, 12), 1);  // d = 10
  EXPECT_EQ((m != kSonarUnknown).count(), 2);
}

TEST(CombineCells, TablesExhaustively) {
  const std::int32_t E = 0, A = 3, B = 5, U = kSonarUnknown;
  const std::vector<std::int32_t> states{E, A, B, U};
  // Expected results, rows i = E, A, B, U; columns j = E, A, B, U (algorithms.md §4.1 tables, Max =
  // larger count).
  const std::int32_t us1[4][4] = {{E, A, B, E}, {A, A, B, A}, {B, B, B, B}, {E, A, B, U}};
  const std::int32_t us2[4][4] = {{E, E, E, E}, {E, A, B, A}, {E, B, B, B}, {E, A, B, U}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      EXPECT_EQ(combineCells(states[i], states[j], SonarCombine::kOr), us1[i][j]) << i << "," << j;
      EXPECT_EQ(combineCells(states[i], states[j], SonarCombine::kProbabilistic), us2[i][j])
          << i << "," << j;
    }
  }
}

SonarRanges ringReading(std::vector<double> ranges) {
  SonarRanges s;
  s.max_range_cm = 500;
  for (double r : ranges) s.transducers.push_back({{}, r});
  return s;
}

TEST(SonarGrid, ResamplesTenToFiveAndNeverLeaksUnknown) {
  SonarGrid us;
  us.configure(contextFor(kLocal),
               paramsFrom(sonarGridInfo().params, "{mounts: [[0, 0, 0]], cone_half_width_deg: 0}"));
  const auto out = us.update(ringReading({30}));
  ASSERT_TRUE(out);
  const Grid& g = out->grid;
  EXPECT_EQ(g.geometry(), kLocal);
  for (const int i : {6, 7})
    for (const int j : {24, 25}) EXPECT_EQ(g(i, j), 9) << i << "," << j;  // LOGM (3, 12) → 2 × 2
  for (const int i : {8, 9})
    for (const int j : {24, 25}) EXPECT_EQ(g(i, j), 1);
  EXPECT_EQ(g.data().max(0).sum(), 4 * 10);
  // Evidence: the cone's interior up to the range is free, everything outside the cone unknown.
  EXPECT_EQ(g.data().minCoeff(), kFree);
  for (const int i : {0, 1, 2, 3, 4, 5})
    for (const int j : {24, 25}) EXPECT_EQ(g(i, j), kFree) << i << "," << j;
  EXPECT_EQ((g.data() == kFree).count(), 12);
  EXPECT_EQ(g(0, 0), kUnknown);
  EXPECT_EQ((g.data() == kUnknown).count(), g.geometry().cells() - 12 - 8);
}

TEST(SonarGrid, ThesisRingOrVersusProbabilistic) {
  // With the thesis's ±5° cones neighbouring transducers never overlap, so US1 = US2 there;
  // ±15° cones overlap around the X axis, where transducer 4's empty cone crosses 3's arc.
  SonarGrid us1, us2;
  us1.configure(contextFor(kLocal),
                paramsFrom(sonarGridInfo().params, "{combine: or, cone_half_width_deg: 15}"));
  us2.configure(
      contextFor(kLocal),
      paramsFrom(sonarGridInfo().params, "{combine: probabilistic, cone_half_width_deg: 15}"));
  const SonarRanges r = ringReading({400, 400, 110, 400, 400, 400});
  const Grid a = us1.update(r)->grid, b = us2.update(r)->grid;
  // The probabilistic table only ever removes occupied cells relative to OR.
  EXPECT_TRUE(((b.data() > 0) <= (a.data() > 0)).all());
  EXPECT_GT((a.data() > 0).count(), (b.data() > 0).count());
  EXPECT_GT((b.data() > 0).count(), 0);
}

TEST(SonarGrid, ReadingBeyondTheGridMarksNothingOccupied) {
  SonarGrid us;
  us.configure(contextFor(kLocal), paramsFrom(sonarGridInfo().params, "{}"));
  const Grid g = us.update(ringReading({450, 450, 450, 450, 450, 450}))->grid;
  EXPECT_EQ(g.data().max(0).sum(), 0);
  EXPECT_GT((g.data() == kFree).count(), 0);  // the cones are seen free as far as they reach
}

TEST(SonarGrid, InvalidAndMaxRangeReadingsAreCounted) {
  SonarGrid us;
  us.configure(contextFor(kLocal), paramsFrom(sonarGridInfo().params, "{}"));
  (void)us.update(ringReading({-1, std::nan(""), 500, 600, 100, 100}));
  const auto c = us.counters();
  EXPECT_EQ(c[1].second, 2u);
  EXPECT_EQ(c[2].second, 2u);
  EXPECT_THROW((void)us.update(ringReading({100, 100})), Error);
}

TEST(SonarGrid, LogmCellMustTileTheLocalGrid) {
  EXPECT_EQ(
      testing::configureError<SonarGrid>(sonarGridInfo, contextFor(kLocal), "{logm_cell_cm: 9}"),
      "test.yaml:1:24: params.logm_cell_cm: the local grid must be a whole number of LOGM cells: X "
      "extent "
      "140 cm is not a positive whole number of 9 cm cells");
}

}  // namespace
}  // namespace gridfuse::plugins
