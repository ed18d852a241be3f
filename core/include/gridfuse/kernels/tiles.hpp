#pragma once

#include <algorithm>

namespace gridfuse {

/// Cells per tile for cell-wise fusion kernels: the per-tile accumulators of a few sensors stay
/// in L1, so a kernel reads each input once and writes its output once (memory-speed fusion).
inline constexpr long kTileCells = 512;

/// Calls `f(first, count)` for consecutive tiles covering [0, n).
template <typename F>
void forEachTile(long n, F&& f) {
  for (long base = 0; base < n; base += kTileCells) f(base, std::min(kTileCells, n - base));
}

}  // namespace gridfuse
