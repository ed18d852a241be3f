#pragma once

#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"
#include "gridfuse/grid/pose.hpp"
#include "gridfuse/plugin/context.hpp"
#include "gridfuse/plugin/params.hpp"

namespace gridfuse {

/// The local grids of one cycle, one per logical sensor in `context().sensors` order,
/// already shifted to the current pose and with faults applied.
struct FusionInput {
  int cycle = 0;
  std::span<const Grid> grids;
  Pose2D pose;  ///< robot pose of this cycle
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

 protected:
  /// For plugins configured from Options directly (unit tests, embedding).
  explicit FusionAlgorithm(PluginContext context) : context_(std::move(context)) {}
  virtual void onConfigure(const Params& params) = 0;

 private:
  PluginContext context_;
};

}  // namespace gridfuse
