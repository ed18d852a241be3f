#pragma once

// The ROS map_server / nav2 map format: a greyscale PGM and a YAML file beside it (resolution,
// origin, how pixel values become occupancy). GridFuse writes every decision map as a trinary
// pair and probability layers as `scale` pairs, and reads any pair (for scoring against a
// reference map and for truth maps).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"

namespace gridfuse {

/// How a map_server image's pixels are read (the YAML's `mode`).
enum class MapMode { kTrinary, kScale, kRaw };

/// Pixel values GridFuse writes in trinary maps (those of ROS's map_saver).
inline constexpr int kPgmOccupied = 0;
inline constexpr int kPgmFree = 254;
inline constexpr int kPgmUnknown = 205;

/// Binary PGM (P5) of an evidence grid, trinary: occupied (> 0) 0, free (`kFree`) 254, unknown
/// 205. Orientation as every picture: X (rows) to the right, +Y (columns) up, so the picture
/// looks like the floor seen from above and the image's lower-left pixel is the grid origin.
GRIDFUSE_API std::string encodeMapPgm(const Grid& grid);
/// Binary PGM of a probability layer (map_server `scale`): pixel = round(255 · (1 − p)), so
/// that map_server reads back p (to within 1/255).
GRIDFUSE_API std::string encodeProbabilityPgm(const WeightGrid& probability);
/// A map as the `data` of a ROS `nav_msgs/OccupancyGrid` (width = rows, height = columns): x (our
/// rows) fastest, then y; −1 where `decision` is unknown; elsewhere P(occupied) in percent when a
/// `probability` layer is given, else 100 for occupied and 0 for free.
GRIDFUSE_API std::vector<std::int8_t> occupancyData(const Grid& decision,
                                                    const WeightGrid* probability = nullptr);
/// map_server YAML for `image` next to it: resolution and origin in metres, `negate: 0`,
/// `occupied_thresh: 0.65`, `free_thresh: 0.196` (map_saver's values, which read the trinary
/// pixels back exactly) and `mode`.
GRIDFUSE_API std::string mapServerYaml(const GridGeometry& geometry, const std::string& image,
                                       MapMode mode = MapMode::kTrinary);

/// Reads a map_server pair (the YAML; its `image` is resolved against the YAML's folder; P5 or
/// P2 PGM) as an evidence grid on the geometry it describes: occupied 1, `kFree`, `kUnknown`.
/// With p = (255 − v) / 255 (v / 255 with `negate: 1`): occupied where p > occupied_thresh, free
/// where p < free_thresh, unknown in between (`trinary` and `scale`: a decision grid has no
/// in-between). `raw`: v is the occupancy in percent (0–100), above 100 unknown, and the same
/// thresholds apply to v / 100. `mode` defaults to trinary, `negate` to 0.
/// @throws DataError naming the file and the key or the position that is wrong.
GRIDFUSE_API Grid readMapServer(const std::filesystem::path& yaml);

}  // namespace gridfuse
