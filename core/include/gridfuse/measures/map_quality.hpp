#pragma once

#include <array>
#include <limits>
#include <string_view>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"

namespace gridfuse {

/// Sensor-fusion map-quality measures of a map against a truth map (algorithms.md §8).
struct MapQuality {
  double oo = 0;  ///< occupied found (higher is better)
  double ee = 0;  ///< empty kept empty (higher is better)
  double oe = 0;  ///< empty marked occupied (lower is better)
  double eo = 0;  ///< occupied missed (lower is better)
  // Against a held-out reference only (NaN otherwise); see heldout.hpp.
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  double cell_accuracy = kNone;  ///< decision equals the reference class (higher is better)
  double brier = kNone;          ///< mean (p − y)² (lower is better)
  double log_loss = kNone;       ///< mean −log p(y), p clipped to [1e−6, 1 − 1e−6] (lower)
  double auc = kNone;            ///< ROC area of p over the scored cells (higher)
  double boundary_sharpness = kNone;  ///< mean |∇p| [1/cell] over reference walls (higher)
  double scored_cells = kNone;        ///< cells the reference scores
};

/// The measures of the lab (OO, EE, OE, EO), in column order.
inline constexpr std::array<std::string_view, 4> kLabMeasures{"OO", "EE", "OE", "EO"};
/// The measures only a held-out reference gives, in column order (scored_cells last: a count,
/// not a quality).
inline constexpr std::array<std::string_view, 6> kHeldOutMeasures{
    "cell_accuracy", "brier", "log_loss", "auc", "boundary_sharpness", "scored_cells"};

/// The field of `q` called `name` (one of kLabMeasures or kHeldOutMeasures), or nullptr.
[[nodiscard]] GRIDFUSE_API const double* measureField(const MapQuality& q, std::string_view name);
[[nodiscard]] GRIDFUSE_API double* measureField(MapQuality& q, std::string_view name);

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
