#pragma once

#include <string>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"

namespace gridfuse {

/// Binary PGM (P5) in the ROS map_server convention: occupied (value > 0) = 0, empty = 254.
/// Orientation as every picture: X (rows) to the right, +Y (columns) up, so the picture looks like
/// the floor seen from above with the robot driving to the right.
GRIDFUSE_API std::string encodeMapPgm(const Grid& grid);
/// map_server YAML for `image` next to it (resolution in metres, origin in metres).
GRIDFUSE_API std::string mapServerYaml(const Grid& grid, const std::string& image);

}  // namespace gridfuse
