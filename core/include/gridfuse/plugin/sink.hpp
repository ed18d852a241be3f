#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"
#include "gridfuse/grid/pose.hpp"
#include "gridfuse/measures/performance.hpp"
#include "gridfuse/plugin/context.hpp"
#include "gridfuse/plugin/params.hpp"

namespace gridfuse {

/// One global map as a sink receives it: a copy the frame owns, on the global grid's geometry.
struct SinkMap {
  enum class Source { kFusion, kSensor };
  std::string name;  ///< fusion instance or logical sensor
  Source source = Source::kFusion;
  Grid decision{GridGeometry(1, 1, 1.0, {0.0, 0.0})};  ///< evidence grid (grid/grid.hpp)
  /// P(occupied) per cell when the map keeps a probability or log-odds layer (log-odds already
  /// converted); empty for maps that only decide.
  std::optional<WeightGrid> probability;
};

/// What one fusion instance measured about one logical sensor in a cycle (a row of
/// `measures/<fusion>.csv`).
struct SinkMeasure {
  std::string fusion;
  std::string sensor;
  TypeIRates type1;
  double type2 = 0.0;
  double weight = 0.0;  ///< the weight or measure the algorithm used; NaN when it uses none
};

/// One fusion cycle's results, as a sink receives them.
struct SinkFrame {
  int cycle = 0;        ///< 1-based: the number of cycles completed
  double time_s = 0.0;  ///< simulated time of the cycle [s]
  Pose2D pose;          ///< robot pose of the cycle [cm, rad]
  /// Every fusion instance's global map (session order), then every logical sensor's.
  std::vector<SinkMap> maps;
  std::vector<SinkMeasure> measures;  ///< this cycle's measures, by fusion instance then sensor
};

/// How the session ended, after the last frame.
struct SinkSummary {
  int cycles = 0;
  double sim_time_s = 0.0;
  double distance_cm = 0.0;
  std::string end_reason;  ///< "distance", "cycles", "time" or "input exhausted"
};

/// Receives each cycle's results while a session runs (live views, bridges, recorders).
///
/// The host runs every sink on a thread of its own behind a bounded queue: `consume()` and
/// `finish()` are called on that thread, in cycle order; a sink that falls behind loses frames
/// (the session's `when_full` policy) and a sink that throws is switched off, never the session.
///
/// Lifecycle: `configure()` (also by `gridfuse validate`), `start()` when the run starts,
/// `consume()` per frame, `finish()` once after the last frame (the final maps are delivered
/// unless `wantsFinal()` declines them), `stop()` when the session is destroyed, after its files
/// are written.
class GRIDFUSE_API Sink {
 public:
  Sink() = default;
  virtual ~Sink();

  /// Stores the context, then calls `onConfigure()`; a ParamError from it is reported at the
  /// parameter it blames.
  void configure(const PluginContext& context, const Params& params) {
    context_ = context;
    params.locateErrors([&] { onConfigure(params); });
  }
  [[nodiscard]] const PluginContext& context() const { return context_; }

  /// Opens what the sink serves or writes (on the session's thread, before the first cycle); may
  /// block, e.g. to wait for a first client. Throwing here fails the run before it starts.
  virtual void start() {}
  /// Whether the sink takes a frame of cycle `cycle` at simulated time `time_s` [s]; the host
  /// copies the maps only when one does. Called on the session's thread while `consume()` may
  /// run on the sink's, so it must be cheap and thread-safe (atomics).
  [[nodiscard]] virtual bool wants(int /*cycle*/, double /*time_s*/) const { return true; }
  /// Whether the sink takes the final maps: the frame of the last cycle, offered after it
  /// whatever `wants()` said of that cycle. A sink with no one left to read them (a live view
  /// nobody watches, closing when the session ends) declines and saves the host a copy of every
  /// map. Called once, on the session's thread, before `finish()`.
  [[nodiscard]] virtual bool wantsFinal() const { return true; }
  /// One cycle's results.
  virtual void consume(const SinkFrame& frame) = 0;
  /// The end of the session, after the last frame.
  virtual void finish(const SinkSummary& /*summary*/) {}
  /// Closes what `start()` opened (on the session's thread, when the session is destroyed).
  virtual void stop() {}
  /// Named counters for the manifest, e.g. clients served (optional; read after `finish()`).
  [[nodiscard]] virtual std::vector<std::pair<std::string, std::uint64_t>> counters() const {
    return {};
  }

 protected:
  /// For plugins configured from Options directly (unit tests, embedding).
  explicit Sink(PluginContext context) : context_(std::move(context)) {}
  virtual void onConfigure(const Params& params) = 0;

 private:
  PluginContext context_;
};

}  // namespace gridfuse
