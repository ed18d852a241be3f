#pragma once

// Scoring maps of real logs, which have no ground truth: scans withheld from mapping form a
// reference (hits and pass-throughs per cell), and each map is scored on the cells that
// reference observed often enough (docs/evaluation.md, "Real logs").

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"
#include "gridfuse/measures/map_quality.hpp"
#include "gridfuse/plugin/fusion_algorithm.hpp"
#include "gridfuse/reading/builtin.hpp"

namespace gridfuse {

/// Which scans of a log are withheld from mapping, and how they become the reference.
struct HeldOutProtocol {
  enum class Kind {
    kEvery,  ///< every `every`-th scan (indices every−1, 2·every−1, ...) is held out
    kSplit,  ///< the first `split` of the scans in time order map, the rest are held out
  };
  Kind kind = Kind::kSplit;
  int every = 5;
  double split = 0.8;
  /// A reference cell is scored once its hits + pass-throughs reach this.
  int min_observations = 3;
  /// Scored cells with hits / (hits + pass-throughs) above this are occupied, the others free.
  double occupied_above = 0.5;
  /// [cm] readings beyond this are dropped (0: none). A no-return reading (at the scan's
  /// maximum range) passes through the cells up to the smaller of the two ranges.
  double max_range_cm = 0.0;
};

/// Per scan of a log of `scans` scans: 1 = held out.
[[nodiscard]] GRIDFUSE_API std::vector<std::uint8_t> heldOutScans(std::size_t scans,
                                                                  const HeldOutProtocol& protocol);

/// Hits and pass-throughs per cell of the held-out scans.
struct ReferenceCounts {
  GridGeometry geometry{1, 1, 1.0, {0.0, 0.0}};
  Eigen::Array<std::int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> hits, passes;
};

/// Casts every beam of the held-out scans (`held_out[k]` = 1) into a grid of `cell_cm` cells
/// covering them (origin on a multiple of the cell size): its endpoint's cell gains a hit and
/// every other cell the beam crosses (exact traversal) a pass-through.
[[nodiscard]] GRIDFUSE_API ReferenceCounts countHeldOut(const std::vector<RangeScan>& scans,
                                                        const std::vector<std::uint8_t>& held_out,
                                                        const HeldOutProtocol& protocol,
                                                        double cell_cm);

/// The reference classes: 1 occupied, `kFree` free, `kUnknown` not scored.
[[nodiscard]] GRIDFUSE_API Grid referenceMap(const ReferenceCounts& counts,
                                             const HeldOutProtocol& protocol);

/// P(occupied) of a map on `geometry`'s cells (nearest cell): its probability layer when it has
/// one (a log-odds layer converted), else 1 for occupied, 0 for free, 0.5 for unknown decisions;
/// 0.5 outside the map.
[[nodiscard]] GRIDFUSE_API WeightGrid mapProbability(const Grid& decision,
                                                     const std::vector<Layer>& layers,
                                                     const GridGeometry& geometry);

/// The measures that are means of per-cell values (the block bootstrap resamples them).
inline constexpr std::array<std::string_view, 4> kPerCellMeasures{"cell_accuracy", "brier",
                                                                  "log_loss", "boundary_sharpness"};

/// Per-cell values behind the measures in kPerCellMeasures: for each, the cells it averages over
/// (row, column) and the value there.
struct HeldOutCells {
  struct Values {
    std::vector<int> rows, cols;
    std::vector<double> value;
  };
  std::array<Values, kPerCellMeasures.size()> measures;
};

/// Every measure of a map against a reference (OO, EE, OE, EO over the scored cells, and the
/// held-out measures of MapQuality). `decision` is resampled onto the reference's cells;
/// `probability` is on them already (mapProbability). With `cells`, the per-cell values too.
[[nodiscard]] GRIDFUSE_API MapQuality heldOutQuality(const Grid& decision,
                                                     const WeightGrid& probability,
                                                     const Grid& reference,
                                                     HeldOutCells* cells = nullptr);

/// Area under the ROC curve of `score` for the `positive` cells, ties counted half
/// (Mann–Whitney); NaN when either class is empty.
[[nodiscard]] GRIDFUSE_API double rocAuc(const std::vector<float>& score,
                                         const std::vector<std::uint8_t>& positive);

}  // namespace gridfuse
