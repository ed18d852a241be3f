#pragma once

#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"

namespace gridfuse {

/// Sensor-fusion map-quality measures of a map against a truth map (algorithms.md §8).
struct MapQuality {
  double oo = 0;  ///< occupied found (higher is better)
  double ee = 0;  ///< empty kept empty (higher is better)
  double oe = 0;  ///< empty marked occupied (lower is better)
  double eo = 0;  ///< occupied missed (lower is better)
};

/// algorithms.md §8 over the truth's extent: both maps are binarised (> 0); `map` must have at
/// least the truth's rows and columns and is read from cell (0, 0) (the evaluation window).
/// @throws DataError if the map is smaller than the truth map.
GRIDFUSE_API MapQuality mapQuality(const Grid::Array& map, const Grid::Array& truth);

/// The same measures of a map against a reference map with geometry (e.g. a map_server map such
/// as a building's published floor plan): `map` is resampled onto the reference's cells (nearest
/// cell; outside the map counts as not occupied) and only the reference's known cells (occupied
/// or free, not `kUnknown`) are scored. A map's own free and unknown both count as empty.
GRIDFUSE_API MapQuality mapQualityOverKnown(const Grid& map, const Grid& reference);

}  // namespace gridfuse
