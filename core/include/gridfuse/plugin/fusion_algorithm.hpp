#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"
#include "gridfuse/grid/grid_span.hpp"
#include "gridfuse/grid/ops.hpp"
#include "gridfuse/grid/paste.hpp"
#include "gridfuse/grid/pose.hpp"
#include "gridfuse/plugin/context.hpp"
#include "gridfuse/plugin/params.hpp"

namespace gridfuse {

struct SpareGrid;  // kernels/fuse_tiles.hpp

/// The local grids of one cycle, one per logical sensor in `context().sensors` order,
/// already shifted to the current pose and with faults applied.
///
/// Each grid is an evidence grid (grid/grid.hpp): n > 0 occupied with the thesis's count, `kFree`
/// seen free, `kUnknown` never observed. Algorithms written for binary counts read `cell > 0`.
struct FusionInput {
  int cycle = 0;
  GridSpan grids;
  /// The local grids' frame this cycle: the robot pose, or with `local_grid.heading: map` the
  /// robot's position at heading 0 (`localFrame`).
  Pose2D pose;
  /// Per sensor, 1 when its grid is new since the previous cycle (0 when the sensor has not
  /// mapped anything new and its old grid was only shifted to the current pose). Accumulating
  /// algorithms fold only fresh grids into their global map, so no observation counts twice.
  /// Empty means "every grid is fresh" (unit tests, embedding).
  std::span<const std::uint8_t> fresh;
  /// Whether the host uses the local layers of the output (false for an instance that
  /// accumulates its own global map: it may then skip computing them).
  bool layers = true;
  /// Per grid, its `observedWindow` when the host knows it (empty: not known).
  std::span<const CellWindow> observed;
  /// In `accumulate` of a rotated cycle: the host's paste correspondence for the cells that some
  /// grid observed (a `PastePlan` for the union of their windows, masked to those cells), for the
  /// global map as grown this cycle (null otherwise). See `forEachObservedCell`.
  const PastePlan* paste = nullptr;
  /// The host's spare storage for this instance's fused grid, for `fusedGridFor` (null: none,
  /// e.g. in unit tests). Each instance has its own; only its `fuse` may use it.
  SpareGrid* spare = nullptr;

  [[nodiscard]] bool isFresh(std::size_t sensor) const {
    return fresh.empty() || fresh[sensor] != 0;
  }
  /// `observedWindow(grids[sensor])`, from `observed` when the host filled it in.
  [[nodiscard]] CellWindow observedWindow(std::size_t sensor) const {
    return observed.empty() ? ::gridfuse::observedWindow(grids[sensor]) : observed[sensor];
  }
  /// The smallest window holding every grid's `observedWindow`: no grid observed a cell outside.
  [[nodiscard]] CellWindow unitedObservedWindow() const {
    CellWindow w;
    for (std::size_t i = 0; i < grids.size(); ++i) w = w.united(observedWindow(i));
    return w;
  }
  /// `unitedObservedWindow()` when the host filled in `observed` (as every session does), else
  /// nullopt: the window a fusion pass decides (`fusedGridFor`, `fuseTiles`). Without the host's
  /// windows a pass takes every cell, since finding them would read every input once more —
  /// about what a light kernel costs in all.
  [[nodiscard]] std::optional<CellWindow> knownObservedWindow() const {
    if (observed.empty()) return std::nullopt;
    return unitedObservedWindow();
  }
  /// `forEachPastedCell(global, local, pose, window, f)`, replaying `paste` when it is exactly
  /// that correspondence.
  template <typename F>
  void forEachPastedCell(const GridGeometry& global, const GridGeometry& local,
                         const CellWindow& window, F&& f) const {
    if (paste != nullptr && paste->is(global, local, pose, window)) {
      paste->forEach(std::forward<F>(f));
    } else {
      ::gridfuse::forEachPastedCell(global, local, pose, window, std::forward<F>(f));
    }
  }
  /// `forEachPastedCell(global, local, pose, window, f)` for an `f` that changes nothing for a
  /// local cell outside `window` or unknown in every grid it reads (an unknown cell adds no
  /// evidence): replays `paste` when it covers the window, which visits only observed cells and
  /// is much cheaper than stepping a rotated paste again.
  template <typename F>
  void forEachObservedCell(const GridGeometry& global, const GridGeometry& local,
                           const CellWindow& window, F&& f) const {
    if (paste != nullptr && paste->covers(global, local, pose, window)) {
      paste->forEach(std::forward<F>(f));
    } else {
      ::gridfuse::forEachPastedCell(global, local, pose, window, std::forward<F>(f));
    }
  }
};

/// A real-valued layer that an algorithm keeps next to its decision grid, on the same geometry.
struct Layer {
  enum class Kind {
    kProbability,  ///< P(occupied) in [0, 1]; written as CSV and as a map_server `scale` pgm
    kLogOdds,      ///< log(p / (1 − p)); written as the probability it stands for
    kFraction,     ///< a mass in [0, 1] such as the conflict; written as CSV and a grey PNG
    kState,        ///< internal state of an accumulating algorithm; not written
  };
  std::string name;  ///< file-name part: `global/<fusion>.<name>.csv`
  Kind kind = Kind::kProbability;
  float neutral = 0.5f;  ///< the value of a cell without evidence (new cells of a growing map)
  WeightGrid grid{GridGeometry(1, 1, 1.0, {0.0, 0.0})};
};

/// What an algorithm reports about one logical sensor in one cycle (for `measures/<fusion>.csv`).
struct SensorReport {
  double weight = std::numeric_limits<double>::quiet_NaN();  ///< weight/measure used, NaN if none
  std::vector<std::pair<std::string, double>> values;        ///< extra named columns
};

/// The fused grid and one report per logical sensor (may be empty for non-adaptive algorithms).
struct FusionOutput {
  Grid fused;
  std::vector<SensorReport> sensors;
  /// Layers on the local grid's geometry (probability, conflict, ...), pasted into the global
  /// map's layers of the same name wherever the pasted decision took this grid's value.
  std::vector<Layer> layers;
  /// True when `fused` already tells free (`kFree`) from unknown. When false (the thesis's
  /// algorithms, which decide occupied or not), the host marks every cell that is not occupied
  /// but was observed (occupied or free) by at least one input as free, the rest unknown.
  bool evidence = false;
  /// How many cells of `fused` are occupied (> 0), when the algorithm counted them while fusing
  /// (`fuseTiles` does); −1 when it did not. The host's measures use it instead of counting the
  /// grid again, so it must be exact.
  long occupied = -1;
};

/// The global map of an accumulating algorithm, on the global grid's geometry: the decision grid
/// and the layers `FusionAlgorithm::globalLayers()` declared, in that order. The host creates and
/// grows it (new cells: `kUnknown` and each layer's `neutral`).
struct GlobalMap {
  Grid decision{GridGeometry(1, 1, 1.0, {0.0, 0.0})};
  std::vector<Layer> layers;
};

/// A fusion algorithm: N local grids in, one fused grid out. Keeps its own state (performance
/// measures, weights) across cycles; never shares it with other instances.
class GRIDFUSE_API FusionAlgorithm {
 public:
  FusionAlgorithm() = default;
  virtual ~FusionAlgorithm();

  /// Stores the context, then calls `onConfigure()`; a ParamError from it is reported at the
  /// parameter it blames.
  void configure(const PluginContext& context, const Params& params) {
    context_ = context;
    params.locateErrors([&] { onConfigure(params); });
  }
  [[nodiscard]] const PluginContext& context() const { return context_; }

  /// Fuses one cycle's local grids (and updates the algorithm's own feedback state).
  [[nodiscard]] virtual FusionOutput fuse(const FusionInput& input) = 0;

  /// Whether the algorithm can keep a persistent global map itself (`update: accumulate`)
  /// instead of having its local decisions pasted by the host.
  [[nodiscard]] virtual bool canAccumulate() const { return false; }
  /// The layers of the persistent global map (names, kinds, neutral values; grids left empty).
  [[nodiscard]] virtual std::vector<Layer> globalLayers() const { return {}; }
  /// Folds this cycle's fresh local grids into `global` (already grown to cover the local grid
  /// at `input.pose`), after `fuse(input)` returned `local`. Use `forEachPastedCell`
  /// (grid/paste.hpp) for the cell correspondence, so that accumulated maps line up with pasted
  /// ones, or `input.forEachObservedCell` where only observed cells matter. Called only when
  /// `canAccumulate()`.
  virtual void accumulate(const FusionInput& input, const FusionOutput& local, GlobalMap& global);

 protected:
  /// For plugins configured from Options directly (unit tests, embedding).
  explicit FusionAlgorithm(PluginContext context) : context_(std::move(context)) {}
  virtual void onConfigure(const Params& params) = 0;

 private:
  PluginContext context_;
};

}  // namespace gridfuse
