#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "gridfuse/measures/performance.hpp"

namespace gridfuse {
namespace {

Grid make(int rows, int cols, std::initializer_list<int> values) {
  Grid g(GridGeometry(rows, cols, 5, {0, 0}));
  auto it = values.begin();
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) g(i, j) = *it++;
  return g;
}

TEST(TypeII, ThesisFigure4) {
  const Grid ls1 = make(4, 4, {20, 0, 10, 0, 0, 12, 20, 0, 0, 0, 0, 0, 4, 0, 0, 0});
  const Grid ls2 = make(4, 4, {15, 17, 0, 24, 12, 0, 0, 0, 0, 0, 0, 0, 0, 20, 0, 0});
  const Grid fm = make(4, 4, {0, 24, 2, 14, 7, 5, 0, 25, 0, 0, 11, 6, 4, 10, 0, 0});
  const double r1 = typeIIRaw(ls1, fm), r2 = typeIIRaw(ls2, fm);
  EXPECT_NEAR(r1, 17.96, 1e-12);  // (8/2)² + (7/5)² + 0²
  EXPECT_NEAR(r2, 49.0 / 576 + 100.0 / 196 + 25.0 / 49 + 1.0, 1e-12);
  EXPECT_NEAR(r2, 2.1055, 1e-4);
  const auto pm = typeIINormalized({r1, r2});
  EXPECT_DOUBLE_EQ(pm[0], 1.0);
  EXPECT_NEAR(pm[1], 0.1172, 1e-4);
  EXPECT_EQ(typeIINormalized({0.0, 0.0}), (std::vector<double>{0.0, 0.0}));
}

TEST(SparseMeasures, BitForBitTheWholeGridMeasures) {
  // Grids with many co-occupied cells whose terms are inexact (thirds, sevenths), so a different
  // summation order would show in the last bits; sizes not a multiple of the 64-cell block.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cell(-3, 9);
  for (const int rows : {1, 13, 97}) {
    for (const int cols : {1, 63, 130}) {
      Grid ls(GridGeometry(rows, cols, 5, {0, 0})), fused(ls.geometry());
      for (long i = 0; i < ls.data().size(); ++i) {
        ls.data().data()[i] = std::max(cell(rng), -1);
        fused.data().data()[i] = std::max(cell(rng), -1);
      }
      const OccupiedCells occ = occupiedCells(ls);
      EXPECT_EQ(static_cast<long>(occ.index.size()), (ls.data() > 0).count());
      EXPECT_TRUE(std::is_sorted(occ.index.begin(), occ.index.end()));
      EXPECT_EQ(countOccupied(fused), (fused.data() > 0).count());
      const double dense = typeIIRaw(ls, fused), sparse = typeIIRaw(occ, ls, fused);
      EXPECT_EQ(std::memcmp(&dense, &sparse, sizeof dense), 0) << rows << "x" << cols;
      const TypeIRates a = typeI(ls, fused), b = typeI(occ, fused, countOccupied(fused));
      EXPECT_EQ(a.tt, b.tt);
      EXPECT_EQ(a.ff, b.ff);
      EXPECT_EQ(a.tf, b.tf);
      EXPECT_EQ(a.ft, b.ft);
    }
  }
  const Grid empty(GridGeometry(5, 70, 5, {0, 0}));
  EXPECT_TRUE(occupiedCells(empty).index.empty());
  EXPECT_EQ(typeIIRaw(occupiedCells(empty), empty, empty), 0.0);
}

TEST(SparseMeasures, AWindowReadsOnlyItsCells) {
  // Occupied cells in rows 3 and 5 of a 9 × 70 grid: any window holding all three gives the whole
  // grid's list, in storage order; a window leaving some out leaves their cells out, row by row;
  // windows are clamped to the grid.
  Grid g(GridGeometry(9, 70, 5, {0, 0}), kFree);
  g(3, 0) = 1, g(3, 69) = 2, g(5, 64) = 7;
  const OccupiedCells whole = occupiedCells(g);
  ASSERT_EQ(whole.index, (std::vector<long>{3 * 70, 3 * 70 + 69, 5 * 70 + 64}));
  for (const CellWindow& w : {CellWindow{3, 6, 0, 70}, {0, 9, 0, 70}, {-4, 100, -3, 200}}) {
    EXPECT_EQ(occupiedCells(g, w).index, whole.index) << w.row0 << ".." << w.row1;
    EXPECT_EQ(occupiedCells(g, w).cells, whole.cells);
  }
  EXPECT_EQ(occupiedCells(g, {4, 9, 0, 70}).index, (std::vector<long>{5 * 70 + 64}));
  EXPECT_EQ(occupiedCells(g, {0, 9, 60, 70}).index, (std::vector<long>{3 * 70 + 69, 5 * 70 + 64}));
  EXPECT_EQ(occupiedCells(g, {3, 6, 1, 69}).index, (std::vector<long>{5 * 70 + 64}));
  EXPECT_EQ(occupiedCells(g, {0, 4, -5, 1}).index, (std::vector<long>{3 * 70}));
  EXPECT_TRUE(occupiedCells(g, {6, 3, 0, 70}).index.empty());
  EXPECT_TRUE(occupiedCells(g, {0, 9, 30, 20}).index.empty());
  EXPECT_EQ(occupiedCells(g, {6, 3, 0, 70}).cells, whole.cells);
  for (const auto& [r0, r1] : {std::pair{3, 6}, {0, 9}, {-4, 100}, {2, 7}})
    EXPECT_EQ(countOccupied(g, r0, r1), 3) << r0 << ".." << r1;
  EXPECT_EQ(countOccupied(g, 0, 5), 2);
  EXPECT_EQ(countOccupied(g, 6, 3), 0);
}

TEST(TypeI, RatesNormalisedByTheFusedClasses) {
  // fused: 2 occupied, 2 empty; LS agrees on one occupied and one empty cell.
  const Grid fused = make(1, 4, {1, 3, 0, 0});
  const Grid ls = make(1, 4, {5, 0, 2, 0});
  const TypeIRates r = typeI(ls, fused);
  EXPECT_DOUBLE_EQ(r.tt, 0.5);
  EXPECT_DOUBLE_EQ(r.ft, 0.5);
  EXPECT_DOUBLE_EQ(r.ff, 0.5);
  EXPECT_DOUBLE_EQ(r.tf, 0.5);
  EXPECT_DOUBLE_EQ(r.um(), 0.0);
  const TypeIRates same = typeI(fused, fused);
  EXPECT_DOUBLE_EQ(same.um(), 1.0);
  const Grid inverse = make(1, 4, {0, 0, 1, 1});
  EXPECT_DOUBLE_EQ(typeI(inverse, fused).um(), -1.0);
}

TEST(TypeI, DegenerateFusedMaps) {
  // Fused all empty: TT borrows the FF rate, FT = 1 − TT.
  const Grid empty = make(1, 4, {0, 0, 0, 0});
  const TypeIRates a = typeI(make(1, 4, {1, 0, 0, 0}), empty);
  EXPECT_DOUBLE_EQ(a.ff, 0.75);
  EXPECT_DOUBLE_EQ(a.tf, 0.25);
  EXPECT_DOUBLE_EQ(a.tt, 0.75);
  EXPECT_DOUBLE_EQ(a.ft, 0.25);
  // Fused all occupied: FF borrows the TT rate, TF = 1 − FF.
  const Grid full = make(1, 4, {1, 1, 1, 1});
  const TypeIRates b = typeI(make(1, 4, {1, 0, 0, 0}), full);
  EXPECT_DOUBLE_EQ(b.tt, 0.25);
  EXPECT_DOUBLE_EQ(b.ft, 0.75);
  EXPECT_DOUBLE_EQ(b.ff, 0.25);
  EXPECT_DOUBLE_EQ(b.tf, 0.75);
}

TEST(TypeI, UnitedMeasureStaysInRange) {
  std::uint32_t s = 12345;  // fixed seed (LCG), printed by the test name
  auto next = [&] { return s = s * 1664525u + 1013904223u; };
  for (int trial = 0; trial < 200; ++trial) {
    Grid a(GridGeometry(6, 7, 5, {0, 0})), b(a.geometry());
    for (int i = 0; i < 42; ++i) {
      a.data()(i) = static_cast<int>(next() % 3);
      b.data()(i) = static_cast<int>(next() % 2);
    }
    const double um = typeI(a, b).um();
    ASSERT_GE(um, -1.0);
    ASSERT_LE(um, 1.0);
  }
}

}  // namespace
}  // namespace gridfuse

namespace gridfuse {
namespace {

TEST(Agreement, IdenticalMapsScoreOne) {
  const Grid a = make(2, 3, {0, 4, 0, 12, 0, 1});
  EXPECT_DOUBLE_EQ(agreement(a, a), 1.0);
  const Grid zero = make(2, 3, {0, 0, 0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(agreement(zero, zero), 1.0);
}

TEST(Agreement, HandComputedValue) {
  const Grid fused = make(2, 3, {0, 2, 6, 3, 0, 0});
  const Grid ls = make(2, 3, {0, 4, 6, 0, 0, 5});
  // Union = {(0,1), (0,2), (1,0), (1,2)}: ratios 0.5, 1, 0, 0 → A_occ = 1.5 / 4 = 0.375.
  // Fused empty = {(0,0), (1,1), (1,2)}: sensor empty on 2 → A_emp = 2/3.
  EXPECT_NEAR(agreement(ls, fused), 0.5 * (0.375 + 2.0 / 3.0), 1e-12);
}

TEST(Agreement, MonotoneInDisagreement) {
  const Grid fused = make(1, 6, {5, 5, 5, 0, 0, 0});
  Grid ls = fused;
  double prev = agreement(ls, fused);
  // Each step adds one more disagreement: a value moved away, a missed cell, a false mark.
  const std::vector<std::pair<int, int>> steps{{0, 3}, {1, 0}, {3, 2}, {4, 7}, {2, 0}};
  for (const auto& [col, value] : steps) {
    ls(0, col) = value;
    const double now = agreement(ls, fused);
    EXPECT_LT(now, prev) << "after setting column " << col << " to " << value;
    prev = now;
  }
  EXPECT_GE(prev, 0.0);
}

TEST(SmoothedMeasure, TwoCycleAverage) {
  SmoothedMeasure m(0.8);
  EXPECT_DOUBLE_EQ(m.value(), 0.8);
  m.push(0.4);
  EXPECT_DOUBLE_EQ(m.value(), 0.6);
  m.push(0.2);
  EXPECT_DOUBLE_EQ(m.value(), 0.3);
}

TEST(SmoothedMeasure, ExponentialAsTheAppendixCode) {
  // p̄ = (p + p̄_old) / 2 from the initial value: 0.8 → 0.6 → 0.4 → 0.7.
  SmoothedMeasure m(0.8, Smoothing::kExponential);
  EXPECT_DOUBLE_EQ(m.value(), 0.8);
  m.push(0.4);
  EXPECT_DOUBLE_EQ(m.value(), 0.6);
  m.push(0.2);
  EXPECT_DOUBLE_EQ(m.value(), 0.4);
  m.push(1.0);
  EXPECT_DOUBLE_EQ(m.value(), 0.7);
  EXPECT_EQ(parseSmoothing("exponential"), Smoothing::kExponential);
  EXPECT_EQ(parseSmoothing("two_point"), Smoothing::kTwoPoint);
  EXPECT_FALSE(parseSmoothing("ewma"));
}

}  // namespace
}  // namespace gridfuse
