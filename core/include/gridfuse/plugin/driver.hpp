#pragma once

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

/// One channel a driver publishes, relative to the instance (`sonar` → `<instance>/sonar`).
struct ChannelSpec {
  std::string name;
  ReadingType type;
};

/// Where a driver's `step()` puts its readings.
class GRIDFUSE_API DriverOutput {
 public:
  virtual ~DriverOutput();
  /// Publishes `reading` on the driver's channel `channel` at the current simulated time.
  virtual void publishReading(const std::string& channel, Reading reading) = 0;
  /// Publishes `value` (any type declared with `GRIDFUSE_READING_TYPE`).
  template <typename T>
  void publish(const std::string& channel, T value) {
    publishReading(channel, Reading::of(std::move(value)));
  }
};

/// Counters a driver reports for the manifest.
struct DriverStats {
  std::uint64_t readings = 0;       ///< readings published
  std::uint64_t skipped_lines = 0;  ///< malformed input lines skipped (log replay)
  std::uint64_t ignored_lines = 0;  ///< well-formed lines of message types the driver ignores
};

/// Produces raw readings (hardware, simulator or log replay) in simulated time.
///
/// Lifecycle: the host calls `configure()` once, then alternates `nextTime()` and `step()`
/// until `nextTime()` returns `std::nullopt` or the session ends.
class GRIDFUSE_API Driver {
 public:
  Driver() = default;
  virtual ~Driver();

  /// Stores the context, then calls `onConfigure()`; a ParamError from it is reported at the
  /// parameter it blames.
  void configure(const PluginContext& context, const Params& params) {
    context_ = context;
    params.locateErrors([&] { onConfigure(params); });
  }
  [[nodiscard]] const PluginContext& context() const { return context_; }

  /// Channels this driver publishes (declared on the blackboard before the first step).
  [[nodiscard]] virtual std::vector<ChannelSpec> channels() const = 0;
  /// Simulated time [s] of the next reading, `std::nullopt` when the driver has no more.
  [[nodiscard]] virtual std::optional<double> nextTime() const = 0;
  /// Publishes the readings due at `nextTime()` and advances.
  virtual void step(DriverOutput& out) = 0;
  /// Counters for the manifest (optional).
  [[nodiscard]] virtual DriverStats stats() const { return {}; }
  /// Where the last `step()`'s readings came from (e.g. `intel.clf:1234`), for the host's error
  /// messages about them; empty when the driver cannot say (optional).
  [[nodiscard]] virtual std::string where() const { return {}; }
  /// How much of its input the driver has replayed, 0 to 1, for progress displays; empty for
  /// live or endless inputs (optional).
  [[nodiscard]] virtual std::optional<double> progress() const { return std::nullopt; }
  /// Every pose the driver will publish on its pose channel, in order, when it knows them in
  /// advance (a replay of a whole log); empty otherwise (optional). A session whose global maps
  /// grow with the robot (`size: auto`) gives their storage room at once for the local grid at
  /// each of these poses instead of reallocating it as the robot moves; the maps themselves do
  /// not depend on it (a pose left out only costs the reallocation the list saved).
  [[nodiscard]] virtual std::vector<Pose2D> plannedPoses() const { return {}; }

 protected:
  /// For plugins configured from Options directly (unit tests, embedding).
  explicit Driver(PluginContext context) : context_(std::move(context)) {}
  virtual void onConfigure(const Params& params) = 0;

 private:
  PluginContext context_;
};

}  // namespace gridfuse
