#pragma once

#include <Eigen/Core>
#include <span>
#include <string>

#include "gridfuse/grid/grid.hpp"
#include "gridfuse/grid/pose.hpp"

namespace gridfuse::report {

/// What the cells that are not occupied mean in a picture.
enum class Background {
  kEvidence,  ///< an evidence grid: free white, unknown grey (map_server's 205)
  kKnown,     ///< every cell is known (a truth map): 0 and below white
};

/// The part of the world and the scale that every picture of one run shares, so that its maps and
/// the truth map can be laid side by side: a window of whole cells and a whole number of pixels
/// per cell.
struct MapFrame {
  Eigen::Vector2d min_cm{0.0, 0.0};  ///< lower-left corner of the window [cm]
  double cell_cm = 1.0;              ///< [cm/cell]
  int cells_x = 1, cells_y = 1;      ///< window size [cells]
  int px_per_cell = 1;

  /// The window around what was mapped — the occupied cells of `evidence` grids (without the
  /// outermost 0.2 % along each axis when there are 1000 or more: stray hits; the observed cells
  /// when none is occupied), every cell of `known` grids (truth maps) and the `path` — widened by
  /// a margin of 5 % (at least 3 cells) on each side, on the first grid's cell lattice, at the
  /// largest scale (1–8 px per cell) whose longer side stays within `max_px` pixels. A run that
  /// mapped nothing frames the whole first grid.
  /// @pre at least one grid.
  [[nodiscard]] static MapFrame around(std::span<const Grid* const> evidence,
                                       std::span<const Grid* const> known,
                                       std::span<const Pose2D> path = {}, int max_px = 960);
};

/// A picture of one grid in a frame, as a compressed PNG: the cells (occupied counts on a log
/// colour scale from pale yellow to near black, free white, unknown grey), x and y axes in metres
/// (world frame, +y up), a scale bar, a legend of the cell classes with the colour bar, the
/// robot's path when given, and a title.
struct MapPicture {
  std::string title;
  Background background = Background::kEvidence;
  std::span<const Pose2D> path;  ///< drawn when not empty [cm]
};
[[nodiscard]] std::string drawCountMap(const Grid& grid, const MapFrame& frame,
                                       const MapPicture& picture);

/// The same picture of a layer with values in [0, 1] (the conflict mass): 0 white to 1 black,
/// the legend's colour bar named `what`.
[[nodiscard]] std::string drawFractionMap(const WeightGrid& grid, const MapFrame& frame,
                                          const MapPicture& picture, const std::string& what);

}  // namespace gridfuse::report
