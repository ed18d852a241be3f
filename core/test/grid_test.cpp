#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include <sstream>
#include <string>
#include <vector>
#if __has_include(<malloc.h>)
#include <malloc.h>
#endif

#include "gridfuse/error.hpp"
#include "gridfuse/grid/grid_span.hpp"
#include "gridfuse/grid/ops.hpp"
#include "gridfuse/session/allocator.hpp"

namespace gridfuse {
namespace {

GridGeometry lab() { return GridGeometry::centred(140, 240, 5); }  // algorithms.md §2.1: 28 x 48

Grid numbered(const GridGeometry& g) {
  Grid out(g);
  for (int i = 0; i < g.rows(); ++i)
    for (int j = 0; j < g.cols(); ++j) out(i, j) = 1 + i * g.cols() + j;
  return out;
}

TEST(GridGeometry, ThesisLocalGridHas28By48Cells) {
  const GridGeometry g = lab();
  EXPECT_EQ(g.rows(), 28);
  EXPECT_EQ(g.cols(), 48);
  EXPECT_EQ(g.origin(), Eigen::Vector2d(0, -120));
  // Column 0 is the right-most strip; Y = 0 is the boundary between columns 23 and 24.
  EXPECT_EQ(g.indexOf({0.0, -120.0}), (Index{0, 0}));
  EXPECT_EQ(g.indexOf({4.999, -0.001})->col, 23);
  EXPECT_EQ(g.indexOf({4.999, 0.0})->col, 24);
  EXPECT_EQ(g.indexOf({139.999, 119.999}), (Index{27, 47}));
  EXPECT_FALSE(g.indexOf({140.0, 0.0}));
  EXPECT_FALSE(g.indexOf({-0.001, 0.0}));
  EXPECT_FALSE(g.indexOf({0.0, 120.0}));
  EXPECT_FALSE(g.indexOf({1e300, 0.0}));
  EXPECT_EQ(g.cellCenter({0, 0}), Eigen::Vector2d(2.5, -117.5));
}

TEST(GridGeometry, RejectsBadExtents) {
  EXPECT_THROW(GridGeometry::centred(141, 240, 5), ConfigError);
  EXPECT_THROW(GridGeometry::centred(140, 240, 0), ConfigError);
  EXPECT_THROW(GridGeometry::centred(-140, 240, 5), ConfigError);
  EXPECT_THROW(GridGeometry(0, 4, 5, {0, 0}), ConfigError);
  EXPECT_NO_THROW(GridGeometry::centred(140, 240, 10));
}

TEST(Resample, TenToFiveCentimetresIsABlockCopy) {
  const GridGeometry coarse = GridGeometry::centred(140, 240, 10);
  const Grid src = numbered(coarse);
  const Grid fine = resample(src, lab());
  for (int i = 0; i < 28; ++i)
    for (int j = 0; j < 48; ++j) ASSERT_EQ(fine(i, j), src(i / 2, j / 2)) << i << "," << j;
}

TEST(Binarize, CountsBecomeOnes) {
  Grid g(GridGeometry(1, 4, 5, {0, 0}));
  g.data() << 0, 3, -1, 12;
  const Grid b = binarize(g);
  EXPECT_EQ(b(0, 0), 0);
  EXPECT_EQ(b(0, 1), 1);
  EXPECT_EQ(b(0, 2), 0);
  EXPECT_EQ(b(0, 3), 1);
}

TEST(RigidShift, StraightMotionTruncatesTowardZero) {
  const Grid src = numbered(lab());
  const Pose2D from{0, 0, 0};
  // ΔX = 12 cm → trunc(2.4) = 2 rows: new row i holds old row i + 2.
  Grid s = rigidShift(src, from, {12, 0, 0});
  for (int i = 0; i < 26; ++i) EXPECT_EQ(s(i, 7), src(i + 2, 7));
  EXPECT_EQ(s(26, 7), 0);
  EXPECT_EQ(s(27, 7), 0);
  // ΔX = 4.9 cm → no shift at all.
  EXPECT_EQ(rigidShift(src, from, {4.9, 0, 0}), src);
  // Backwards 7 cm → trunc(-1.4) = -1: new row i holds old row i − 1.
  s = rigidShift(src, from, {-7, 0, 0});
  EXPECT_EQ(s(0, 3), 0);
  EXPECT_EQ(s(5, 3), src(4, 3));
  // Lateral 10 cm to the left: content moves two columns to the right (lower j).
  s = rigidShift(src, from, {0, 10, 0});
  EXPECT_EQ(s(3, 0), src(3, 2));
  EXPECT_EQ(s(3, 47), 0);
}

TEST(RigidShift, RotationInPlaceResamplesNearestCell) {
  Grid src(lab());
  // The point 52.5 cm ahead, 2.5 cm left lies in old cell (10, 24).
  src(10, 24) = 7;
  // After turning 90° left in place the same floor point is 2.5 cm ahead, 52.5 cm to the right.
  const Grid s = rigidShift(src, {0, 0, 0}, {0, 0, M_PI / 2});
  EXPECT_EQ(s(0, 13), 7);
  EXPECT_EQ(s.data().sum(), 7);
}

TEST(RigidShift, ComposesPoseDifferencesNotAbsolutePoses) {
  Grid src(lab());
  src(20, 24) = 5;
  // Same relative motion (10 cm forward along the heading) from a rotated start pose.
  const Pose2D from{100, 50, M_PI / 3};
  const Pose2D to = from.compose({10, 0, 0});
  const Grid s = rigidShift(src, from, to);
  EXPECT_EQ(s(18, 24), 5);
}

TEST(ShiftMovesNothing, ExactlyWhenTheShiftedGridIsTheGrid) {
  // Grids with blobs anywhere, poses still, moved by less than a cell, by a cell or more, turned a
  // little or a lot: a host may read a grid as it is only where the shift would give it back.
  std::mt19937 rng(11);
  const GridGeometry g = lab();
  const double c = g.cellCm();
  const Pose2D to{30, -20, 0.4};
  const Pose2D froms[] = {to,
                          to.compose({3, -2, 0}),
                          to.compose({-4.9, 4.9, 0}),
                          to.compose({5.1, 0, 0}),
                          to.compose({0, -5.1, 0}),
                          to.compose({12, 0, 0}),
                          to.compose({0, 0, 0.3}),
                          to.compose({0, 0, 0.05}),
                          to.compose({0, 0, 2 * M_PI})};
  const bool nothing[] = {true, true, true, false, false, false, false, false, true};
  for (int call = 0; call < 30; ++call) {
    Grid src(g);
    for (int b = 0; b < 1 + static_cast<int>(rng() % 4); ++b) {
      const int r = static_cast<int>(rng() % g.rows()), col = static_cast<int>(rng() % g.cols());
      for (int i = r; i < std::min(g.rows(), r + 3); ++i)
        for (int j = col; j < std::min(g.cols(), col + 5); ++j) src(i, j) = rng() % 3 == 0 ? -1 : 2;
    }
    for (std::size_t k = 0; k < std::size(froms); ++k) {
      ASSERT_EQ(shiftMovesNothing(c, froms[k], to), nothing[k]) << k;
      if (nothing[k]) EXPECT_EQ(rigidShift(src, froms[k], to), src) << "call " << call << ", " << k;
    }
  }
  // Every moved pose changes some grid: the rule is not stricter than the shift.
  Grid marked(g);
  marked(0, 0) = marked(0, g.cols() - 1) = marked(g.rows() - 1, 0) = 1;
  marked(g.rows() - 1, g.cols() - 1) = 1;
  for (std::size_t k = 0; k < std::size(froms); ++k) {
    if (!nothing[k]) EXPECT_NE(rigidShift(marked, froms[k], to), marked) << k;
  }
}

static_assert(std::forward_iterator<GridSpan::Iterator>);

TEST(GridSpan, ShowsGridsHeldInOneArrayOrThroughPointers) {
  // The same three grids seen both ways: the same grids, in order, by index and by iteration,
  // and no copy (the addresses are the originals').
  std::vector<Grid> held;
  for (int k = 0; k < 3; ++k) {
    held.emplace_back(lab());
    held.back()(k, k) = k + 1;
  }
  const Grid elsewhere = held[1];
  const std::vector<const Grid*> pointers{&held[0], &elsewhere, &held[2]};
  const GridSpan by_value(held), by_pointer(pointers);
  ASSERT_EQ(by_value.size(), 3U);
  ASSERT_EQ(by_pointer.size(), 3U);
  EXPECT_EQ(&by_value[1], &held[1]);
  EXPECT_EQ(&by_pointer[1], &elsewhere);
  EXPECT_EQ(&by_pointer.front(), &held[0]);
  std::vector<const Grid*> seen;
  for (const Grid& g : by_pointer) seen.push_back(&g);
  EXPECT_EQ(seen, pointers);
  EXPECT_EQ(std::vector<Grid>(by_value.begin(), by_value.end()), held);
  EXPECT_EQ(std::vector<Grid>(by_pointer.begin(), by_pointer.end()), held);
  EXPECT_TRUE(GridSpan().empty());
  EXPECT_EQ(GridSpan().begin(), GridSpan().end());
}

TEST(TranslateCells, MovesContentAndZeroesVacatedCells) {
  const Grid src = numbered(lab());
  const Grid t = translateCells(src, 8, -8);
  EXPECT_EQ(t(8, 0), src(0, 8));
  EXPECT_EQ(t(27, 39), src(19, 47));
  EXPECT_EQ(t(7, 0), 0);
  EXPECT_EQ(t(8, 40), 0);
  EXPECT_EQ(translateCells(src, 100, 0).data().sum(), 0);
}

TEST(Paste, StraightMotionUsesTheNearestRowOffset) {
  const GridGeometry global = GridGeometry::centred(800, 240, 5);  // the thesis's 160 x 48
  const Grid local = numbered(lab());
  // 7 cm → 1 row, 8 cm → 2 rows (nearest, not floored), 399.9 cm → 80 rows.
  for (const double xr : {0.0, 7.0, 8.0, 10.0, 12.4, 399.9}) {
    Grid g(global);
    paste(g, local, {xr, 0, 0}, PasteRule::kOverwrite);
    const int off = static_cast<int>(std::lround(xr / 5));
    EXPECT_EQ(g(off, 0), local(0, 0)) << xr;
    EXPECT_EQ(g(off + 27, 47), local(27, 47)) << xr;
    if (off > 0) EXPECT_EQ(g(off - 1, 0), 0) << xr;
    EXPECT_EQ(g.data().sum(), local.data().sum()) << xr;
  }
}

TEST(Paste, ATinyLateralOdometryErrorDoesNotMoveTheMap) {
  // Flooring would put the map one column to the right for y = −0.01 cm.
  const GridGeometry global = GridGeometry::centred(800, 240, 5);
  const Grid local = numbered(lab());
  Grid exact(global), off(global), left(global);
  paste(exact, local, {100, 0, 0}, PasteRule::kOverwrite);
  paste(off, local, {100, -0.01, 0}, PasteRule::kOverwrite);
  paste(left, local, {100, 2.6, 0}, PasteRule::kOverwrite);  // over half a cell: one column left
  EXPECT_EQ(off, exact);
  EXPECT_EQ(left(20, 1), exact(20, 0));
}

TEST(Paste, WiderGlobalGridCentresTheColumns) {
  Grid g(GridGeometry::centred(800, 300, 5));  // 60 columns
  paste(g, numbered(lab()), {0, 0, 0}, PasteRule::kOverwrite);
  EXPECT_EQ(g(0, 6), 1);  // (60 − 48) / 2 = 6
  EXPECT_EQ(g(0, 5), 0);
}

TEST(Paste, CellsOutsideTheGlobalGridAreDropped) {
  Grid g(GridGeometry::centred(800, 240, 5));
  const Grid local = numbered(lab());
  paste(g, local, {790, 0, 0}, PasteRule::kOverwrite);
  EXPECT_EQ(g(158, 0), local(0, 0));
  EXPECT_EQ(g(159, 47), local(1, 47));
  EXPECT_EQ((g.data() != 0).count(), 2 * 48);
}

TEST(Paste, Rules) {
  Grid g(GridGeometry(1, 3, 5, {0, 0}));
  g.data() << 4, 4, 4;
  Grid l(GridGeometry(1, 3, 5, {0, 0}));
  l.data() << 0, 2, 9;
  Grid a = g;
  paste(a, l, {}, PasteRule::kOverwriteNonzero);
  EXPECT_TRUE((a.data() == (Grid::Array(1, 3) << 4, 2, 9).finished()).all());
  Grid b = g;
  paste(b, l, {}, PasteRule::kMax);
  EXPECT_TRUE((b.data() == (Grid::Array(1, 3) << 4, 4, 9).finished()).all());
  Grid c = g;
  paste(c, l, {}, PasteRule::kOverwrite);
  EXPECT_TRUE((c.data() == l.data()).all());
}

TEST(Paste, EvidenceRulesOnEveryPairOfStates) {
  // Global cells (row) × local cells (column) over the three states U (unknown), F (free) and
  // counts 4 / 2: every combination once, as a 3 × 4 global grid with a 3 × 4 local grid.
  constexpr int U = kUnknown, F = kFree;
  const auto grid = [](std::initializer_list<int> v) {
    Grid out(GridGeometry(1, 12, 5, {0, 0}));
    int j = 0;
    for (const int x : v) out(0, j++) = x;
    return out;
  };
  //                      global: U  U  U  U  F  F  F  F  4  4  4  4
  const Grid global = grid({U, U, U, U, F, F, F, F, 4, 4, 4, 4});
  const Grid local = grid({U, F, 2, 9, U, F, 2, 9, U, F, 2, 9});
  const auto pasted = [&](PasteRule rule) {
    Grid g = global;
    paste(g, local, {}, rule);
    return g;
  };
  // Thesis rule: occupied overwrites, free fills only unknown, unknown leaves the cell.
  EXPECT_EQ(pasted(PasteRule::kOverwriteNonzero), grid({U, F, 2, 9, F, F, 2, 9, 4, 4, 2, 9}));
  // The larger count; with neither occupied, free over unknown.
  EXPECT_EQ(pasted(PasteRule::kMax), grid({U, F, 2, 9, F, F, 2, 9, 4, 4, 4, 9}));
  EXPECT_EQ(pasted(PasteRule::kOverwrite), local);
  // The latest observation wins, free clears a mark; unknown leaves the cell.
  EXPECT_EQ(pasted(PasteRule::kOverwriteObserved), grid({U, F, 2, 9, F, F, 2, 9, 4, F, 2, 9}));
  // The count view (max(cell, 0)) of the first three is the thesis's rule on binary counts.
  const auto counts = [](const Grid& g) { return Grid(g.geometry(), g.data().max(0)); };
  Grid thesis = counts(global);
  const Grid lc = counts(local);
  for (int j = 0; j < 12; ++j) thesis(0, j) = lc(0, j) != 0 ? lc(0, j) : thesis(0, j);
  EXPECT_EQ(counts(pasted(PasteRule::kOverwriteNonzero)), thesis);
}

TEST(Paste, LayersFollowTheDecision) {
  // Layer values are copied where the decision took the local (observed) value: not where the
  // local cell is unknown, and not where the global count stayed (free under an occupied cell).
  Grid g(GridGeometry(1, 4, 5, {0, 0}));
  g.data() << kUnknown, 3, 3, kFree;
  Grid l(GridGeometry(1, 4, 5, {0, 0}));
  l.data() << kFree, kFree, 7, kUnknown;
  WeightGrid gl(g.geometry(), 0.5f), ll(l.geometry(), 0.0f);
  ll.data() << 0.1f, 0.2f, 0.9f, 0.4f;
  WeightGrid* const global_layers[] = {&gl};
  const WeightGrid* const local_layers[] = {&ll};
  pasteWithLayers(g, global_layers, l, local_layers, {}, PasteRule::kOverwriteNonzero);
  EXPECT_EQ(g, (Grid(g.geometry(), (Grid::Array(1, 4) << kFree, 3, 7, kFree).finished())));
  EXPECT_EQ(gl, (WeightGrid(g.geometry(),
                            (WeightGrid::Array(1, 4) << 0.1f, 0.5f, 0.9f, 0.5f).finished())));
}

TEST(GrowToInclude, NewCellsAreUnknownOrTheLayersNeutralValue) {
  Grid g(GridGeometry(1, 1, 5, {0, 0}), 3);
  const Grid big = growToInclude(g, {-5, 0}, {4, 9});
  EXPECT_EQ(big.geometry(), GridGeometry(2, 2, 5, {-5, 0}));
  EXPECT_EQ(big, (Grid(big.geometry(),
                       (Grid::Array(2, 2) << kUnknown, kUnknown, 3, kUnknown).finished())));
  const WeightGrid w = growToInclude(WeightGrid(g.geometry(), 0.9f), {-5, 0}, {4, 9}, 0.5f);
  EXPECT_EQ(w, (WeightGrid(big.geometry(),
                           (WeightGrid::Array(2, 2) << 0.5f, 0.5f, 0.9f, 0.5f).finished())));
}

TEST(GrowToInclude, EverySideKeepsTheOldCellsInPlace) {
  // A 3 x 4 grid grown by 2 rows below, 1 above, 3 columns left and 2 right: each old cell
  // moves by the low growth, every other cell holds the fill.
  WeightGrid g(GridGeometry(3, 4, 5, {0, 0}));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) g(i, j) = static_cast<float>(10 * i + j);
  const WeightGrid big = growToInclude(g, {-10, -15}, {19, 29}, -1.5f);
  ASSERT_EQ(big.geometry(), GridGeometry(6, 9, 5, {-10, -15}));
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 9; ++j) {
      const bool old = i >= 2 && i < 5 && j >= 3 && j < 7;
      EXPECT_EQ(big(i, j), old ? g(i - 2, j - 3) : -1.5f) << i << "," << j;
    }
  }
}

TEST(GrowToInclude, AMapOfManyMegabytesIsGrownLikeASmallOne) {
  // 1200 x 1300 cells (6.2 MB): the new buffer is asked to be backed by 2 MiB pages before it is
  // written; the old cells must still land in place and every new one hold the fill.
  Grid g(GridGeometry(3, 4, 5, {0, 0}));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) g(i, j) = 10 * i + j + 1;
  const Grid big = growToInclude(g, {-5000, -3000}, {999, 3499});
  ASSERT_EQ(big.geometry(), GridGeometry(1200, 1300, 5, {-5000, -3000}));
  EXPECT_EQ((big.data() != kUnknown).count(), 12);
  EXPECT_TRUE((big.data().block(1000, 600, 3, 4) == g.data()).all());
  const WeightGrid w =
      growToInclude(WeightGrid(g.geometry(), 0.25f), {-5000, -3000}, {999, 3499}, 0.5f);
  EXPECT_EQ((w.data() == 0.5f).count(), 1200L * 1300 - 12);
  EXPECT_EQ((w.data().block(1000, 600, 3, 4) == 0.25f).count(), 12);
}

TEST(GrowToInclude, ItsGeometryIsKnownBeforehand) {
  const GridGeometry g(3, 4, 5, {0, 0});
  EXPECT_EQ(grownGeometry(g, {-10, -15}, {19, 29}), GridGeometry(6, 9, 5, {-10, -15}));
  EXPECT_EQ(grownGeometry(g, {1, 1}, {2, 2}), g);  // inside: unchanged
}

TEST(Crop, TakesThePartOnTheSameCellsAndRefusesAnyOther) {
  WeightGrid g(GridGeometry(3, 4, 5, {-10, 20}));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) g(i, j) = static_cast<float>(10 * i + j);
  const GridGeometry part(2, 2, 5, {-5, 30});  // rows 1–2, columns 2–3
  EXPECT_EQ(cellOffset(g.geometry(), part), (Index{1, 2}));
  EXPECT_EQ(crop(g, part),
            (WeightGrid(part, (WeightGrid::Array(2, 2) << 12, 13, 22, 23).finished())));
  Grid counts(g.geometry(), 4);
  counts(2, 3) = 9;
  EXPECT_EQ(crop(counts, part), (Grid(part, (Grid::Array(2, 2) << 4, 4, 4, 9).finished())));
  EXPECT_EQ(crop(counts, counts.geometry()), counts);
  for (const GridGeometry& off : {GridGeometry(2, 2, 5, {-4, 30}),      // between cells
                                  GridGeometry(2, 2, 2.5, {-5, 30}),    // other cells
                                  GridGeometry(3, 2, 5, {-5, 30}),      // past the last row
                                  GridGeometry(2, 2, 5, {-15, 30})}) {  // before the first
    EXPECT_FALSE(cellOffset(g.geometry(), off));
    EXPECT_THROW((void)crop(g, off), Error);
  }
}

TEST(Crop, InPlaceEqualsACropAndKeepsTheBlock) {
  // Every part of a numbered grid, including the whole and single cells, in a small and in a
  // multi-megabyte grid (the storage of a building-sized map): the same cells as crop, and the
  // cells stay in the grid's own block.
  std::mt19937 rng(5);
  for (const auto [rows, cols] : {std::pair{7, 9}, std::pair{1300, 1700}}) {
    Grid g(GridGeometry(rows, cols, 5, {-100, 250}));
    for (long c = 0; c < g.data().size(); ++c) g.data().data()[c] = static_cast<std::int32_t>(c);
    std::vector<GridGeometry> parts{g.geometry(), GridGeometry(1, 1, 5, {-100, 250})};
    for (int k = 0; k < 20; ++k) {
      const int r0 = std::uniform_int_distribution<int>(0, rows - 1)(rng);
      const int c0 = std::uniform_int_distribution<int>(0, cols - 1)(rng);
      const int nr = std::uniform_int_distribution<int>(1, rows - r0)(rng);
      const int nc = std::uniform_int_distribution<int>(1, cols - c0)(rng);
      parts.emplace_back(nr, nc, 5, Eigen::Vector2d(-100 + 5 * r0, 250 + 5 * c0));
    }
    for (const GridGeometry& part : parts) {
      Grid in_place = g;
      const std::int32_t* const block = in_place.data().data();
      cropInPlace(in_place, part);
      ASSERT_EQ(in_place, crop(g, part)) << part.rows() << " x " << part.cols();
#if !defined(__SANITIZE_ADDRESS__)               // its allocator moves every reallocated block
      EXPECT_EQ(in_place.data().data(), block);  // shrunk where it was
#else
      (void)block;
#endif
    }
  }
  WeightGrid w(GridGeometry(3, 4, 5, {-10, 20}), 0.5f);
  w(1, 2) = 2;
  const GridGeometry part(2, 2, 5, {-5, 30});
  cropInPlace(w, part);
  EXPECT_EQ(w, (WeightGrid(part, (WeightGrid::Array(2, 2) << 2, 0.5f, 0.5f, 0.5f).finished())));
  Grid g(GridGeometry(3, 4, 5, {-10, 20}), 4);
  EXPECT_THROW(cropInPlace(g, GridGeometry(2, 2, 5, {-4, 30})), Error);
  EXPECT_EQ(g, Grid(GridGeometry(3, 4, 5, {-10, 20}), 4));  // unchanged
}

TEST(Paste, QuarterTurnMapsEveryCellExactlyOnce) {
  // Global 5 m square centred on the origin; robot at the origin facing +Y (90°).
  Grid g(GridGeometry(100, 100, 5, {-250, -250}));
  const Grid local = numbered(lab());
  paste(g, local, {0, 0, M_PI / 2}, PasteRule::kOverwrite);
  // Local (x, y) → global (−y, x): row 73 − j, column 50 + i.
  for (int i = 0; i < 28; ++i)
    for (int j = 0; j < 48; ++j) ASSERT_EQ(g(73 - j, 50 + i), local(i, j)) << i << "," << j;
  EXPECT_EQ((g.data() != 0).count(), 28 * 48);
}

TEST(Paste, ObliquePoseCoversTheFootprintArea) {
  Grid g(GridGeometry(200, 200, 5, {-500, -500}));
  Grid local(lab(), 1);
  paste(g, local, {33, -12, M_PI / 5}, PasteRule::kOverwrite);
  const double covered = static_cast<double>((g.data() != 0).count());
  EXPECT_NEAR(covered, 28 * 48, 0.05 * 28 * 48);
  // Every written cell's centre lies inside the rotated footprint (pulled, not pushed).
  const Pose2D q{35, -10, M_PI / 5};  // translation rounded to the 5 cm lattice
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j)
      if (g(i, j)) ASSERT_TRUE(lab().indexOf(q.inverse().apply(g.geometry().cellCenter({i, j}))));
}

}  // namespace
}  // namespace gridfuse

namespace gridfuse {
namespace {

TEST(ObservedWindow, BoundsEveryObservedCell) {
  Grid g(GridGeometry(10, 12, 5.0, {0.0, 0.0}));
  EXPECT_TRUE(observedWindow(g).empty());
  g(3, 7) = kFree;
  g(6, 2) = 4;
  const CellWindow w = observedWindow(g);
  EXPECT_EQ(w.row0, 3);
  EXPECT_EQ(w.row1, 7);
  EXPECT_EQ(w.col0, 2);
  EXPECT_EQ(w.col1, 8);
}

TEST(ObservedWindow, MatchesABruteForceBoxOnRandomGrids) {
  std::mt19937 rng(11);
  // Narrow grids, then rows of 16 to 111 cells with few marks (the search skips 16 at a time).
  for (int trial = 0; trial < 400; ++trial) {
    const bool wide = trial >= 200;
    Grid g(GridGeometry(1 + trial % 17, wide ? 16 + (trial * 7) % 96 : 1 + trial % 23, 5.0,
                        {0.0, 0.0}));
    std::bernoulli_distribution mark(wide ? 0.004 * (1 + trial % 5) : 0.02 + 0.01 * (trial % 5));
    CellWindow box{g.rows(), 0, g.cols(), 0};
    for (int i = 0; i < g.rows(); ++i)
      for (int j = 0; j < g.cols(); ++j) {
        if (!mark(rng)) continue;
        g(i, j) = (i + j) % 2 == 0 ? 1 : kFree;
        box = {std::min(box.row0, i), std::max(box.row1, i + 1), std::min(box.col0, j),
               std::max(box.col1, j + 1)};
      }
    const CellWindow w = observedWindow(g);
    if (box.row1 == 0) {
      EXPECT_TRUE(w.empty());
    } else {
      EXPECT_EQ(w, box) << "trial " << trial;
    }
    // Looked for within any box holding every mark (clamped to the grid): the same window.
    std::uniform_int_distribution<int> pad(0, 3);
    const CellWindow within = box.row1 == 0 ? CellWindow{}
                                            : CellWindow{box.row0 - pad(rng), box.row1 + pad(rng),
                                                         box.col0 - pad(rng), box.col1 + pad(rng)};
    EXPECT_EQ(observedWindow(g, within), w) << "trial " << trial;
    EXPECT_EQ(observedWindow(g, CellWindow::all(g.geometry())), w) << "trial " << trial;
  }
}

TEST(ObservedWindow, WithinABoxOnlyItsCellsAreRead) {
  Grid g(GridGeometry(9, 40, 5.0, {0.0, 0.0}));
  g(0, 0) = 1, g(5, 21) = kFree, g(6, 30) = 2, g(8, 39) = 1;
  EXPECT_EQ(observedWindow(g), (CellWindow{0, 9, 0, 40}));
  EXPECT_EQ(observedWindow(g, {4, 8, 4, 35}), (CellWindow{5, 7, 21, 31}));
  EXPECT_EQ(observedWindow(g, {5, 6, 0, 40}), (CellWindow{5, 6, 21, 22}));
  EXPECT_EQ(observedWindow(g, {-3, 2, -9, 3}), (CellWindow{0, 1, 0, 1}));
  EXPECT_TRUE(observedWindow(g, {1, 5, 0, 40}).empty());
  EXPECT_TRUE(observedWindow(g, {0, 9, 22, 22}).empty());
}

TEST(CellWindow, WithinClampsToTheGrid) {
  const GridGeometry g(9, 40, 5.0, {0.0, 0.0});
  EXPECT_EQ((CellWindow{2, 5, 3, 30}.within(g)), (CellWindow{2, 5, 3, 30}));
  EXPECT_EQ((CellWindow{-3, 12, -9, 45}.within(g)), CellWindow::all(g));
  EXPECT_EQ((CellWindow{7, 20, 38, 99}.within(g)), (CellWindow{7, 9, 38, 40}));
  EXPECT_TRUE((CellWindow{10, 12, 0, 40}.within(g)).empty());  // below the grid
  EXPECT_TRUE((CellWindow{5, 3, 0, 40}.within(g)).empty());    // inverted rows stay empty
}

// The windowed correspondence is exactly the whole one restricted to the window's cells, in the
// same order, for straight and rotated poses (the rotated one steps each row's position the same
// way).
TEST(PastedCells, AWindowVisitsExactlyTheWholePastesCellsInIt) {
  const GridGeometry global(200, 180, 5.0, {-500.0, -450.0});
  const GridGeometry local = GridGeometry::centred(300, 400, 5.0);
  const CellWindow w{12, 41, 7, 63};
  for (const double yaw : {0.0, 0.3, -2.1, 3.14159}) {
    const Pose2D pose{37.5, -12.0, yaw, 0.0};
    std::vector<std::pair<long, long>> whole, windowed;
    forEachPastedCell(global, local, pose, [&](long g, long l) {
      const long i = l / local.cols(), j = l % local.cols();
      if (i >= w.row0 && i < w.row1 && j >= w.col0 && j < w.col1) whole.emplace_back(g, l);
    });
    forEachPastedCell(global, local, pose, w, [&](long g, long l) { windowed.emplace_back(g, l); });
    EXPECT_FALSE(whole.empty()) << yaw;
    EXPECT_EQ(windowed, whole) << "yaw " << yaw;
  }
}

// The rotated correspondence as it was first written: every cell of the footprint's box stepped
// and tested, no early end of a row. The stepping shortcuts must keep exactly its calls.
std::vector<std::pair<long, long>> referenceCells(const GridGeometry& gg, const GridGeometry& lg,
                                                  const Pose2D& pose, const CellWindow& w) {
  std::vector<std::pair<long, long>> out;
  const double c = gg.cellCm(), lc = lg.cellCm();
  const Pose2D q = snapToCells(gg, pose);
  const Eigen::Vector2d& o = lg.origin();
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Eigen::Vector2d& corner :
       {o, Eigen::Vector2d(o + Eigen::Vector2d(lg.sizeXCm(), 0)),
        Eigen::Vector2d(o + Eigen::Vector2d(0, lg.sizeYCm())),
        Eigen::Vector2d(o + Eigen::Vector2d(lg.sizeXCm(), lg.sizeYCm()))}) {
    lo = lo.cwiseMin(q.apply(corner));
    hi = hi.cwiseMax(q.apply(corner));
  }
  const Index a = gg.unboundedIndexOf(lo), b = gg.unboundedIndexOf(hi);
  const int r0 = std::max(0, a.row), r1 = std::min(gg.rows() - 1, b.row);
  const int c0 = std::max(0, a.col), c1 = std::min(gg.cols() - 1, b.col);
  const Pose2D inv = q.inverse();
  const Eigen::Vector2d step = Eigen::Vector2d(-std::sin(inv.yaw), std::cos(inv.yaw)) * (c / lc);
  for (int i = r0; i <= r1; ++i) {
    Eigen::Vector2d p = (inv.apply(gg.cellCenter({i, c0})) - o) / lc;
    for (int j = c0; j <= c1; ++j, p += step) {
      if (p.x() >= 0 && p.y() >= 0 && p.x() < lg.rows() && p.y() < lg.cols()) {
        const auto li = static_cast<long>(p.x()), lj = static_cast<long>(p.y());
        if (li >= w.row0 && li < w.row1 && lj >= w.col0 && lj < w.col1)
          out.emplace_back(static_cast<long>(i) * gg.cols() + j, li * lg.cols() + lj);
      }
    }
  }
  return out;
}

TEST(PastedCells, RotatedStepsMakeTheReferenceCalls) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> yaw(-3.2, 3.2), xy(-300.0, 300.0);
  const GridGeometry global(230, 190, 5.0, {-600.0, -500.0});
  const GridGeometry local = GridGeometry::centred(400, 300, 5.0);
  for (int trial = 0; trial < 40; ++trial) {
    const Pose2D pose{xy(rng), xy(rng), trial == 0 ? 0.0 : yaw(rng), 0.0};
    const CellWindow w = trial % 2 == 0 ? CellWindow::all(local)
                                        : CellWindow{trial % 7, 50 + trial, trial % 5, 31 + trial};
    std::vector<std::pair<long, long>> stepped, planned;
    forEachPastedCell(global, local, pose, w, [&](long g, long l) { stepped.emplace_back(g, l); });
    EXPECT_EQ(stepped, referenceCells(global, local, pose, w)) << "trial " << trial;
    const PastePlan plan(global, local, pose, w);
    plan.forEach([&](long g, long l) { planned.emplace_back(g, l); });
    EXPECT_EQ(planned, stepped) << "trial " << trial;
    EXPECT_EQ(plan.size(), static_cast<long>(stepped.size()));
    EXPECT_TRUE(plan.is(global, local, pose, w));
    EXPECT_TRUE(plan.covers(global, local, pose, CellWindow{w.row0, w.row0 + 1, w.col0, w.col1}));
    EXPECT_FALSE(plan.covers(global, local, pose, CellWindow{0, 1, 0, 10000}));
    EXPECT_FALSE(plan.covers(global, local, {pose.x + 1, pose.y, pose.yaw, 0.0}, w));
    EXPECT_FALSE(plan.is(global, local, pose, CellWindow{w.row0, w.row0 + 1, w.col0, w.col1}));
    // Stepped in bands of global rows, the bands built in reverse order: the same calls.
    for (const std::size_t bands : {2u, 3u, 7u, 500u}) {
      const PastePlan banded(global, local, pose, w, {}, bands, [](std::size_t n, const auto& b) {
        for (std::size_t k = n; k-- > 0;) b(k);
      });
      std::vector<std::pair<long, long>> in_bands;
      banded.forEach([&](long g, long l) { in_bands.emplace_back(g, l); });
      EXPECT_EQ(in_bands, stepped) << "trial " << trial << ", " << bands << " bands";
      EXPECT_EQ(banded.size(), plan.size());
      EXPECT_TRUE(banded.is(global, local, pose, w));
    }
  }
}

TEST(PastePlan, MaskedBandedPlansOfAnyCellRatioAreTheSteppedPasteFiltered) {
  // A plan is stepped on vectors where the CPU has them (eight rows side by side) and by
  // `forEachPastedRun` otherwise: for local cells finer, equal and coarser than the global ones,
  // windows cut anywhere (a partial last group of rows, rows with no cell) and random masks, a
  // plan is exactly the stepped pairs whose local cell the mask keeps, in order.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> yaw(-3.2, 3.2), xy(-400.0, 400.0);
  const GridGeometry global(173, 211, 5.0, {-520.0, -610.0});
  for (int trial = 0; trial < 60; ++trial) {
    const double lc = std::array{2.5, 5.0, 10.0, 4.0}[trial % 4];
    const GridGeometry local = GridGeometry::centred((97 + trial) * lc, (131 - trial) * lc, lc);
    const Pose2D pose{xy(rng), xy(rng), yaw(rng), 0.0};
    std::uniform_int_distribution<int> row(0, local.rows()), col(0, local.cols());
    const int ra = row(rng), rb = row(rng), ca = col(rng), cb = col(rng);
    const int r0 = std::min(ra, rb), r1 = std::max(ra, rb);
    const int c0 = std::min(ca, cb), c1 = std::max(ca, cb);
    const CellWindow w = trial % 5 == 0 ? CellWindow::all(local) : CellWindow{r0, r1, c0, c1};
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(local.cells()));
    std::bernoulli_distribution keep(trial % 3 == 0 ? 1.0 : 0.4);
    for (auto& m : mask) m = keep(rng) ? 1 : 0;
    std::vector<std::pair<long, long>> expected;
    forEachPastedCell(global, local, pose, w, [&](long g, long l) {
      if (mask[static_cast<std::size_t>(l)] != 0) expected.emplace_back(g, l);
    });
    for (const std::size_t bands : {1u, 3u, 64u}) {
      const PastePlan plan(global, local, pose, w, mask, bands, [](std::size_t n, const auto& b) {
        for (std::size_t k = 0; k < n; ++k) b(k);
      });
      std::vector<std::pair<long, long>> planned;
      plan.forEach([&](long g, long l) { planned.emplace_back(g, l); });
      EXPECT_EQ(planned, expected) << "trial " << trial << ", " << bands << " bands";
      EXPECT_EQ(plan.size(), static_cast<long>(expected.size()));
    }
  }
}

TEST(RowBand, CutsTheRowsIntoConsecutiveBandsOfNearlyEqualHeight) {
  for (const int rows : {0, 1, 5, 17, 400}) {
    for (const std::size_t count : {1u, 2u, 3u, 8u}) {
      int next = -3;
      for (std::size_t k = 0; k < count; ++k) {
        const auto [first, last] = RowBand{k, count}.of(-3, rows - 3);
        EXPECT_EQ(first, next) << rows << " rows, band " << k << " of " << count;
        EXPECT_LE(last - first, rows / static_cast<int>(count) + 1);
        EXPECT_GE(last - first, rows / static_cast<int>(count));
        next = last;
      }
      EXPECT_EQ(next, rows - 3);
    }
  }
  EXPECT_EQ(RowBand{}.of(4, 2), (std::pair<int, int>{4, 4}));  // an empty range stays empty
}

TEST(Paste, APlanGivesTheSteppedPaste) {
  // A plan for a wider window than the local grid's observed one: unknown cells change nothing,
  // so the replayed paste is the stepped one, under every rule and with layers.
  const GridGeometry gg(150, 150, 5.0, {-300.0, -300.0});
  Grid local(GridGeometry::centred(250, 250, 5.0));
  WeightGrid layer(local.geometry(), 0.5f);
  for (int i = 10; i < 30; ++i)
    for (int j = 5; j < 40; ++j) {
      local(i, j) = (i * 7 + j) % 5 == 0 ? 3 : kFree;
      layer(i, j) = static_cast<float>(i + j) / 100.0f;
    }
  const Pose2D pose{20.0, 10.0, 0.7, 0.0};
  const PastePlan plan(gg, local.geometry(), pose, CellWindow{5, 45, 0, 50});
  for (const PasteRule rule : {PasteRule::kOverwriteNonzero, PasteRule::kMax,
                               PasteRule::kOverwriteObserved, PasteRule::kOverwrite}) {
    Grid stepped(gg, 2), planned(gg, 2);
    stepped(60, 60) = planned(60, 60) = kFree;
    WeightGrid stepped_layer(gg, 0.5f), planned_layer(gg, 0.5f);
    WeightGrid* const sl[] = {&stepped_layer};
    WeightGrid* const pl[] = {&planned_layer};
    const WeightGrid* const ll[] = {&layer};
    pasteWithLayers(stepped, sl, local, ll, pose, rule);
    pasteWithLayers(planned, pl, local, ll, pose, rule, observedWindow(local), &plan);
    EXPECT_TRUE(planned == stepped) << static_cast<int>(rule);
    EXPECT_TRUE(planned_layer == stepped_layer) << static_cast<int>(rule);
    Grid a(gg), b(gg), c(gg);
    paste(a, local, pose, rule);
    paste(b, local, pose, rule, observedWindow(local), &plan);
    EXPECT_TRUE(a == b) << static_cast<int>(rule);
    // Masked to the observed cells, as the host builds it: fewer cells, the same map.
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(local.data().size()));
    for (std::size_t k = 0; k < mask.size(); ++k) mask[k] = local.data().data()[k] != kUnknown;
    const PastePlan masked(gg, local.geometry(), pose, CellWindow{5, 45, 0, 50}, mask);
    EXPECT_LT(masked.size(), plan.size());
    paste(c, local, pose, rule, observedWindow(local), &masked);
    EXPECT_TRUE(a == c) << static_cast<int>(rule);
    EXPECT_FALSE(masked.is(gg, local.geometry(), pose, CellWindow{5, 45, 0, 50}));
    const PastePlan masked_bands(gg, local.geometry(), pose, CellWindow{5, 45, 0, 50}, mask, 4,
                                 [](std::size_t n, const auto& b) {
                                   for (std::size_t k = 0; k < n; ++k) b(k);
                                 });
    EXPECT_EQ(masked_bands.size(), masked.size());
    Grid d(gg);
    paste(d, local, pose, rule, observedWindow(local), &masked_bands);
    EXPECT_TRUE(a == d) << static_cast<int>(rule);
  }
}

TEST(Paste, SkippingUnknownCellsChangesNothing) {
  // A local grid observed only in a patch, pasted rotated under every rule: the same global map
  // as pasting cell by cell through the whole correspondence.
  const GridGeometry gg(120, 120, 5.0, {-300.0, -300.0});
  Grid local(GridGeometry::centred(200, 200, 5.0));
  for (int i = 10; i < 25; ++i)
    for (int j = 5; j < 30; ++j) local(i, j) = (i * 7 + j) % 5 == 0 ? 3 : kFree;
  for (const PasteRule rule : {PasteRule::kOverwriteNonzero, PasteRule::kMax,
                               PasteRule::kOverwriteObserved, PasteRule::kOverwrite}) {
    Grid fast(gg), slow(gg);
    fast(60, 60) = slow(60, 60) = 2;
    const Pose2D pose{20.0, 10.0, 0.7, 0.0};
    paste(fast, local, pose, rule);
    // The reference: every covered cell, the rule applied through a one-cell paste.
    forEachPastedCell(gg, local.geometry(), pose, [&](long g, long l) {
      Grid one(GridGeometry(1, 1, 5.0, {0.0, 0.0}), slow.data().data()[g]);
      Grid src(GridGeometry(1, 1, 5.0, {0.0, 0.0}), local.data().data()[l]);
      paste(one, src, {0.0, 0.0, 0.0, 0.0}, rule);
      slow.data().data()[g] = one(0, 0);
    });
    EXPECT_TRUE(fast == slow) << static_cast<int>(rule);
  }
}

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
TEST(Allocator, FreedMapsStayInTheHeap) {
  // An 8 MiB map (a building at 5 cm) is allocated from the heap, not as its own mapping, once
  // the settings are made; glibc's default maps it separately (above its 128 KiB threshold).
  keepFreedMapsInTheHeap();
  const int mapped_before = mallinfo2().hblks;
  {
    const WeightGrid map(GridGeometry(1448, 1448, 5, {0, 0}), 0.5f);
    EXPECT_EQ(mallinfo2().hblks, mapped_before);
  }
  // Beyond 32 MiB, and more than the heap's top has room for (64 MiB), it is a mapping still.
  std::vector<char> big(100u << 20);
  EXPECT_EQ(mallinfo2().hblks, mapped_before + 1);
}
#endif

#if defined(__linux__)
// The kernel's flags of the mapping holding `address` ("VmFlags:" of /proc/self/smaps).
std::string vmFlagsAt(const void* address) {
  std::ifstream smaps("/proc/self/smaps");
  const auto at = reinterpret_cast<std::uintptr_t>(address);
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    unsigned long lo = 0, hi = 0;
    if (std::sscanf(line.c_str(), "%lx-%lx ", &lo, &hi) == 2 && line.find(':') > line.find(' ')) {
      inside = lo <= at && at < hi;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      return line;
    }
  }
  return "";
}

TEST(Allocator, LargeBuffersAreAdvisedHugePagesBeforeTheirFirstWrite) {
  if (!std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled")) {
    GTEST_SKIP() << "this kernel has no transparent huge pages";
  }
  keepFreedMapsInTheHeap();
  // Two maps carved one after the other: the advice reaches past the first one's end.
  const WeightGrid a(GridGeometry(1200, 1200, 5, {0, 0}), 0.5f);
  const WeightGrid b(GridGeometry(1200, 1200, 5, {0, 0}), 0.5f);
  for (const WeightGrid* g : {&a, &b}) {
    const float* d = g->data().data();
    for (const float* p : {d + g->data().size() / 2, d + g->data().size() - 1}) {
      EXPECT_NE(vmFlagsAt(p).find(" hg"), std::string::npos) << vmFlagsAt(p);
    }
  }
}
#endif

}  // namespace
}  // namespace gridfuse
