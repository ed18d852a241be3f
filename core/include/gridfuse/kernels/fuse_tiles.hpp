#pragma once

// The tile loop that cell-wise fusion plugins share: decide a tile of cells, then count every
// sensor's Type I agreement with it while the tile is still in L1.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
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

/// Cells [begin, end) of a grid, as row-major flat indices.
struct CellRange {
  long begin = 0;
  long end = 0;
};

/// The whole rows of a grid with `cols` columns that hold `window` (the cells of a local grid a
/// fusion must decide when every other cell is unknown in every input).
[[nodiscard]] inline CellRange rowsOf(const CellWindow& window, int cols) {
  if (window.empty()) return {};
  return {static_cast<long>(window.row0) * cols, static_cast<long>(window.row1) * cols};
}

/// The fused grid of a pass that decides the cells of `range` (every cell without one): the cells
/// outside the range hold `outside`, those inside are left for the pass, which writes each of them.
[[nodiscard]] inline Grid fusedGridFor(const GridGeometry& geometry,
                                       const std::optional<CellRange>& range,
                                       std::int32_t outside = kUnknown) {
  Grid fused = Grid::uninitialized(geometry);
  std::int32_t* const d = fused.data().data();
  const long cells = fused.data().size();
  const CellRange r = range.value_or(CellRange{0, cells});
  std::fill(d, d + r.begin, outside);
  std::fill(d + r.end, d + cells, outside);
  return fused;
}

/// One tiled fusion pass with Type I feedback: for each tile of `kTileCells` cells,
/// `decide(inputs, base, m, out)` writes the fused cells [base, base + m) to `out` (reading the
/// sensor grids through `inputs`, one base pointer per sensor) and returns how many it made
/// occupied; then, with `feedback`, every sensor's counts against the tile are accumulated while
/// it is still in L1. Returns the complete counts, one per sensor (empty without `feedback`).
///
/// With `range`, only its cells are decided: the caller guarantees that every input is unknown
/// outside it and that `fused` already holds there what `decide` makes of such cells.
template <typename Decide>
std::vector<TypeICounts> fuseTiles(GridSpan grids, Grid& fused, bool feedback, Decide&& decide,
                                   std::optional<CellRange> range = {}) {
  std::vector<const std::int32_t*> inputs;
  for (const Grid& g : grids) inputs.push_back(g.data().data());
  std::int32_t* const out = fused.data().data();
  const long cells = fused.data().size();
  const CellRange r = range.value_or(CellRange{0, cells});
  std::vector<TypeICounts> counts(feedback ? grids.size() : 0);
  long occupied = 0;
  forEachTile(r.end - r.begin, [&](long first, long m) {
    const long base = r.begin + first;
    occupied += decide(inputs.data(), base, m, out + base);
    for (std::size_t i = 0; i < counts.size(); ++i)
      accumulateTypeI(inputs[i] + base, out + base, m, counts[i]);
  });
  for (TypeICounts& c : counts) {
    c.fused_occupied = occupied;
    c.cells = cells;
  }
  return counts;
}

}  // namespace gridfuse
