#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gridfuse/blackboard/blackboard.hpp"
#include "gridfuse/export.hpp"
#include "gridfuse/grid/grid.hpp"
#include "gridfuse/grid/grid_span.hpp"
#include "gridfuse/measures/performance.hpp"
#include "gridfuse/plugin/fusion_algorithm.hpp"
#include "gridfuse/registry/registry.hpp"
#include "gridfuse/session/session_config.hpp"

namespace gridfuse {

/// How to run a session.
struct RunOptions {
  /// Progress on stderr: a line redrawn every 0.2 s on a terminal (cycle, percentage and ETA when
  /// the end is known), else a plain line at every tenth of the way when the end is known.
  bool progress = false;
  bool realtime = false;  ///< pace simulated time with the wall clock
  /// Threads for the independent parts of a cycle — each input's shift to the current pose, each
  /// fusion algorithm, each map's paste or accumulation, each fused grid's measures, each map's
  /// growth — on different instances and maps at once (0: one per core). The results do not
  /// depend on it.
  int threads = 1;
};

/// What a finished run did.
struct RunResult {
  int cycles = 0;
  double distance_cm = 0.0;
  double sim_time_s = 0.0;
  double wall_s = 0.0;
  std::string end_reason;  ///< "distance", "cycles", "time" or "input exhausted"
  std::uint64_t skipped_lines = 0;
  /// Wall time split [s]: drivers (simulation / replay), logical sensors, fusion (including the
  /// shift, faults, pasting and measures), writing outputs (set by the output writer).
  double drivers_s = 0.0, sensors_s = 0.0, fusion_s = 0.0, output_s = 0.0;
};

/// One fusion cycle as seen by an observer (tests, `--save-cycles`).
struct CycleView {
  int cycle = 0;
  /// The local grids' frame (`localFrame`): the robot's pose, or its position at heading 0.
  Pose2D pose;
  GridSpan inputs;  ///< per logical sensor, shifted and faulted
  std::vector<std::pair<std::string, const Grid*>> fused;  ///< per fusion instance
};

/// One row of `measures/<fusion>.csv`.
struct MeasureRow {
  int cycle = 0;
  int sensor = 0;  ///< index into the session's logical sensors
  TypeIRates type1;
  double type2 = 0.0;
  SensorReport report;
};

/// The scans of one channel of a session's input, in arrival order, and when each arrived.
struct ScanLog {
  std::vector<RangeScan> scans;
  ScanTrack track;
};

/// A configured session: plugins instantiated, configured and wired through the blackboard, every
/// channel type checked. Constructing it is `gridfuse validate`; `run()` is `gridfuse run` (the
/// files are written by the output writer, `session/outputs.hpp`).
class GRIDFUSE_API Session {
 public:
  /// @throws ConfigError for wiring/parameter problems, PluginLoadError for plugin problems,
  /// PluginError if a plugin fails while configuring (message names the instance).
  Session(SessionConfig config, PluginRegistry& registry, bool strict = false);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Runs to the end condition. Each cycle: shift the stale local grids, apply faults, fuse,
  /// grow the global maps, paste, measure.
  /// @throws PluginError / DriverError / DataError on runtime failures.
  RunResult run(const RunOptions& options);

  /// Runs the session up to the end of its next fusion cycle: true when a cycle was completed,
  /// false when the session had already ended (an end condition was met, or the input ran out)
  /// and no cycle was run. `run()` is `while (step(options)) {}`; the options of the first call
  /// apply to the whole run. @throws as `run()`.
  bool step(const RunOptions& options = {});
  /// Whether the run has ended (no further `step()` runs a cycle).
  [[nodiscard]] bool finished() const;
  /// The run so far (complete, with `end_reason`, once `finished()`).
  [[nodiscard]] RunResult result() const;
  /// Fusion cycles completed so far (safe to read from another thread while one runs `step()`).
  [[nodiscard]] int cycle() const;
  /// A logical sensor's local grid as the last cycle fused it (shifted to that cycle's pose,
  /// faults applied). @throws Error for unknown names or before the first cycle.
  [[nodiscard]] const Grid& sensorLocal(const std::string& sensor) const;

  /// Called after every fusion cycle, in the order added.
  void addObserver(std::function<void(const CycleView&)> observer);

  [[nodiscard]] const SessionConfig& config() const { return config_; }
  [[nodiscard]] const std::vector<std::string>& sensorNames() const { return sensor_names_; }
  [[nodiscard]] std::vector<std::string> fusionNames() const;
  /// Global map of a fusion instance / of a logical sensor. @throws Error for unknown names.
  /// These three references are valid until the next `step()` or `run()` (a growing map's
  /// storage may run ahead of its extent during a run: what they return is the extent).
  [[nodiscard]] const Grid& fusedGlobal(const std::string& fusion) const;
  [[nodiscard]] const Grid& sensorGlobal(const std::string& sensor) const;
  /// The layers of a fusion instance's global map (probability, conflict, internal state), in
  /// the order the algorithm made them; empty for algorithms without layers.
  [[nodiscard]] const std::vector<Layer>& fusedLayers(const std::string& fusion) const;
  /// How a fusion instance's global map is updated (its own `update:` or global_grid's).
  [[nodiscard]] UpdateRule fusionUpdate(const std::string& fusion) const;
  [[nodiscard]] const std::vector<MeasureRow>& measures(const std::string& fusion) const;
  [[nodiscard]] const std::string& poseChannel() const { return pose_channel_; }
  /// The robot pose at every fusion cycle of the last run (what the pictures draw) [cm, rad].
  [[nodiscard]] const std::vector<Pose2D>& path() const;
  [[nodiscard]] const Blackboard& blackboard() const;
  /// One line per sink that failed during the run (the session went on without it).
  [[nodiscard]] std::vector<std::string> sinkFailures() const;

  /// manifest.json of a finished run: configuration, plugins and their resolved parameters,
  /// counters, timings. Plugin counters are read through the guarded plugin boundary.
  [[nodiscard]] std::string manifest(const RunResult& result) const;

 private:
  struct Impl;
  friend GRIDFUSE_API ScanLog collectScans(const SessionConfig& config, PluginRegistry& registry,
                                           const std::string& channel);
  SessionConfig config_;
  std::vector<std::string> sensor_names_;
  std::string pose_channel_;
  std::unique_ptr<Impl> impl_;
};

/// Every scan the session's drivers publish on `channel` (`<driver>/<channel>`), in arrival
/// order: the drivers alone, run to the end of their input (what a held-out protocol splits).
/// @throws ConfigError if no driver publishes RangeScan readings there, and what a driver throws.
GRIDFUSE_API ScanLog collectScans(const SessionConfig& config, PluginRegistry& registry,
                                  const std::string& channel);

/// Seed of one instance, derived from the session seed and the instance name (SplitMix64 of
/// seed ⊕ FNV-1a(name)), so adding an instance never changes another instance's randomness.
GRIDFUSE_API std::uint64_t instanceSeed(std::uint64_t session_seed, const std::string& instance);

/// The truth map a session is scored against (`evaluation: {world: ...}`), if it has one.
/// @throws ConfigError if the world file is invalid.
GRIDFUSE_API std::optional<Grid> evaluationTruth(const SessionConfig& config);

}  // namespace gridfuse
