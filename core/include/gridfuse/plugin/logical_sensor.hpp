#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/plugin/context.hpp"
#include "gridfuse/plugin/params.hpp"
#include "gridfuse/reading/builtin.hpp"

namespace gridfuse {

/// A mapping algorithm: turns one physical sensor's readings into local grid maps.
class GRIDFUSE_API LogicalSensor {
 public:
  LogicalSensor() = default;
  virtual ~LogicalSensor();

  /// Stores the context, then calls `onConfigure()`; a ParamError from it is reported at the
  /// parameter it blames.
  void configure(const PluginContext& context, const Params& params) {
    context_ = context;
    params.locateErrors([&] { onConfigure(params); });
  }
  [[nodiscard]] const PluginContext& context() const { return context_; }

  /// The reading type this sensor reads (checked against the wiring before the first cycle).
  [[nodiscard]] virtual ReadingType inputType() const = 0;
  /// Maps one reading (of `inputType()`) to a local grid over `context().local_grid`, expressed
  /// in the robot frame of the returned pose; `std::nullopt` if this reading yields no new map.
  /// The grid is an evidence grid (grid/grid.hpp): counts > 0 where the sensor saw an obstacle,
  /// `kFree` where it saw empty space, `kUnknown` everywhere it could not see.
  [[nodiscard]] virtual std::optional<LocalGrid> update(const Reading& reading) = 0;
  /// Named counters for the manifest, e.g. readings skipped as invalid (optional).
  [[nodiscard]] virtual std::vector<std::pair<std::string, std::uint64_t>> counters() const {
    return {};
  }

  /// Storage for the next `emptyGrid()`: one of this sensor's earlier grids that nothing reads any
  /// more, every cell of it outside `dirty` unknown. The host calls it between updates.
  void lendGrid(Grid grid, const CellWindow& dirty) {
    spare_ = std::move(grid);
    spare_dirty_ = dirty;
  }

 protected:
  /// A grid over `context().local_grid` with every cell `kUnknown`, to map a reading into: on the
  /// storage the host lent (`lendGrid`), with only its cells that were written reset, when there
  /// is one; else a fresh grid.
  [[nodiscard]] Grid emptyGrid() {
    const GridGeometry& g = context_.local_grid;
    std::optional<Grid> spare = std::exchange(spare_, std::nullopt);
    if (!spare || !(spare->geometry() == g)) return Grid(g);
    const CellWindow w = spare_dirty_.within(g);
    std::int32_t* const d = spare->data().data();
    for (int i = w.row0; i < w.row1; ++i) {
      std::int32_t* const row = d + static_cast<long>(i) * g.cols();
      std::fill(row + w.col0, row + w.col1, kUnknown);
    }
    return std::move(*spare);
  }

  /// For plugins configured from Options directly (unit tests, embedding).
  explicit LogicalSensor(PluginContext context) : context_(std::move(context)) {}
  virtual void onConfigure(const Params& params) = 0;

  /// Whether the next `emptyGrid()` reuses lent storage (diagnostics, tests).
  [[nodiscard]] bool hasLentGrid() const {
    return spare_ && spare_->geometry() == context_.local_grid;
  }

 private:
  PluginContext context_;
  std::optional<Grid> spare_;
  CellWindow spare_dirty_;
};

}  // namespace gridfuse
