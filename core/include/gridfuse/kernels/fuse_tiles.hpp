#pragma once

// The tile loop that cell-wise fusion plugins share: decide a tile of cells, then count every
// sensor's Type I agreement with it while the tile is still in L1.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "gridfuse/grid/grid.hpp"
#include "gridfuse/grid/grid_span.hpp"
#include "gridfuse/grid/paste.hpp"
#include "gridfuse/kernels/tiles.hpp"
#include "gridfuse/measures/performance.hpp"

namespace gridfuse {

/// Adds the Type I counts of `m` cells of a sensor grid `ls` against fused cells `fused` (both
/// raw pointers into tiles): the kernel fusion plugins run while fusing. `fused_occupied` and
/// `cells` are left to the caller (they are the same for every sensor).
inline void accumulateTypeI(const std::int32_t* __restrict__ ls,
                            const std::int32_t* __restrict__ fused, long m, TypeICounts& counts) {
  int both = 0, marked = 0;  // per tile: fits in 32 bits and vectorises
  for (long c = 0; c < m; ++c) {
    const int a = ls[c] > 0 ? 1 : 0, b = fused[c] > 0 ? 1 : 0;
    both += a & b;
    marked += a;
  }
  counts.both += both;
  counts.ls_occupied += marked;
}

/// Calls `f(base, m)` for runs of consecutive cells [base, base + m) (row-major flat indices,
/// at most `kTileCells` each, in storage order) covering the cells a fusion decides: with
/// `window`, those of its box in a grid of `cols` columns (each of its rows from `col0` to
/// `col1`; a box of whole rows in tiles from its first cell); without, all `cells` in tiles from
/// the first.
template <typename F>
void forEachRun(const std::optional<CellWindow>& window, int cols, long cells, F&& f) {
  if (!window) {
    forEachTile(cells, f);
    return;
  }
  if (window->empty()) return;
  if (window->col0 == 0 && window->col1 == cols) {  // whole rows: tiles over one range
    const long begin = static_cast<long>(window->row0) * cols;
    forEachTile(static_cast<long>(window->row1) * cols - begin,
                [&](long first, long m) { f(begin + first, m); });
    return;
  }
  for (int i = window->row0; i < window->row1; ++i) {
    const long row = static_cast<long>(i) * cols;
    for (long c = window->col0; c < window->col1; c += kTileCells)
      f(row + c, std::min(kTileCells, window->col1 - c));
  }
}

/// Storage for an instance's next fused grid that the host hands back (`FusionInput::spare`):
/// one of the instance's earlier fused grids that nothing reads any more, so that only the cells
/// outside the new window that were written then need writing, not all of a fresh grid's.
struct SpareGrid {
  /// The storage, when the host has one of this geometry to give (`fusedGridFor` takes it).
  std::optional<Grid> grid;
  /// Every cell of `grid` outside this window is `kUnknown` (nullopt: nothing is known).
  std::optional<CellWindow> dirty;
  /// Noted by `fusedGridFor` for the grid it returns: the window it left to the pass (nullopt:
  /// every cell) and whether the cells outside are `kUnknown`. The host keeps it with the grid.
  struct Made {
    std::optional<CellWindow> window;
    bool unknown_outside = false;
    /// The window outside which the grid is `kUnknown`, when there is one.
    [[nodiscard]] std::optional<CellWindow> unknownOutside() const {
      return unknown_outside ? window : std::nullopt;
    }
  };
  std::optional<Made> made;
};

/// The fused grid of a pass that decides the cells of `window`'s box (every cell without one):
/// the cells outside hold `outside`, those inside are left for the pass, which writes each of
/// them. With the host's `spare` (FusionInput::spare), its storage is reused and only its cells
/// outside the window that may differ from `outside` are written; the caller must then leave the
/// cells outside `window` as they are (the host relies on it when it hands the grid back).
[[nodiscard]] inline Grid fusedGridFor(const GridGeometry& geometry,
                                       const std::optional<CellWindow>& window,
                                       std::int32_t outside = kUnknown,
                                       SpareGrid* spare = nullptr) {
  // The cells that may hold something other than `outside`: all of a fresh grid's.
  CellWindow todo = CellWindow::all(geometry);
  std::optional<Grid> reused;
  if (spare != nullptr) {
    if (spare->grid && spare->grid->geometry() == geometry) {
      reused = std::move(spare->grid);
      if (spare->dirty && outside == kUnknown) todo = spare->dirty->within(geometry);
    }
    spare->grid.reset();
    spare->made = SpareGrid::Made{window, outside == kUnknown};
  }
  Grid fused = reused ? std::move(*reused) : Grid::uninitialized(geometry);
  if (!window) return fused;
  std::int32_t* const d = fused.data().data();
  const long cols = geometry.cols();
  const CellWindow& w = *window;
  // Each row of `todo`: whole outside the window's rows, else on either side of its columns.
  for (int i = todo.row0; i < todo.row1; ++i) {
    std::int32_t* const row = d + static_cast<long>(i) * cols;
    if (w.empty() || i < w.row0 || i >= w.row1) {
      std::fill(row + todo.col0, row + todo.col1, outside);
      continue;
    }
    std::fill(row + todo.col0, row + std::clamp(w.col0, todo.col0, todo.col1), outside);
    std::fill(row + std::clamp(w.col1, todo.col0, todo.col1), row + todo.col1, outside);
  }
  return fused;
}

/// What `fuseTiles` counted.
struct FusedCounts {
  /// Every sensor's Type I counts against the fused grid (with `feedback`; else empty).
  std::vector<TypeICounts> sensors;
  /// How many cells the pass made occupied: with a window, the whole grid's count when none of
  /// the cells outside is occupied (as `fusedGridFor` leaves them unless `outside` is).
  long occupied = 0;
};

/// One tiled fusion pass with Type I feedback: for each run of at most `kTileCells` cells,
/// `decide(inputs, base, m, out)` writes the fused cells [base, base + m) to `out` (reading the
/// sensor grids through `inputs`, one base pointer per sensor) and returns how many it made
/// occupied; then, with `feedback`, every sensor's counts against the run are accumulated while
/// it is still in L1. Returns the complete counts, one per sensor (empty without `feedback`), and
/// the number of occupied cells.
///
/// With `window`, only the cells of its box are decided (`forEachRun`): the caller guarantees
/// that every input is unknown outside it and that `fused` already holds there what `decide`
/// makes of such cells, and none of them occupied (`fusedGridFor`).
template <typename Decide>
FusedCounts fuseTiles(GridSpan grids, Grid& fused, bool feedback, Decide&& decide,
                      const std::optional<CellWindow>& window = {}) {
  std::vector<const std::int32_t*> inputs;
  for (const Grid& g : grids) inputs.push_back(g.data().data());
  std::int32_t* const out = fused.data().data();
  const long cells = fused.data().size();
  std::vector<TypeICounts> counts(feedback ? grids.size() : 0);
  long occupied = 0;
  forEachRun(window, fused.cols(), cells, [&](long base, long m) {
    occupied += decide(inputs.data(), base, m, out + base);
    for (std::size_t i = 0; i < counts.size(); ++i)
      accumulateTypeI(inputs[i] + base, out + base, m, counts[i]);
  });
  for (TypeICounts& c : counts) {
    c.fused_occupied = occupied;
    c.cells = cells;
  }
  return {std::move(counts), occupied};
}

}  // namespace gridfuse
