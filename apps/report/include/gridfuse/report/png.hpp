#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gridfuse/grid/grid.hpp"

namespace gridfuse::report {

/// Encodes an 8-bit RGB image (row-major, top row first) as PNG (stored deflate blocks).
[[nodiscard]] std::string encodePng(int width, int height, const std::vector<std::uint8_t>& rgb);

/// What the cells that are not occupied mean in a picture.
enum class Background {
  kEvidence,  ///< an evidence grid: free white, unknown grey (map_server's 205)
  kKnown,     ///< every cell is known (a truth map): 0 and below white
};

/// Colour picture of an evidence grid: occupied counts on a log colour scale up to the grid's
/// maximum, free white, unknown grey; each cell becomes `scale` × `scale` pixels. Orientation as
/// map_server's PGM: X (rows) to the right, +Y (columns) up.
[[nodiscard]] std::string encodeCountPng(const Grid& grid, int scale,
                                         Background background = Background::kEvidence);

/// Grey picture of a fraction layer (the conflict mass): 0 white, 1 black.
[[nodiscard]] std::string encodeFractionPng(const WeightGrid& grid, int scale);

/// A sensible pixel scale so small grids (e.g. 160 × 48) are legible: ≤ 8, ≥ 1.
[[nodiscard]] int defaultPngScale(const Grid& grid);

}  // namespace gridfuse::report
