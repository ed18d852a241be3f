#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <utility>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"
#include "gridfuse/grid/paste.hpp"
#include "gridfuse/grid/pose.hpp"

namespace gridfuse {

/// How a local grid updates the cells of a global grid it is pasted into. On the count view
/// (max(cell, 0)) the first three are the thesis's rules on binary counts (free evidence only
/// fills what the count view leaves empty); `kOverwriteObserved` lets free evidence clear marks.
enum class PasteRule {
  kOverwriteNonzero,   ///< thesis: occupied local cells overwrite; free fills unknown cells
  kMax,                ///< the larger count; where neither is occupied, free over unknown
  kOverwrite,          ///< every covered cell takes the local value, unknown included
  kOverwriteObserved,  ///< occupied and free local cells overwrite; unknown leaves the cell
};

/// Parses `overwrite_nonzero`, `max`, `overwrite` or `overwrite_observed`; `std::nullopt`
/// otherwise.
GRIDFUSE_API std::optional<PasteRule> parsePasteRule(std::string_view text);
GRIDFUSE_API std::string_view toString(PasteRule rule);

/// Occupied cells (> 0) become 1, free and unknown 0.
GRIDFUSE_API Grid binarize(const Grid& grid);

/// Resamples `src` onto `dst`: each destination cell takes the value of the source cell that
/// contains its centre (0 outside the source). Going from 10 cm to 5 cm cells over the same
/// extent turns every source cell into a 2 × 2 block (algorithms.md §4.1).
GRIDFUSE_API Grid resample(const Grid& src, const GridGeometry& dst);

/// Re-expresses a robot-frame grid made at pose `from` in the robot frame at pose `to`
/// (algorithms.md §2.3 staleness shift). The translation is first truncated toward zero to whole
/// cells, so for straight forward motion this is exactly "new row = old row − trunc(ΔX / cell)";
/// any rotation is then applied with nearest-cell (containing-cell) resampling. Uncovered cells are
/// unknown (0).
GRIDFUSE_API Grid rigidShift(const Grid& grid, const Pose2D& from, const Pose2D& to);

/// Whether `rigidShift(grid, from, to)` is `grid` itself, for any grid of cell size `cell_cm`:
/// no rotation and less than a cell of translation either way.
[[nodiscard]] GRIDFUSE_API bool shiftMovesNothing(double cell_cm, const Pose2D& from,
                                                  const Pose2D& to);

/// Moves the content of `grid` by whole cells: `d_rows` along X, `d_cols` along Y (positive =
/// forward / to the left). Vacated cells become unknown (0); content leaving the grid is dropped.
GRIDFUSE_API Grid translateCells(const Grid& grid, int d_rows, int d_cols);

/// The smallest window of `local`'s cells holding every cell that is not `kUnknown` (empty if
/// all are): where a paste can change anything under every rule but `kOverwrite`.
[[nodiscard]] GRIDFUSE_API CellWindow observedWindow(const Grid& local);
/// The same window when every cell of `local` that is not `kUnknown` lies in `within`'s box: only
/// the cells of the box (clamped to the grid) are read.
[[nodiscard]] GRIDFUSE_API CellWindow observedWindow(const Grid& local, const CellWindow& within);

/// Pastes a robot-frame `local` grid into `global` with the robot at `pose` (global frame).
///
/// The robot translation is rounded to the nearest whole global cell, so for yaw = 0 local cell
/// (i, j) lands exactly on global cell (i + round(x_r / c), j + offset); the thesis floors, which
/// lets a −0.01 cm odometry error move a whole map by one cell. For a rotated pose each global
/// cell in the footprint pulls the local cell containing its centre (no holes, no double writes;
/// `forEachPastedCell` in grid/paste.hpp is that correspondence). Cells outside the global grid
/// are dropped.
GRIDFUSE_API void paste(Grid& global, const Grid& local, const Pose2D& pose, PasteRule rule);

/// Where `paste` already knows `observedWindow(local)` and may replay a `PastePlan`: the same
/// result as `paste(global, local, pose, rule)`. The plan is used when it covers this paste (see
/// `PastePlan::covers`); otherwise, or when `plan` is null, the window is stepped as usual.
/// @pre a masked plan's mask holds every cell that `local` observes.
GRIDFUSE_API void paste(Grid& global, const Grid& local, const Pose2D& pose, PasteRule rule,
                        const CellWindow& observed, const PastePlan* plan);

/// `paste()` that also carries real-valued layers (probability, conflict): wherever a pasted
/// decision cell takes the value of an observed (not unknown) local cell, global layer k takes
/// local layer k's value there, so a layer always describes the decision it sits under. The spans
/// have the same length; every layer has the geometry of its decision grid.
GRIDFUSE_API void pasteWithLayers(Grid& global, std::span<WeightGrid* const> global_layers,
                                  const Grid& local,
                                  std::span<const WeightGrid* const> local_layers,
                                  const Pose2D& pose, PasteRule rule);
/// The same with a known observed window and an optional plan (as for `paste`).
GRIDFUSE_API void pasteWithLayers(Grid& global, std::span<WeightGrid* const> global_layers,
                                  const Grid& local,
                                  std::span<const WeightGrid* const> local_layers,
                                  const Pose2D& pose, PasteRule rule, const CellWindow& observed,
                                  const PastePlan* plan);

/// Rows and columns (as doubles: a far or non-finite box cannot overflow) that `growToInclude`
/// gives a grid of geometry `g` for the box [lo, hi]; infinite when the box is not finite.
[[nodiscard]] GRIDFUSE_API Eigen::Vector2d grownCells(const GridGeometry& g,
                                                      const Eigen::Vector2d& lo,
                                                      const Eigen::Vector2d& hi);

/// The geometry of `growToInclude(grid, lo, hi)` for a grid of geometry `g`.
[[nodiscard]] GRIDFUSE_API GridGeometry grownGeometry(const GridGeometry& g,
                                                      const Eigen::Vector2d& lo,
                                                      const Eigen::Vector2d& hi);

/// Where `part` lies in `g`: the cell of `g` at `part`'s first cell, when both have the same cell
/// size, `part`'s origin is a whole number of `g`'s cells from `g`'s and every cell of `part` is
/// one of `g`'s; `std::nullopt` otherwise.
[[nodiscard]] GRIDFUSE_API std::optional<Index> cellOffset(const GridGeometry& g,
                                                           const GridGeometry& part);

/// The cells of `grid` that `part` covers, with `part` as geometry. @throws Error unless
/// `cellOffset(grid.geometry(), part)` places it.
[[nodiscard]] GRIDFUSE_API Grid crop(const Grid& grid, const GridGeometry& part);
[[nodiscard]] GRIDFUSE_API WeightGrid crop(const WeightGrid& grid, const GridGeometry& part);
/// `grid = crop(grid, part)` without a second buffer: the cells kept are moved to the front of
/// the grid's storage, which then shrinks in place. @throws Error as crop (`grid` unchanged).
GRIDFUSE_API void cropInPlace(Grid& grid, const GridGeometry& part);
GRIDFUSE_API void cropInPlace(WeightGrid& grid, const GridGeometry& part);

/// A copy of `grid` enlarged (never shrunk) so that it covers the box [lo, hi] [cm]; the new
/// origin stays on the old cell lattice, existing cells keep their values and new cells are
/// unknown.
GRIDFUSE_API Grid growToInclude(const Grid& grid, const Eigen::Vector2d& lo,
                                const Eigen::Vector2d& hi);
/// The same for a real-valued layer; new cells take `fill` (the layer's "no evidence" value).
GRIDFUSE_API WeightGrid growToInclude(const WeightGrid& grid, const Eigen::Vector2d& lo,
                                      const Eigen::Vector2d& hi, float fill);

/// Axis-aligned box [cm] covered by a robot-frame grid placed at `pose`.
GRIDFUSE_API std::pair<Eigen::Vector2d, Eigen::Vector2d> footprint(const GridGeometry& local,
                                                                   const Pose2D& pose);

}  // namespace gridfuse
