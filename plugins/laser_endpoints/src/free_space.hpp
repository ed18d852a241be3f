#pragma once

#include <Eigen/Core>
#include <gridfuse/grid/grid.hpp>
#include <vector>

namespace gridfuse::plugins {

/// Sets to −1 every cell of `grid` that the segment a → b passes through, except the cell that
/// contains b; cells outside the grid are skipped. Points are in the grid's frame [cm].
///
/// Exact traversal: in each strip of cells across the segment's major axis (rows if it runs closer
/// to X, else columns) the segment covers the cells between where it enters and where it leaves
/// the strip, and with |slope| ≤ 1 those are at most two. Crossings advance in 32.32 fixed point,
/// so the loop has no data-dependent branch and no bounds check.
void markFree(Grid& grid, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

/// The same cells as `markFree(grid, origin, end)` for every end, faster for a fan of beams (all
/// segments are set up before any is walked).
void markFreeFan(Grid& grid, const Eigen::Vector2d& origin,
                 const std::vector<Eigen::Vector2d>& ends);

}  // namespace gridfuse::plugins
