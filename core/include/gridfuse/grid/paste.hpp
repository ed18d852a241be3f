#pragma once

// The cell correspondence of a paste: which local cell each covered global cell takes. `paste()`
// applies a rule to decision grids through it; accumulating fusion algorithms fold their own
// layers (log-odds, masses) into a global map through exactly the same correspondence.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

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

/// Calls `f(global_cell, local_cell)` (row-major flat indices) for every cell of a `global` grid
/// covered by a robot-frame `local` grid with the robot at `pose`: each covered global cell takes
/// the local cell that contains its centre (no holes, no cell visited twice), after the robot
/// translation is snapped to whole global cells (`snapToCells`). Cells outside the global grid are
/// skipped. With no rotation and equal cells this is a block correspondence.
template <typename F>
void forEachPastedCell(const GridGeometry& global, const GridGeometry& local, const Pose2D& pose,
                       F&& f) {
  const GridGeometry& gg = global;
  const GridGeometry& lg = local;
  const double c = gg.cellCm();
  const Pose2D q = snapToCells(gg, pose);
  const long g_cols = gg.cols(), l_cols = lg.cols();

  if (std::abs(Pose2D::normalizeAngle(pose.yaw)) < 1e-9 && lg.cellCm() == c) {
    // A whole-cell block.
    const Eigen::Vector2d corner = q.apply(lg.origin()) - gg.origin();
    const int r_off = static_cast<int>(std::lround(corner.x() / c));
    const int c_off = static_cast<int>(std::lround(corner.y() / c));
    const int r0 = std::max(0, r_off), r1 = std::min(gg.rows(), r_off + lg.rows());
    const int c0 = std::max(0, c_off), c1 = std::min(gg.cols(), c_off + lg.cols());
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
  const Pose2D inv = q.inverse();
  const double lc = lg.cellCm(), rows = lg.rows(), cols = lg.cols();
  const double ci = std::cos(inv.yaw), si = std::sin(inv.yaw);
  const Eigen::Vector2d step = Eigen::Vector2d(-si, ci) * (c / lc);  // one global column further
  for (int i = r0; i <= r1; ++i) {
    Eigen::Vector2d p = (inv.apply(gg.cellCenter({i, c0})) - lg.origin()) / lc;
    const long g_row = i * g_cols;
    for (int j = c0; j <= c1; ++j, p += step) {
      if (p.x() >= 0 && p.y() >= 0 && p.x() < rows && p.y() < cols) {
        f(g_row + j, static_cast<long>(p.x()) * l_cols + static_cast<long>(p.y()));
      }
    }
  }
}

}  // namespace gridfuse
