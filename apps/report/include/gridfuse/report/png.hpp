#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gridfuse/grid/grid.hpp"

namespace gridfuse::report {

/// Encodes an 8-bit RGB image (row-major, top row first) as PNG (stored deflate blocks).
[[nodiscard]] std::string encodePng(int width, int height, const std::vector<std::uint8_t>& rgb);

/// Colour picture of a count grid: white = 0, counts on a log colour scale up to the grid's
/// maximum; each cell becomes `scale` × `scale` pixels. Orientation as map_server's PGM: X (rows)
/// to the right, +Y (columns) up.
[[nodiscard]] std::string encodeCountPng(const Grid& grid, int scale);

/// A sensible pixel scale so small grids (e.g. 160 × 48) are legible: ≤ 8, ≥ 1.
[[nodiscard]] int defaultPngScale(const Grid& grid);

}  // namespace gridfuse::report
