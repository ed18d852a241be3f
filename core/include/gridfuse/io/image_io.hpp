#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"

namespace gridfuse {

/// Writes `content` to `path` via a temporary file in the same folder and a rename, so readers
/// never see a half-written file. Creates parent folders. @throws Error on I/O failure.
GRIDFUSE_API void writeFileAtomic(const std::filesystem::path& path, const std::string& content);

/// Encodes an 8-bit RGB image (row-major, top row first) as PNG (stored deflate blocks).
GRIDFUSE_API std::string encodePng(int width, int height, const std::vector<std::uint8_t>& rgb);

/// Map image orientation used by every picture: X (rows) to the right, +Y (columns) up, so the
/// picture looks like the floor seen from above with the robot driving to the right.
/// Binary PGM (P5) in the ROS map_server convention: occupied (value > 0) = 0, empty = 254.
GRIDFUSE_API std::string encodeMapPgm(const Grid& grid);
/// map_server YAML for `image` next to it (resolution in metres, origin in metres).
GRIDFUSE_API std::string mapServerYaml(const Grid& grid, const std::string& image);
/// Colour picture of a count grid: white = 0, counts on a log colour scale up to the grid's
/// maximum; each cell becomes `scale` × `scale` pixels.
GRIDFUSE_API std::string encodeCountPng(const Grid& grid, int scale);
/// A sensible pixel scale so small grids (e.g. 160 × 48) are legible: ≤ 8, ≥ 1.
GRIDFUSE_API int defaultPngScale(const Grid& grid);

}  // namespace gridfuse
