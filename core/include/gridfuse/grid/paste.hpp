#pragma once

// The cell correspondence of a paste: which local cell each covered global cell takes. `paste()`
// applies a rule to decision grids through it; accumulating fusion algorithms fold their own
// layers (log-odds, masses) into a global map through exactly the same correspondence.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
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
                       const CellWindow& window, F&& f) {
  if (window.empty()) return;
  const GridGeometry& gg = global;
  const GridGeometry& lg = local;
  const double c = gg.cellCm();
  const Pose2D q = snapToCells(gg, pose);
  const long g_cols = gg.cols(), l_cols = lg.cols();

  if (isBlockPaste(gg, lg, pose)) {
    // A whole-cell block.
    const Eigen::Vector2d corner = q.apply(lg.origin()) - gg.origin();
    const int r_off = static_cast<int>(std::lround(corner.x() / c));
    const int c_off = static_cast<int>(std::lround(corner.y() / c));
    const int r0 = std::max(0, r_off + window.row0), r1 = std::min(gg.rows(), r_off + window.row1);
    const int c0 = std::max(0, c_off + window.col0), c1 = std::min(gg.cols(), c_off + window.col1);
    for (int i = r0; i < r1; ++i) {
      const long g_row = i * g_cols, l_row = static_cast<long>(i - r_off) * l_cols - c_off;
      for (int j = c0; j < c1; ++j) f(g_row + j, l_row + j);
    }
    return;
  }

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
  const Pose2D inv = q.inverse();
  const double ci = std::cos(inv.yaw), si = std::sin(inv.yaw);
  const Eigen::Vector2d step = Eigen::Vector2d(-si, ci) * (c / lc);  // one global column further
  // A global cell takes local cell (trunc x, trunc y) when x ∈ [0, rows) and y ∈ [0, cols), and
  // counts when that cell is in the window; the window's bounds are whole cells within the grid,
  // so both tests are x ∈ [row0, row1) and y ∈ [col0, col1).
  const double x0 = std::max(0, window.row0), x1 = std::min<double>(rows, window.row1);
  const double y0 = std::max(0, window.col0), y1 = std::min<double>(cols, window.col1);
  for (int i = wr0; i <= wr1; ++i) {
    Eigen::Vector2d p = (inv.apply(gg.cellCenter({i, c0})) - lg.origin()) / lc;
    const long g_row = i * g_cols;
    int j = c0;
    for (; j < wc0; ++j) p += step;
    // Each coordinate moves monotonically along the row (a rounded sum of same-signed steps),
    // so the cells that count are consecutive: the row ends where they end.
    bool entered = false;
    for (; j <= wc1; ++j, p += step) {
      if (p.x() >= x0 && p.x() < x1 && p.y() >= y0 && p.y() < y1) {
        entered = true;
        f(g_row + j, static_cast<long>(p.x()) * l_cols + static_cast<long>(p.y()));
      } else if (entered) {
        break;
      }
    }
  }
}

/// One paste correspondence, stepped once and kept: `forEach(f)` makes the calls of
/// `forEachPastedCell(global, local, pose, window, f)`, in the same order, from a list of runs
/// (a run is a stretch of consecutive global cells of one row and the local cells they take) —
/// with a mask (one byte per local cell), only the calls whose local cell's byte is nonzero.
/// The host builds one per rotated cycle, after the global maps have grown, for the window of
/// cells its sensors observed and masked to the cells some sensor observed, and pastes every map
/// through it; accumulating algorithms get it in `FusionInput::paste`. Replaying the list costs
/// a fraction of stepping a rotated paste, which a cycle would otherwise do once per map, and
/// visits only the observed cells (a laser's rays cover a fraction of their bounding box).
class GRIDFUSE_API PastePlan {
 public:
  /// @param mask empty, or one byte per cell of `local` (only those in `window` are read).
  PastePlan(const GridGeometry& global, const GridGeometry& local, const Pose2D& pose,
            const CellWindow& window, std::span<const std::uint8_t> mask = {});

  /// The local window the plan was built for.
  [[nodiscard]] const CellWindow& window() const { return window_; }
  /// Whether only the cells of a mask are in the plan.
  [[nodiscard]] bool masked() const { return masked_; }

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
    for (const Run& r : runs_) {
      const std::int32_t* const l = cells_.data() + r.offset;
      for (long k = 0; k < r.count; ++k) f(r.global + k, static_cast<long>(l[k]));
    }
  }

  /// Cells in the correspondence.
  [[nodiscard]] long size() const { return static_cast<long>(cells_.size()); }

 private:
  struct Run {
    long global = 0;  ///< flat index of the run's first global cell
    long offset = 0;  ///< where its local cells start in `cells_`
    long count = 0;
  };
  GridGeometry global_, local_;
  Pose2D pose_;
  CellWindow window_;
  bool masked_ = false;
  std::vector<Run> runs_;
  std::vector<std::int32_t> cells_;  ///< local cells, flat (a local grid has < 2^31 cells)
};

}  // namespace gridfuse
