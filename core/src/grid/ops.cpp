#include "gridfuse/grid/ops.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <cstdint>
#include <cstring>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "gridfuse/error.hpp"
#include "gridfuse/grid/paste.hpp"

namespace gridfuse {

std::optional<PasteRule> parsePasteRule(std::string_view text) {
  if (text == "overwrite_nonzero") return PasteRule::kOverwriteNonzero;
  if (text == "max") return PasteRule::kMax;
  if (text == "overwrite") return PasteRule::kOverwrite;
  if (text == "overwrite_observed") return PasteRule::kOverwriteObserved;
  return std::nullopt;
}

std::string_view toString(PasteRule rule) {
  switch (rule) {
    case PasteRule::kOverwriteNonzero:
      return "overwrite_nonzero";
    case PasteRule::kMax:
      return "max";
    case PasteRule::kOverwrite:
      return "overwrite";
    case PasteRule::kOverwriteObserved:
      return "overwrite_observed";
  }
  return "?";
}

Grid binarize(const Grid& grid) {
  return Grid(grid.geometry(), (grid.data() > 0).cast<std::int32_t>());
}

Grid resample(const Grid& src, const GridGeometry& dst) {
  Grid out(dst);
  const GridGeometry& sg = src.geometry();
  for (int i = 0; i < dst.rows(); ++i) {
    for (int j = 0; j < dst.cols(); ++j) {
      if (const auto idx = sg.indexOf(dst.cellCenter({i, j}))) out(i, j) = src.at(*idx);
    }
  }
  return out;
}

Grid translateCells(const Grid& grid, int d_rows, int d_cols) {
  if (d_rows == 0 && d_cols == 0) return grid;
  Grid out(grid.geometry());
  const int rows = grid.rows(), cols = grid.cols();
  const int r0 = std::max(0, d_rows), r1 = std::min(rows, rows + d_rows);
  const int c0 = std::max(0, d_cols), c1 = std::min(cols, cols + d_cols);
  if (r0 < r1 && c0 < c1) {
    out.data().block(r0, c0, r1 - r0, c1 - c0) =
        grid.data().block(r0 - d_rows, c0 - d_cols, r1 - r0, c1 - c0);
  }
  return out;
}

namespace {

// True when the rotation is negligible: the transform is then a pure whole-cell translation.
bool noRotation(double yaw) { return std::abs(Pose2D::normalizeAngle(yaw)) < 1e-9; }

// Whole cells in `v` cells, truncated toward zero / floored, tolerant to the rounding noise of
// pose arithmetic (9.999999999 cm must count as two 5 cm cells).
constexpr double kCellEps = 1e-9;
double truncCells(double v) { return std::trunc(v + (v > 0 ? kCellEps : -kCellEps)); }

// Whether the `kSpan` cells from `cells` on are all unknown: one OR over a fixed count, which
// vectorises (a loop that stops at the first observed cell is compiled one cell at a time).
constexpr int kSpan = 16;
bool unknownSpan(const std::int32_t* cells) {
  static_assert(kUnknown == 0);
  std::int32_t any = 0;
  for (int k = 0; k < kSpan; ++k) any |= cells[k];
  return any == 0;
}

// Widens `w` (rows so far from the top) by row `i`, whose columns [c0, c1) hold an observed cell:
// only what could widen the window so far is searched, a span of cells at a time, then cell by
// cell.
void widenBy(CellWindow& w, const std::int32_t* row, int i, int c0, int c1) {
  int lo = c0;
  while (lo + kSpan <= w.col0 && unknownSpan(row + lo)) lo += kSpan;
  while (lo < w.col0 && row[lo] == kUnknown) ++lo;
  int hi = c1;
  while (hi - kSpan >= w.col1 && unknownSpan(row + hi - kSpan)) hi -= kSpan;
  while (hi > w.col1 && row[hi - 1] == kUnknown) --hi;
  w.row0 = std::min(w.row0, i), w.row1 = i + 1;
  w.col0 = std::min(w.col0, lo), w.col1 = std::max(w.col1, hi);
}

}  // namespace

Grid rigidShift(const Grid& grid, const Pose2D& from, const Pose2D& to) {
  // delta = pose of the new frame in the old frame; a point p (new frame) is delta.apply(p) (old).
  Pose2D delta = from.between(to);
  const double c = grid.geometry().cellCm();
  const double dr = truncCells(delta.x / c), dc = truncCells(delta.y / c);  // algorithms.md §2.3
  if (noRotation(delta.yaw)) {
    return translateCells(grid, -static_cast<int>(dr), -static_cast<int>(dc));
  }
  delta.x = dr * c;
  delta.y = dc * c;
  const GridGeometry& g = grid.geometry();
  Grid out(g);
  const double cd = std::cos(delta.yaw), sd = std::sin(delta.yaw);
  const Eigen::Vector2d step_c(-sd * c, cd * c);  // one column further, in the old frame
  for (int i = 0; i < g.rows(); ++i) {
    Eigen::Vector2d p = delta.apply(g.cellCenter({i, 0}));
    for (int j = 0; j < g.cols(); ++j, p += step_c) {
      if (const auto idx = g.indexOf(p)) out(i, j) = grid.at(*idx);
    }
  }
  return out;
}

bool shiftMovesNothing(double cell_cm, const Pose2D& from, const Pose2D& to) {
  const Pose2D delta = from.between(to);
  return noRotation(delta.yaw) && truncCells(delta.x / cell_cm) == 0 &&
         truncCells(delta.y / cell_cm) == 0;
}

namespace {

// The rules on evidence cells (n > 0 occupied, kFree, kUnknown). Each keeps the count view
// max(cell, 0) exactly what the rule makes of binary counts, and free evidence fills in only what
// the count view leaves empty.
template <PasteRule kRule>
std::int32_t apply(std::int32_t global, std::int32_t local) {
  if constexpr (kRule == PasteRule::kOverwriteNonzero) {
    // Occupied overwrites; free fills cells never observed; unknown leaves the cell as it is.
    return (local > 0 || global == kUnknown) ? local : global;
  } else if constexpr (kRule == PasteRule::kMax) {
    // The larger count; where neither is occupied, free wins over unknown.
    const std::int32_t m = std::max(global, local);
    return m > 0 ? m : std::min(global, local);
  } else if constexpr (kRule == PasteRule::kOverwriteObserved) {
    // The latest observation wins, free included (stale marks are cleared); unknown leaves it.
    return local != kUnknown ? local : global;
  } else {
    return local;
  }
}

}  // namespace

CellWindow observedWindow(const Grid& local) {
  return observedWindow(local, CellWindow::all(local.geometry()));
}

CellWindow observedWindow(const Grid& local, const CellWindow& within) {
  const int rows = local.rows(), cols = local.cols();
  const auto [r0, r1, c0, c1] = within.within(local.geometry());
  if (r0 == r1 || c0 == c1) return {};
  CellWindow w{rows, 0, cols, 0};
  const std::int32_t* const d = local.data().data();  // row-major: (i, j) at i·cols + j
  // Most rows of a long-range local grid are unobserved: compare whole rows with zeros first
  // (kUnknown is 0; memcmp is vectorised), then find the ends of the others.
  static_assert(kUnknown == 0);
  const std::vector<std::int32_t> zeros(static_cast<std::size_t>(c1 - c0), 0);
  const std::size_t row_bytes = zeros.size() * sizeof(std::int32_t);
  for (int i = r0; i < r1; ++i) {
    const std::int32_t* const row = d + static_cast<long>(i) * cols;
    if (std::memcmp(row + c0, zeros.data(), row_bytes) != 0) widenBy(w, row, i, c0, c1);
  }
  return w.row1 == 0 ? CellWindow{} : w;
}

void PastePlan::check(std::span<const std::uint8_t> mask) const {
  if (local_.cells() > std::numeric_limits<std::int32_t>::max())
    throw Error("PastePlan: a local grid of " + std::to_string(local_.cells()) + " cells");
  if (masked_ && static_cast<long>(mask.size()) != local_.cells())
    throw Error("PastePlan: a mask of " + std::to_string(mask.size()) + " bytes for " +
                std::to_string(local_.cells()) + " cells");
}

namespace {

// Appends one row's run to a band's cells: global cells g, g + 1, … taking local cells l[0],
// l[stride], …, each pair kept only when its local cell is in the mask (no branch on the mask,
// whose bytes follow the rays and would be mispredicted).
template <typename L, typename Globals, typename Locals>
long appendRun(Globals& global_cells, Locals& local_cells, long size, long g, const L* l,
               long stride, long count, const std::uint8_t* mask) {
  const auto at = static_cast<std::size_t>(size);
  global_cells.resize(at + static_cast<std::size_t>(count));
  local_cells.resize(at + static_cast<std::size_t>(count));
  long* __restrict__ const gs = global_cells.data() + at;
  std::int32_t* __restrict__ const ls = local_cells.data() + at;
  long n = 0;
  for (long c = 0; c < count; ++c) {
    const auto cell = static_cast<std::int32_t>(l[c * stride]);
    gs[n] = g + c;
    ls[n] = cell;
    n += mask == nullptr || mask[cell] != 0 ? 1 : 0;
  }
  return size + n;
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(GRIDFUSE_NO_SIMD_CLONES)
#define GRIDFUSE_PLAN_AVX2 1

namespace avx2 {

#define GRIDFUSE_AVX2_INLINE __attribute__((target("avx2"), always_inline)) inline

// Lanes whose position lies in [x0, x1) × [y0, y1).
GRIDFUSE_AVX2_INLINE __m256d inside(__m256d x, __m256d y, __m256d x0, __m256d x1, __m256d y0,
                                    __m256d y1) {
  return _mm256_and_pd(
      _mm256_and_pd(_mm256_cmp_pd(x, x0, _CMP_GE_OQ), _mm256_cmp_pd(x, x1, _CMP_LT_OQ)),
      _mm256_and_pd(_mm256_cmp_pd(y, y0, _CMP_GE_OQ), _mm256_cmp_pd(y, y1, _CMP_LT_OQ)));
}

// The flat local cell (trunc x) · cols + trunc y of each lane.
GRIDFUSE_AVX2_INLINE __m128i cell(__m256d x, __m256d y, __m128i cols) {
  return _mm_add_epi32(_mm_mullo_epi32(_mm256_cvttpd_epi32(x), cols), _mm256_cvttpd_epi32(y));
}

// The lanes whose row has had counted cells and is past them at column `k`.
GRIDFUSE_AVX2_INLINE int ended(__m256d last, __m256d k) {
  return _mm256_movemask_pd(_mm256_and_pd(_mm256_cmp_pd(last, _mm256_setzero_pd(), _CMP_GE_OQ),
                                          _mm256_cmp_pd(last, k, _CMP_LT_OQ)));
}

#undef GRIDFUSE_AVX2_INLINE

}  // namespace avx2

// How many of a group's `width` columns, from its current positions `x`, `y` (four rows per
// vector), lie before the first column where any of its rows can be in the window
// [x0, x1) × [y0, y1): each row's position moves by `rr.step` per column, so its entry is where
// both coordinates have entered their ranges. Estimated in closed form, two columns early (the
// stepped positions differ from the products by rounding far below a cell); 0 when unsure.
template <int kVectors>
__attribute__((target("avx2"))) int columnsBeforeTheWindow(const detail::RotatedRows& rr,
                                                           const __m256d* x, const __m256d* y,
                                                           int width) {
  alignas(32) double px[4 * kVectors], py[4 * kVectors];
  for (int v = 0; v < kVectors; ++v) {
    _mm256_store_pd(px + 4 * v, x[v]);
    _mm256_store_pd(py + 4 * v, y[v]);
  }
  // The columns [enter, leave) where p + k · s lies in [lo, hi).
  const auto range = [](double p, double s, double lo, double hi) {
    if (s == 0) {
      const bool in = p >= lo && p < hi;
      return std::pair<double, double>(in ? -HUGE_VAL : HUGE_VAL, in ? HUGE_VAL : -HUGE_VAL);
    }
    const double a = (lo - p) / s, b = (hi - p) / s;
    return s > 0 ? std::pair<double, double>(a, b) : std::pair<double, double>(b, a);
  };
  double first = width;
  for (int r = 0; r < 4 * kVectors; ++r) {
    const auto [ex, lx] = range(px[r], rr.step.x(), rr.x0, rr.x1);
    const auto [ey, ly] = range(py[r], rr.step.y(), rr.y0, rr.y1);
    const double enter = std::max(ex, ey), leave = std::min(lx, ly);
    if (leave + 2 < enter - 2) continue;  // this row never reaches the window
    first = std::min(first, enter);
  }
  const double skip = std::floor(first) - 2;
  return skip >= 0 ? static_cast<int>(std::min<double>(skip, width)) : 0;
}

// `forEachPastedRun`'s rotated stepping of `rr` 4 · kVectors rows at a time, on AVX2 vectors of
// four rows each (one, two or four built 64 plans in the same time, bench/paste_bench.cpp),
// appended to a band's cells as `PastePlan::step` does: the same IEEE additions, comparisons and
// truncations in the same order for every row, hence the same cells (no multiply-add is contracted
// into an FMA: AVX2 does not enable one, nor does -ffp-contract=off). The rows' starting positions
// come from the caller (`start`, one per row of the band), computed by the baseline code.
template <int kVectors, typename Globals, typename Locals>
__attribute__((target("avx2"))) long stepRowsAvx2(const detail::RotatedRows& rr,
                                                  const double* start_x, const double* start_y,
                                                  const std::uint8_t* mask, long g_cols,
                                                  Globals& global_cells, Locals& local_cells) {
  constexpr int kGroup = 4 * kVectors;
  const int width = rr.width, rows = rr.row1 - rr.row0 + 1;
  const auto l_cols = static_cast<int>(rr.local->cols());
  std::vector<std::int32_t> cells(static_cast<std::size_t>(kGroup) *
                                  static_cast<std::size_t>(width));  // column-major: [k][r]
  const __m256d sx = _mm256_set1_pd(rr.step.x()), sy = _mm256_set1_pd(rr.step.y());
  const __m256d x0 = _mm256_set1_pd(rr.x0), x1 = _mm256_set1_pd(rr.x1);
  const __m256d y0 = _mm256_set1_pd(rr.y0), y1 = _mm256_set1_pd(rr.y1);
  const __m256d none = _mm256_set1_pd(width), minus_one = _mm256_set1_pd(-1.0);
  const __m256d one = _mm256_set1_pd(1.0);
  const __m128i l_cols4 = _mm_set1_epi32(l_cols);
  long size = 0;
  for (int i0 = 0; i0 < rows; i0 += kGroup) {
    const int in_group = std::min(kGroup, rows - i0);
    alignas(32) double px[kGroup], py[kGroup];
    for (int r = 0; r < kGroup; ++r) {
      const int i = i0 + std::min(r, in_group - 1);
      px[r] = start_x[i];
      py[r] = start_y[i];
    }
    __m256d x[kVectors], y[kVectors], first[kVectors], last[kVectors];
    for (int v = 0; v < kVectors; ++v) {
      x[v] = _mm256_load_pd(px + 4 * v);
      y[v] = _mm256_load_pd(py + 4 * v);
      first[v] = none;
      last[v] = minus_one;
    }
    for (int j = rr.col0; j < rr.window_col0; ++j) {
      for (int v = 0; v < kVectors; ++v) {
        x[v] = _mm256_add_pd(x[v], sx);
        y[v] = _mm256_add_pd(y[v], sy);
      }
    }
    // The columns before the group's first row can reach the window are only stepped: the
    // positions take the same additions, and no cell there can count.
    const int skip = columnsBeforeTheWindow<kVectors>(rr, x, y, width);
    for (int k = 0; k < skip; ++k) {
      for (int v = 0; v < kVectors; ++v) {
        x[v] = _mm256_add_pd(x[v], sx);
        y[v] = _mm256_add_pd(y[v], sy);
      }
    }
    // Each row's first and last counted column (as doubles, exact), blended lane-wise.
    __m256d kv = _mm256_set1_pd(skip);
    const long live = (1L << in_group) - 1;  // the lanes of real rows (the rest repeat the last)
    for (int k = skip; k < width; ++k) {
      auto* const at =
          reinterpret_cast<__m128i*>(cells.data() + static_cast<std::size_t>(k) * kGroup);
      for (int v = 0; v < kVectors; ++v) {
        const __m256d m = avx2::inside(x[v], y[v], x0, x1, y0, y1);
        _mm_storeu_si128(at + v, avx2::cell(x[v], y[v], l_cols4));  // the counted lanes are read
        first[v] = _mm256_min_pd(first[v], _mm256_blendv_pd(none, kv, m));
        last[v] = _mm256_blendv_pd(last[v], kv, m);
        x[v] = _mm256_add_pd(x[v], sx);
        y[v] = _mm256_add_pd(y[v], sy);
      }
      if ((k & 15) == 15) {
        long ended = 0;
        for (int v = 0; v < kVectors; ++v)
          ended |= static_cast<long>(avx2::ended(last[v], kv)) << (4 * v);
        if ((ended & live) == live) break;
      }
      kv = _mm256_add_pd(kv, one);
    }
    alignas(32) double f_at[kGroup], l_at[kGroup];
    for (int v = 0; v < kVectors; ++v) {
      _mm256_store_pd(f_at + 4 * v, first[v]);
      _mm256_store_pd(l_at + 4 * v, last[v]);
    }
    for (int r = 0; r < in_group; ++r) {
      if (l_at[r] < f_at[r]) continue;
      const auto f = static_cast<long>(f_at[r]), l = static_cast<long>(l_at[r]);
      size = appendRun(global_cells, local_cells, size,
                       static_cast<long>(rr.row0 + i0 + r) * g_cols + rr.window_col0 + f,
                       cells.data() + f * kGroup + r, kGroup, l - f + 1, mask);
    }
  }
  return size;
}
#endif

}  // namespace

void PastePlan::step(std::size_t k, std::span<const std::uint8_t> mask) {
  if (window_.empty()) return;
  Band& band = bands_[k];
  const std::uint8_t* const m = mask.empty() ? nullptr : mask.data();
  const RowBand rows{k, bands_.size()};
  long size = 0;
  if (!isBlockPaste(global_, local_, pose_)) {
    const std::optional<detail::RotatedRows> rr =
        detail::rotatedRows(global_, local_, pose_, window_, rows);
    if (!rr || rr->row1 < rr->row0) return;
    // At most every cell of the rows' window columns: one allocation, no regrowth.
    const auto most =
        static_cast<std::size_t>(rr->row1 - rr->row0 + 1) * static_cast<std::size_t>(rr->width);
    band.global_cells.reserve(most);
    band.local_cells.reserve(most);
#ifdef GRIDFUSE_PLAN_AVX2
    if (__builtin_cpu_supports("avx2") != 0) {
      std::vector<double> start_x, start_y;
      for (int i = rr->row0; i <= rr->row1; ++i) {
        const Eigen::Vector2d p = rr->start(i);
        start_x.push_back(p.x());
        start_y.push_back(p.y());
      }
      size = stepRowsAvx2<2>(*rr, start_x.data(), start_y.data(), m, global_.cols(),
                             band.global_cells, band.local_cells);
      band.global_cells.resize(static_cast<std::size_t>(size));
      band.local_cells.resize(static_cast<std::size_t>(size));
      return;
    }
#endif
  }
  forEachPastedRun(
      global_, local_, pose_, window_,
      [&](long g, const long* l, long count) {
        size = appendRun(band.global_cells, band.local_cells, size, g, l, 1, count, m);
      },
      rows);
  band.global_cells.resize(static_cast<std::size_t>(size));
  band.local_cells.resize(static_cast<std::size_t>(size));
}

namespace {

// Steps the correspondence of `window`, or replays `plan` when it covers it; `f` must change
// nothing for unknown local cells (every rule but kOverwrite, which never comes here).
template <typename F>
void forEachObserved(const Grid& global, const Grid& local, const Pose2D& pose,
                     const CellWindow& window, const PastePlan* plan, F&& f) {
  if (plan != nullptr && plan->covers(global.geometry(), local.geometry(), pose, window)) {
    plan->forEach(f);
  } else {
    forEachPastedCell(global.geometry(), local.geometry(), pose, window, f);
  }
}

template <typename F>
void withRule(PasteRule rule, F&& f) {
  switch (rule) {
    case PasteRule::kOverwriteNonzero:
      return f(std::integral_constant<PasteRule, PasteRule::kOverwriteNonzero>{});
    case PasteRule::kMax:
      return f(std::integral_constant<PasteRule, PasteRule::kMax>{});
    case PasteRule::kOverwrite:
      return f(std::integral_constant<PasteRule, PasteRule::kOverwrite>{});
    case PasteRule::kOverwriteObserved:
      return f(std::integral_constant<PasteRule, PasteRule::kOverwriteObserved>{});
  }
}

}  // namespace

void paste(Grid& global, const Grid& local, const Pose2D& pose, PasteRule rule) {
  paste(global, local, pose, rule,
        rule == PasteRule::kOverwrite ? CellWindow::all(local.geometry()) : observedWindow(local),
        nullptr);
}

void paste(Grid& global, const Grid& local, const Pose2D& pose, PasteRule rule,
           const CellWindow& observed, const PastePlan* plan) {
  std::int32_t* const dst = global.data().data();
  const std::int32_t* const src = local.data().data();
  withRule(rule, [&](auto rule_constant) {
    constexpr PasteRule kRule = decltype(rule_constant)::value;
    const auto f = [&](long g, long l) { dst[g] = apply<kRule>(dst[g], src[l]); };
    if constexpr (kRule == PasteRule::kOverwrite) {
      // An unknown local cell overwrites too: every cell of the local grid.
      forEachPastedCell(global.geometry(), local.geometry(), pose,
                        CellWindow::all(local.geometry()), f);
    } else {
      forEachObserved(global, local, pose, observed, plan, f);
    }
  });
}

void pasteWithLayers(Grid& global, std::span<WeightGrid* const> global_layers, const Grid& local,
                     std::span<const WeightGrid* const> local_layers, const Pose2D& pose,
                     PasteRule rule) {
  pasteWithLayers(
      global, global_layers, local, local_layers, pose, rule,
      rule == PasteRule::kOverwrite ? CellWindow::all(local.geometry()) : observedWindow(local),
      nullptr);
}

void pasteWithLayers(Grid& global, std::span<WeightGrid* const> global_layers, const Grid& local,
                     std::span<const WeightGrid* const> local_layers, const Pose2D& pose,
                     PasteRule rule, const CellWindow& observed, const PastePlan* plan) {
  if (global_layers.size() != local_layers.size())
    throw Error("pasteWithLayers: " + std::to_string(local_layers.size()) + " local layers for " +
                std::to_string(global_layers.size()) + " global ones");
  std::int32_t* const dst = global.data().data();
  const std::int32_t* const src = local.data().data();
  std::vector<float*> gl;
  std::vector<const float*> ll;
  for (WeightGrid* g : global_layers) gl.push_back(g->data().data());
  for (const WeightGrid* l : local_layers) ll.push_back(l->data().data());
  const std::size_t n = gl.size();
  withRule(rule, [&](auto rule_constant) {
    constexpr PasteRule kRule = decltype(rule_constant)::value;
    const auto f = [&](long g, long l) {
      const std::int32_t v = src[l];
      dst[g] = apply<kRule>(dst[g], v);
      if (v != kUnknown && dst[g] == v) {
        for (std::size_t k = 0; k < n; ++k) gl[k][g] = ll[k][l];
      }
    };
    if constexpr (kRule == PasteRule::kOverwrite) {
      forEachPastedCell(global.geometry(), local.geometry(), pose,
                        CellWindow::all(local.geometry()), f);
    } else {
      forEachObserved(global, local, pose, observed, plan, f);
    }
  });
}

namespace {

// Whole cells of the old lattice to add on each side: {low rows, low cols, high rows, high cols}
// (doubles, so that a far box cannot overflow).
Eigen::Vector4d growth(const GridGeometry& g, const Eigen::Vector2d& lo,
                       const Eigen::Vector2d& hi) {
  const double c = g.cellCm();
  const Eigen::Vector2d& o = g.origin();
  const Eigen::Vector2d end = o + Eigen::Vector2d(g.sizeXCm(), g.sizeYCm());
  return {std::max(0.0, std::ceil((o.x() - lo.x()) / c)),
          std::max(0.0, std::ceil((o.y() - lo.y()) / c)),
          std::max(0.0, std::ceil((hi.x() - end.x()) / c)),
          std::max(0.0, std::ceil((hi.y() - end.y()) / c))};
}

// `g` with `add` = (rows before, columns before, rows after, columns after) more cells, on the
// same lattice.
GridGeometry grownBy(const GridGeometry& g, const Eigen::Vector4d& add) {
  const double c = g.cellCm();
  const int grow_lo_r = static_cast<int>(add[0]), grow_lo_c = static_cast<int>(add[1]);
  const int grow_hi_r = static_cast<int>(add[2]), grow_hi_c = static_cast<int>(add[3]);
  return {g.rows() + grow_lo_r + grow_hi_r, g.cols() + grow_lo_c + grow_hi_c, c,
          g.origin() - c * Eigen::Vector2d(grow_lo_r, grow_lo_c)};
}

Index partOffset(const GridGeometry& g, const GridGeometry& part) {
  const std::optional<Index> at = cellOffset(g, part);
  if (!at) {
    throw Error("cannot crop a " + std::to_string(g.rows()) + " x " + std::to_string(g.cols()) +
                " grid to a " + std::to_string(part.rows()) + " x " + std::to_string(part.cols()) +
                " part that is not on its cells");
  }
  return *at;
}

template <typename T>
BasicGrid<T> crop(const BasicGrid<T>& grid, const GridGeometry& part) {
  const GridGeometry& g = grid.geometry();
  const Index at = partOffset(g, part);
  typename BasicGrid<T>::Array a = BasicGrid<T>::storage(part);
  const long cols = part.cols(), src_cols = g.cols();
  const T* const src = grid.data().data() + static_cast<long>(at.row) * src_cols + at.col;
  for (long i = 0; i < part.rows(); ++i) {
    std::copy(src + i * src_cols, src + i * src_cols + cols, a.data() + i * cols);
  }
  return BasicGrid<T>(part, std::move(a));
}

template <typename T>
void cropInPlace(BasicGrid<T>& grid, const GridGeometry& part) {
  const Index at = partOffset(grid.geometry(), part);
  typename BasicGrid<T>::Array a = std::move(grid.data());
  // Row by row to the front: a row's place never starts after its cells, nor ends after the
  // next row's cells start, so moving them in order overwrites only cells already moved.
  const long cols = part.cols(), src_cols = a.cols();
  T* const d = a.data();
  for (long i = 0; i < part.rows(); ++i) {
    const T* const src = d + (at.row + i) * src_cols + at.col;
    std::memmove(d + i * cols, src, static_cast<std::size_t>(cols) * sizeof(T));
  }
  // The cells kept are the block's start: seen as one column (same size, nothing moves), the
  // block shrinks in place (a row-major array that keeps its columns is reallocated, not
  // copied), then is seen as the part's rows and columns.
  const long cells = part.rows() * cols;
  a.resize(a.size(), 1);
  a.conservativeResize(cells, 1);
  a.resize(part.rows(), part.cols());
  grid = BasicGrid<T>(part, std::move(a));
}

template <typename T>
BasicGrid<T> grow(const BasicGrid<T>& grid, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                  T fill) {
  const GridGeometry& g = grid.geometry();
  const Eigen::Vector4d add = growth(g, lo, hi);
  if ((add.array() == 0).all()) return grid;
  const Eigen::Vector2d cells = grownCells(g, lo, hi);
  if (!(cells.x() * cells.y() <= double{std::numeric_limits<int>::max()})) {
    throw Error("growing a " + std::to_string(g.rows()) + " x " + std::to_string(g.cols()) +
                " grid to cover a far box would exceed 2^31 cells");
  }
  const int grow_lo_r = static_cast<int>(add[0]), grow_lo_c = static_cast<int>(add[1]);
  const GridGeometry ng = grownBy(g, add);
  // Row by row, the old cells copied and only the new border filled: each cell written once.
  typename BasicGrid<T>::Array a = BasicGrid<T>::storage(ng);
  const long cols = ng.cols(), old_cols = g.cols();
  T* const dst = a.data();
  const T* const src = grid.data().data();
  std::fill(dst, dst + grow_lo_r * cols, fill);
  for (long i = 0; i < g.rows(); ++i) {
    T* const row = dst + (grow_lo_r + i) * cols;
    std::fill(row, row + grow_lo_c, fill);
    std::copy(src + i * old_cols, src + (i + 1) * old_cols, row + grow_lo_c);
    std::fill(row + grow_lo_c + old_cols, row + cols, fill);
  }
  std::fill(dst + (grow_lo_r + g.rows()) * cols, dst + a.size(), fill);
  return BasicGrid<T>(ng, std::move(a));
}

}  // namespace

Eigen::Vector2d grownCells(const GridGeometry& g, const Eigen::Vector2d& lo,
                           const Eigen::Vector2d& hi) {
  if (!lo.allFinite() || !hi.allFinite()) return {HUGE_VAL, HUGE_VAL};
  const Eigen::Vector4d add = growth(g, lo, hi);
  return {g.rows() + add[0] + add[2], g.cols() + add[1] + add[3]};
}

GridGeometry grownGeometry(const GridGeometry& g, const Eigen::Vector2d& lo,
                           const Eigen::Vector2d& hi) {
  return grownBy(g, growth(g, lo, hi));
}

std::optional<Index> cellOffset(const GridGeometry& g, const GridGeometry& part) {
  const double c = g.cellCm();
  if (part.cellCm() != c) return std::nullopt;
  const Eigen::Vector2d d = (part.origin() - g.origin()) / c;
  const Eigen::Vector2d r = d.array().round();
  // A whole number of cells up to rounding in the last bits (origins on one lattice).
  if (!((d - r).cwiseAbs().maxCoeff() <= 1e-6)) return std::nullopt;
  if (!(r.x() >= 0 && r.y() >= 0 && r.x() + part.rows() <= g.rows() &&
        r.y() + part.cols() <= g.cols())) {
    return std::nullopt;
  }
  return Index{static_cast<int>(r.x()), static_cast<int>(r.y())};
}

Grid crop(const Grid& grid, const GridGeometry& part) { return crop<std::int32_t>(grid, part); }

WeightGrid crop(const WeightGrid& grid, const GridGeometry& part) {
  return crop<float>(grid, part);
}

void cropInPlace(Grid& grid, const GridGeometry& part) { cropInPlace<std::int32_t>(grid, part); }

void cropInPlace(WeightGrid& grid, const GridGeometry& part) { cropInPlace<float>(grid, part); }

Grid growToInclude(const Grid& grid, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  return grow(grid, lo, hi, kUnknown);
}

WeightGrid growToInclude(const WeightGrid& grid, const Eigen::Vector2d& lo,
                         const Eigen::Vector2d& hi, float fill) {
  return grow(grid, lo, hi, fill);
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> footprint(const GridGeometry& local,
                                                      const Pose2D& pose) {
  const Eigen::Vector2d& o = local.origin();
  Eigen::Vector2d lo = pose.apply(o), hi = lo;
  for (const Eigen::Vector2d& d :
       {Eigen::Vector2d(local.sizeXCm(), 0), Eigen::Vector2d(0, local.sizeYCm()),
        Eigen::Vector2d(local.sizeXCm(), local.sizeYCm())}) {
    const Eigen::Vector2d p = pose.apply(o + d);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

}  // namespace gridfuse
