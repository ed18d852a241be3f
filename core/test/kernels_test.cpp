#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "gridfuse/kernels/fuse_tiles.hpp"

namespace gridfuse {
namespace {

// Rows of 700 cells: a window's row is split into runs of at most kTileCells (512).
const GridGeometry kGeometry(23, 700, 5, {0, 0});

std::vector<CellWindow> someWindows() {
  return {{3, 9, 40, 650},
          {0, 23, 0, 700},
          {22, 23, 699, 700},
          {5, 6, 0, 1},
          {0, 23, 100, 101},
          {7, 12, 0, 700},
          {},
          {4, 4, 0, 700},
          {2, 9, 300, 300}};
}

TEST(FuseTiles, RunsCoverAWindowsBoxInStorageOrder) {
  for (const CellWindow& w : someWindows()) {
    std::vector<long> visited;
    forEachRun(w, kGeometry.cols(), kGeometry.cells(), [&](long base, long m) {
      EXPECT_GE(m, 1);
      EXPECT_LE(m, kTileCells);
      for (long c = base; c < base + m; ++c) visited.push_back(c);
    });
    std::vector<long> box;
    for (int i = w.row0; !w.empty() && i < w.row1; ++i) {
      for (int j = w.col0; j < w.col1; ++j) box.push_back(static_cast<long>(i) * 700 + j);
    }
    EXPECT_EQ(visited, box) << w.row0 << ".." << w.row1 << " x " << w.col0 << ".." << w.col1;
  }
  // Without a window: tiles over every cell, from the first.
  std::vector<std::pair<long, long>> tiles;
  forEachRun(std::nullopt, 700, kGeometry.cells(),
             [&](long b, long m) { tiles.emplace_back(b, m); });
  const long cells = kGeometry.cells();
  ASSERT_EQ(tiles.size(), static_cast<std::size_t>((cells + kTileCells - 1) / kTileCells));
  for (std::size_t t = 0; t < tiles.size(); ++t)
    EXPECT_EQ(tiles[t].first, static_cast<long>(t) * kTileCells);
  EXPECT_EQ(tiles.back().first + tiles.back().second, cells);
}

TEST(FuseTiles, FusedGridForFillsExactlyTheCellsOutsideTheBox) {
  for (const CellWindow& w : someWindows()) {
    Grid g = fusedGridFor(kGeometry, w, 5);
    forEachRun(w, 700, g.data().size(), [&](long base, long m) {
      for (long c = base; c < base + m; ++c) g.data().data()[c] = 9;
    });
    for (int i = 0; i < g.rows(); ++i) {
      for (int j = 0; j < g.cols(); ++j) {
        const bool inside = !w.empty() && i >= w.row0 && i < w.row1 && j >= w.col0 && j < w.col1;
        ASSERT_EQ(g(i, j), inside ? 9 : 5) << "cell " << i << ", " << j;
      }
    }
  }
}

TEST(FuseTiles, FusedGridForReusesASpareWritingOnlyWhatChanged) {
  // A spare grid: junk (7) in its dirty window, unknown elsewhere, as the host hands back an
  // earlier fused grid. Whatever the windows, the grid made from it holds `outside` outside the
  // new window, on the spare's storage; the new window's cells are left to the pass.
  const std::vector<CellWindow> windows = someWindows();
  for (const CellWindow& dirty : windows) {
    for (const CellWindow& w : windows) {
      for (const std::int32_t outside : {kUnknown, 5}) {
        Grid old(kGeometry);
        for (int i = dirty.row0; !dirty.empty() && i < dirty.row1; ++i) {
          for (int j = dirty.col0; j < dirty.col1; ++j) old(i, j) = 7;
        }
        const std::int32_t* const storage = old.data().data();
        SpareGrid spare{std::move(old), dirty, std::nullopt};
        const Grid g = fusedGridFor(kGeometry, w, outside, &spare);
        EXPECT_EQ(g.data().data(), storage);
        EXPECT_FALSE(spare.grid) << "taken";
        ASSERT_TRUE(spare.made);
        EXPECT_EQ(spare.made->window, std::optional<CellWindow>(w));
        EXPECT_EQ(spare.made->unknown_outside, outside == kUnknown);
        for (int i = 0; i < g.rows(); ++i) {
          for (int j = 0; j < g.cols(); ++j) {
            const bool inside =
                !w.empty() && i >= w.row0 && i < w.row1 && j >= w.col0 && j < w.col1;
            if (!inside) ASSERT_EQ(g(i, j), outside) << "cell " << i << ", " << j;
          }
        }
      }
    }
  }
  // A spare of another geometry is dropped for a fresh grid; without a window the spare is
  // handed over as it is (the pass writes every cell).
  SpareGrid other{Grid(GridGeometry(4, 4, 5, {0, 0})), std::nullopt, std::nullopt};
  const Grid fresh = fusedGridFor(kGeometry, someWindows().front(), 0, &other);
  EXPECT_EQ(fresh.geometry(), kGeometry);
  EXPECT_FALSE(other.grid);
  Grid whole(kGeometry, 3);
  const std::int32_t* const storage = whole.data().data();
  SpareGrid all{std::move(whole), CellWindow{}, std::nullopt};
  const Grid g = fusedGridFor(kGeometry, std::nullopt, 0, &all);
  EXPECT_EQ(g.data().data(), storage);
  EXPECT_EQ(g(0, 0), 3);
  ASSERT_TRUE(all.made);
  EXPECT_FALSE(all.made->window);
}

TEST(FuseTiles, ABoxHoldingTheObservedCellsChangesNothing) {
  // OR of two inputs observed only in a box: fused over the box (the rest filled unoccupied), the
  // grid and the Type I counts are those of the pass over every cell.
  std::mt19937 rng(5);  // fixed seed
  const auto decide = [](const std::int32_t* const* in, long base, long m, std::int32_t* out) {
    long occupied = 0;
    for (long c = 0; c < m; ++c) {
      out[c] = in[0][base + c] > 0 || in[1][base + c] > 0 ? 1 : 0;
      occupied += out[c];
    }
    return occupied;
  };
  for (const CellWindow& w : someWindows()) {
    std::vector<Grid> in(2, Grid(kGeometry));
    for (Grid& g : in) {
      for (int i = w.row0; !w.empty() && i < w.row1; ++i) {
        for (int j = w.col0; j < w.col1; ++j) {
          const unsigned v = rng() % 3;
          g(i, j) = v == 0 ? 1 + static_cast<int>(rng() % 4) : (v == 1 ? kFree : kUnknown);
        }
      }
    }
    Grid boxed = fusedGridFor(kGeometry, w, 0), whole = Grid::uninitialized(kGeometry);
    const FusedCounts boxed_counts = fuseTiles(in, boxed, true, decide, w);
    const FusedCounts whole_counts = fuseTiles(in, whole, true, decide);
    EXPECT_EQ(boxed_counts.occupied, whole_counts.occupied);
    EXPECT_EQ(whole_counts.occupied, countOccupied(whole));
    const std::vector<TypeICounts>& a = boxed_counts.sensors;
    const std::vector<TypeICounts>& b = whole_counts.sensors;
    EXPECT_TRUE(boxed == whole) << w.row0 << ".." << w.row1 << " x " << w.col0 << ".." << w.col1;
    ASSERT_EQ(a.size(), 2U);
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].both, b[k].both);
      EXPECT_EQ(a[k].ls_occupied, b[k].ls_occupied);
      EXPECT_EQ(a[k].fused_occupied, b[k].fused_occupied);
      EXPECT_EQ(a[k].cells, b[k].cells);
    }
  }
}

}  // namespace
}  // namespace gridfuse
