#pragma once

// The cell correspondence of a paste: which local cell each covered global cell takes. `paste()`
// applies a rule to decision grids through it; accumulating fusion algorithms fold their own
// layers (log-odds, masses) into a global map through exactly the same correspondence.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <tuple>
#include <utility>
#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/geometry.hpp"
#include "gridfuse/grid/pose.hpp"

namespace gridfuse {

/// `pose` with its translation rounded to the nearest whole cell of `global` (halves away from
/// zero). The thesis floors, which lets a −0.01 cm odometry error move a whole map by one cell.
[[nodiscard]] inline Pose2D snapToCells(const GridGeometry& global, const Pose2D& pose) {
  const double c = global.cellCm();
  Pose2D q = pose;
  q.x = global.origin().x() + c * std::round((pose.x - global.origin().x()) / c);
  q.y = global.origin().y() + c * std::round((pose.y - global.origin().y()) / c);
  return q;
}

/// A rectangle of local-grid cells, rows [row0, row1) × columns [col0, col1).
struct CellWindow {
  int row0 = 0, row1 = 0, col0 = 0, col1 = 0;
  [[nodiscard]] bool empty() const { return row1 <= row0 || col1 <= col0; }
  /// Every cell of `g`.
  [[nodiscard]] static CellWindow all(const GridGeometry& g) { return {0, g.rows(), 0, g.cols()}; }
  /// The part of this window inside `g` (its bounds clamped to the grid; empty stays empty).
  [[nodiscard]] CellWindow within(const GridGeometry& g) const {
    const int r0 = std::clamp(row0, 0, g.rows()), c0 = std::clamp(col0, 0, g.cols());
    return {r0, std::clamp(row1, r0, g.rows()), c0, std::clamp(col1, c0, g.cols())};
  }
  /// Whether every cell of `o` lies in this window (an empty `o` always does).
  [[nodiscard]] bool holds(const CellWindow& o) const {
    return o.empty() || (row0 <= o.row0 && o.row1 <= row1 && col0 <= o.col0 && o.col1 <= col1);
  }
  friend bool operator==(const CellWindow&, const CellWindow&) = default;
  /// The smallest window holding both.
  [[nodiscard]] CellWindow united(const CellWindow& o) const {
    if (o.empty()) return *this;
    if (empty()) return o;
    return {std::min(row0, o.row0), std::max(row1, o.row1), std::min(col0, o.col0),
            std::max(col1, o.col1)};
  }
};

/// Whether the paste of `local` into `global` at `pose` is a whole-cell block (no rotation, equal
/// cells): `forEachPastedCell` then walks rows of consecutive cells.
[[nodiscard]] inline bool isBlockPaste(const GridGeometry& global, const GridGeometry& local,
                                       const Pose2D& pose) {
  return std::abs(Pose2D::normalizeAngle(pose.yaw)) < 1e-9 && local.cellCm() == global.cellCm();
}

/// Calls `f(global_cell, local_cell)` (row-major flat indices) for every cell of a `global` grid
/// covered by a robot-frame `local` grid with the robot at `pose`: each covered global cell takes
/// the local cell that contains its centre (no holes, no cell visited twice), after the robot
/// translation is snapped to whole global cells (`snapToCells`). Cells outside the global grid are
/// skipped. With no rotation and equal cells this is a block correspondence.
template <typename F>
void forEachPastedCell(const GridGeometry& global, const GridGeometry& local, const Pose2D& pose,
                       F&& f) {
  forEachPastedCell(global, local, pose, CellWindow::all(local), std::forward<F>(f));
}

/// The same correspondence restricted to the local cells in `window`: exactly the calls of the
/// whole paste whose local cell lies in the window, in the same order and with the same cell
/// assignments (the per-row stepping is the whole paste's). A paste whose rule leaves a global
/// cell unchanged for an unknown local cell can skip everything outside the window of observed
/// cells (`observedWindow`).
template <typename F>
void forEachPastedCell(const GridGeometry& global, const GridGeometry& local, const Pose2D& pose,
                       const CellWindow& window, F&& f);

/// Part `index` of `count` of a paste's global rows: the rows it can cover, cut into `count`
/// consecutive bands of (nearly) equal height. Each global row's cells are found independently of
/// the others, so the bands' calls, in band order, are the whole paste's.
struct RowBand {
  std::size_t index = 0, count = 1;
  /// This band of the rows [first, last).
  [[nodiscard]] std::pair<int, int> of(int first, int last) const {
    const long n = std::max(0, last - first);
    const auto at = [&](std::size_t k) {
      return first + static_cast<int>(n * static_cast<long>(k) / static_cast<long>(count));
    };
    return {at(index), at(index + 1)};
  }
};

/// The correspondence of a block paste (`isBlockPaste`) of `window` a row at a time:
/// `row(first_global_cell, first_local_cell, count)` for each global row it covers, the cells on
/// both sides consecutive; the calls of `forEachPastedCell` in the same order. With a `band`, only
/// that band of the rows.
template <typename Row>
void forEachBlockRow(const GridGeometry& global, const GridGeometry& local, const Pose2D& pose,
                     const CellWindow& window, Row&& row, RowBand band = {}) {
  if (window.empty()) return;
  const double c = global.cellCm();
  const Eigen::Vector2d corner = snapToCells(global, pose).apply(local.origin()) - global.origin();
  const int r_off = static_cast<int>(std::lround(corner.x() / c));
  const int c_off = static_cast<int>(std::lround(corner.y() / c));
  const auto [r0, r1] =
      band.of(std::max(0, r_off + window.row0), std::min(global.rows(), r_off + window.row1));
  const int c0 = std::max(0, c_off + window.col0);
  const int c1 = std::min(global.cols(), c_off + window.col1);
  if (c1 <= c0) return;
  const long g_cols = global.cols(), l_cols = local.cols();
  for (int i = r0; i < r1; ++i) {
    row(i * g_cols + c0, static_cast<long>(i - r_off) * l_cols + (c0 - c_off),
        static_cast<long>(c1 - c0));
  }
}

namespace detail {

/// How a rotated paste steps its rows (`forEachPastedRun`'s general case; `PastePlan` steps the
/// same rows with vector instructions where the CPU has them): global rows [row0, row1], each
/// row's local position started at column `col0` by `start(i)` and moved by `step` per column,
/// and counted in columns [window_col0, window_col0 + width) when it lies in [x0, x1) × [y0, y1).
struct RotatedRows {
  const GridGeometry* global = nullptr;
  const GridGeometry* local = nullptr;
  Pose2D inv;  ///< the snapped pose, inverted
  int row0 = 0, row1 = -1, col0 = 0, window_col0 = 0, width = 0;
  Eigen::Vector2d step;  ///< one global column further, in local cells
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  /// Row `i`'s local position (in local cells) at the centre of its cell in column `col0`.
  [[nodiscard]] Eigen::Vector2d start(int i) const {
    return (inv.apply(global->cellCenter({i, col0})) - local->origin()) / local->cellCm();
  }
};

/// The rows of `band` of the rotated paste of `window` of `local` into `global` at `pose`; none
/// when no global column can take a cell.
inline std::optional<RotatedRows> rotatedRows(const GridGeometry& gg, const GridGeometry& lg,
                                              const Pose2D& pose, const CellWindow& window,
                                              RowBand band) {
  const Pose2D q = snapToCells(gg, pose);
  const double c = gg.cellCm();
  // General SE(2): the bounding box of the transformed local extent, then every global cell
  // centre in it is mapped back into the local frame. The inverse transform is affine, so the
  // local position is stepped along a row in local cell units: no trigonometry or division per
  // cell.
  const Eigen::Vector2d& o = lg.origin();
  const Eigen::Vector2d corners[4] = {q.apply(o), q.apply(o + Eigen::Vector2d(lg.sizeXCm(), 0)),
                                      q.apply(o + Eigen::Vector2d(0, lg.sizeYCm())),
                                      q.apply(o + Eigen::Vector2d(lg.sizeXCm(), lg.sizeYCm()))};
  Eigen::Vector2d lo = corners[0], hi = corners[0];
  for (const auto& p : corners) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Index a = gg.unboundedIndexOf(lo), b = gg.unboundedIndexOf(hi);
  const int r0 = std::max(0, a.row), r1 = std::min(gg.rows() - 1, b.row);
  const int c0 = std::max(0, a.col), c1 = std::min(gg.cols() - 1, b.col);
  // The window's own box (one cell wider on each side: a global cell centre near its edge may
  // map into it) bounds the rows visited and where each row's work starts and stops; the local
  // position is still stepped from the whole box's first column, so every cell is assigned
  // exactly as by the whole paste.
  const double lc = lg.cellCm(), rows = lg.rows(), cols = lg.cols();
  int wr0 = r0, wr1 = r1, wc0 = c0, wc1 = c1;
  if (window.row0 > 0 || window.col0 > 0 || window.row1 < lg.rows() || window.col1 < lg.cols()) {
    const Eigen::Vector2d w0 = o + Eigen::Vector2d(window.row0, window.col0) * lc;
    const Eigen::Vector2d w1 = o + Eigen::Vector2d(window.row1, window.col1) * lc;
    const Eigen::Vector2d wc[4] = {q.apply(w0), q.apply({w1.x(), w0.y()}),
                                   q.apply({w0.x(), w1.y()}), q.apply(w1)};
    Eigen::Vector2d wlo = wc[0], whi = wc[0];
    for (const auto& p : wc) {
      wlo = wlo.cwiseMin(p);
      whi = whi.cwiseMax(p);
    }
    const Index wa = gg.unboundedIndexOf(wlo), wb = gg.unboundedIndexOf(whi);
    wr0 = std::max(r0, wa.row - 1), wr1 = std::min(r1, wb.row + 1);
    wc0 = std::max(c0, wa.col - 1), wc1 = std::min(c1, wb.col + 1);
  }
  std::tie(wr0, wr1) = band.of(wr0, wr1 + 1);
  --wr1;  // the band's last row
  const Pose2D inv = q.inverse();
  const double ci = std::cos(inv.yaw), si = std::sin(inv.yaw);
  const Eigen::Vector2d step = Eigen::Vector2d(-si, ci) * (c / lc);  // one global column further
  // A global cell takes local cell (trunc x, trunc y) when x ∈ [0, rows) and y ∈ [0, cols), and
  // counts when that cell is in the window; the window's bounds are whole cells within the grid,
  // so both tests are x ∈ [row0, row1) and y ∈ [col0, col1).
  const double x0 = std::max(0, window.row0), x1 = std::min<double>(rows, window.row1);
  const double y0 = std::max(0, window.col0), y1 = std::min<double>(cols, window.col1);
  if (wc1 - wc0 + 1 <= 0) return std::nullopt;
  return RotatedRows{&gg, &lg, inv, wr0, wr1, c0, wc0, wc1 - wc0 + 1, step, x0, x1, y0, y1};
}

}  // namespace detail

/// The correspondence of `forEachPastedCell(global, local, pose, window, ·)` a run at a time:
/// `run(first_global_cell, local_cells, count)` for each stretch of consecutive global cells of
/// a row, the local cells they take in `local_cells[0, count)`; same cells, same order. With a
/// `band`, only the runs of that band of global rows.
template <typename Run>
void forEachPastedRun(const GridGeometry& global, const GridGeometry& local, const Pose2D& pose,
                      const CellWindow& window, Run&& run, RowBand band = {}) {
  if (window.empty()) return;
  const GridGeometry& gg = global;
  const GridGeometry& lg = local;
  const long g_cols = gg.cols(), l_cols = lg.cols();

  if (isBlockPaste(gg, lg, pose)) {
    // A whole-cell block: one run per row.
    std::vector<long> cells;
    forEachBlockRow(
        gg, lg, pose, window,
        [&](long g, long l, long count) {
          cells.resize(static_cast<std::size_t>(count));
          for (long k = 0; k < count; ++k) cells[static_cast<std::size_t>(k)] = l + k;
          run(g, cells.data(), count);
        },
        band);
    return;
  }

  const std::optional<detail::RotatedRows> rr = detail::rotatedRows(gg, lg, pose, window, band);
  if (!rr) return;
  const int wr0 = rr->row0, wr1 = rr->row1, c0 = rr->col0, wc0 = rr->window_col0;
  const int width = rr->width;
  const Eigen::Vector2d step = rr->step;
  const double x0 = rr->x0, x1 = rr->x1, y0 = rr->y0, y1 = rr->y1;
  // Rows are stepped in groups, side by side: a row's position is a chain of additions, and
  // the group's chains overlap. Each row's cells are collected, then handed on row by row.
  // Each coordinate moves monotonically along a row (a rounded sum of same-signed steps), so a
  // row's cells that count are consecutive: the group stops once every row has left them.
  constexpr int kGroup = 4;
  std::vector<long> cells(static_cast<std::size_t>(kGroup) * static_cast<std::size_t>(width));
  for (int i0 = wr0; i0 <= wr1; i0 += kGroup) {
    const int rows_in_group = std::min(kGroup, wr1 - i0 + 1);
    double px[kGroup], py[kGroup];
    for (int r = 0; r < kGroup; ++r) {
      const int i = i0 + std::min(r, rows_in_group - 1);
      const Eigen::Vector2d p0 = rr->start(i);
      px[r] = p0.x();
      py[r] = p0.y();
    }
    for (int j = c0; j < wc0; ++j) {
      for (int r = 0; r < kGroup; ++r) {
        px[r] += step.x();
        py[r] += step.y();
      }
    }
    int first[kGroup], last[kGroup];  // each row's cells that count, as offsets from wc0
    for (int r = 0; r < kGroup; ++r) first[r] = width, last[r] = -1;
    for (int k = 0; k < width; ++k) {
      for (int r = 0; r < kGroup; ++r) {
        if (px[r] >= x0 && px[r] < x1 && py[r] >= y0 && py[r] < y1) {
          cells[static_cast<std::size_t>(r) * static_cast<std::size_t>(width) +
                static_cast<std::size_t>(k)] =
              static_cast<long>(px[r]) * l_cols + static_cast<long>(py[r]);
          first[r] = std::min(first[r], k);
          last[r] = k;
        }
        px[r] += step.x();
        py[r] += step.y();
      }
      if ((k & 15) == 15) {
        bool ended = true;
        for (int r = 0; r < rows_in_group; ++r) ended = ended && last[r] >= 0 && last[r] < k;
        if (ended) break;
      }
    }
    for (int r = 0; r < rows_in_group; ++r) {
      if (last[r] < first[r]) continue;
      const long* const row = cells.data() + static_cast<std::size_t>(r) * width;
      run(static_cast<long>(i0 + r) * g_cols + wc0 + first[r], row + first[r],
          static_cast<long>(last[r]) - first[r] + 1);
    }
  }
}

template <typename F>
void forEachPastedCell(const GridGeometry& global, const GridGeometry& local, const Pose2D& pose,
                       const CellWindow& window, F&& f) {
  if (window.empty()) return;
  if (isBlockPaste(global, local, pose)) {
    forEachBlockRow(global, local, pose, window, [&](long g, long l, long count) {
      for (long k = 0; k < count; ++k) f(g + k, l + k);
    });
    return;
  }
  forEachPastedRun(global, local, pose, window, [&](long g, const long* l, long n) {
    for (long k = 0; k < n; ++k) f(g + k, l[k]);
  });
}

/// One paste correspondence, stepped once and kept: `forEach(f)` makes the calls of
/// `forEachPastedCell(global, local, pose, window, f)`, in the same order, from a list of cell
/// pairs — with a mask (one byte per local cell), only the calls whose local cell's byte is
/// nonzero. The host builds one per rotated cycle, after the global maps have grown, for the window
/// of cells its sensors observed and masked to the cells some sensor observed, and pastes every map
/// through it; accumulating algorithms get it in `FusionInput::paste`. Replaying the list costs
/// a fraction of stepping a rotated paste, which a cycle would otherwise do once per map, and
/// visits only the observed cells (a laser's rays cover a fraction of their bounding box).
class GRIDFUSE_API PastePlan {
 public:
  /// @param mask empty, or one byte per cell of `local` (only those in `window` are read).
  PastePlan(const GridGeometry& global, const GridGeometry& local, const Pose2D& pose,
            const CellWindow& window, std::span<const std::uint8_t> mask = {})
      : PastePlan(global, local, pose, window, mask, 1, [](std::size_t n, const auto& build) {
          for (std::size_t k = 0; k < n; ++k) build(k);
        }) {}

  /// The same plan, stepped in `bands` bands of global rows (`RowBand`): `run(n, build)` must
  /// call `build(0)` … `build(n − 1)` once each and may run them side by side (`TaskPool::run`).
  template <typename Run>
  PastePlan(const GridGeometry& global, const GridGeometry& local, const Pose2D& pose,
            const CellWindow& window, std::span<const std::uint8_t> mask, std::size_t bands,
            Run&& run)
      : global_(global), local_(local), pose_(pose), window_(window), masked_(!mask.empty()) {
    check(mask);
    bands_.resize(std::max<std::size_t>(1, bands));
    run(bands_.size(), [this, mask](std::size_t k) { step(k, mask); });
    for (const Band& b : bands_) size_ += static_cast<long>(b.global_cells.size());
  }

  /// The local window the plan was built for.
  [[nodiscard]] const CellWindow& window() const { return window_; }

  /// Whether the plan is of the paste of `local` into `global` at `pose` and its window holds
  /// `window`. A caller whose `f` changes nothing for local cells outside `window` (nor, for a
  /// masked plan, for cells the mask leaves out) may then use `forEach` for
  /// `forEachPastedCell(global, local, pose, window, f)`.
  [[nodiscard]] bool covers(const GridGeometry& global, const GridGeometry& local,
                            const Pose2D& pose, const CellWindow& window) const {
    return global == global_ && local == local_ && pose.x == pose_.x && pose.y == pose_.y &&
           pose.yaw == pose_.yaw && window_.holds(window);
  }

  /// Whether the plan is exactly `forEachPastedCell(global, local, pose, window, ·)`.
  [[nodiscard]] bool is(const GridGeometry& global, const GridGeometry& local, const Pose2D& pose,
                        const CellWindow& window) const {
    return !masked_ && covers(global, local, pose, window) && window == window_;
  }

  /// Calls `f(global_cell, local_cell)` for every cell of the correspondence, in order.
  template <typename F>
  void forEach(F&& f) const {
    for (const Band& b : bands_) {
      const long* const g = b.global_cells.data();
      const std::int32_t* const l = b.local_cells.data();
      const long n = static_cast<long>(b.global_cells.size());
      for (long k = 0; k < n; ++k) f(g[k], static_cast<long>(l[k]));
    }
  }

  /// Cells in the correspondence.
  [[nodiscard]] long size() const { return size_; }

 private:
  /// A vector whose `resize` leaves new cells uninitialised: a band's cells are written right
  /// after they are added, and zeroing them first cost a pass of its own.
  template <typename T>
  struct Uninitialised : std::allocator<T> {
    template <typename U>
    struct rebind {
      using other = Uninitialised<U>;
    };
    template <typename U>
    void construct(U* p) noexcept {
      ::new (static_cast<void*>(p)) U;
    }
    template <typename U, typename... Args>
    void construct(U* p, Args&&... args) {
      ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
  };
  struct Band {
    std::vector<long, Uninitialised<long>> global_cells;  ///< flat global cells, ascending
    /// The local cell each takes (< 2^31 cells).
    std::vector<std::int32_t, Uninitialised<std::int32_t>> local_cells;
  };
  void check(std::span<const std::uint8_t> mask) const;
  /// Steps band `k` of `bands_` into it.
  void step(std::size_t k, std::span<const std::uint8_t> mask);

  GridGeometry global_, local_;
  Pose2D pose_;
  CellWindow window_;
  bool masked_ = false;
  long size_ = 0;
  std::vector<Band> bands_;  ///< in order of their global rows
};

}  // namespace gridfuse
