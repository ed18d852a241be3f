#pragma once

// Internals of Session shared by its source files (wiring, cycle, manifest). Not installed.

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "gridfuse/blackboard/blackboard.hpp"
#include "gridfuse/error.hpp"
#include "gridfuse/kernels/fuse_tiles.hpp"
#include "gridfuse/measures/performance.hpp"
#include "gridfuse/plugin/driver.hpp"
#include "gridfuse/plugin/fusion_algorithm.hpp"
#include "gridfuse/plugin/logical_sensor.hpp"
#include "gridfuse/plugin/sink.hpp"
#include "gridfuse/session/scan_filter.hpp"
#include "gridfuse/session/session.hpp"
#include "gridfuse/session/task_pool.hpp"

namespace gridfuse::detail {

using Json = nlohmann::ordered_json;

/// Runs a plugin call; any exception becomes a host-owned error naming the instance. This runs
/// while the plugin's library is mapped (the instance holds it), so the exception object's code
/// is still there when it is inspected and destroyed.
template <typename F>
auto guarded(const InstanceConfig& inst, const char* what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const ConfigError&) {
    throw;  // already located at the offending key
  } catch (const std::exception& e) {
    throw PluginError("instance '" + inst.name + "' (plugin '" + inst.plugin + "') failed in " +
                      what + ": " + e.what());
  } catch (...) {
    throw PluginError("instance '" + inst.name + "' (plugin '" + inst.plugin + "') failed in " +
                      what + ": unknown exception");
  }
}

/// A configured plugin instance of one kind: its entry in the session file, what the plugin says
/// about itself, the object (which keeps its library mapped) and the resolved parameters.
template <typename Interface>
struct Instance {
  InstanceConfig cfg;
  PluginInfo info;
  std::shared_ptr<Interface> plugin;
  Json params;  ///< every parameter with the value used (defaults filled in, paths absolute)

  /// Calls `f(plugin)` behind the plugin boundary (see `guarded`).
  template <typename F>
  auto call(const char* what, F&& f) const -> decltype(f(*plugin)) {
    return guarded(cfg, what, [&]() -> decltype(f(*plugin)) { return f(*plugin); });
  }
};

/// Where a driver's readings go: its own channels on the blackboard, stamped with the current
/// simulated time; every reading keeps the driver (and so its library) alive.
class Publisher final : public DriverOutput {
 public:
  Publisher(Blackboard& board, std::string instance, std::set<std::string> channels,
            std::shared_ptr<const void> owner)
      : board_(board),
        instance_(std::move(instance)),
        channels_(std::move(channels)),
        owner_(std::move(owner)) {}
  void publishReading(const std::string& channel, Reading reading) override;

  double time = 0.0;
  std::uint64_t published = 0;

 private:
  Blackboard& board_;
  std::string instance_;
  std::set<std::string> channels_;
  std::shared_ptr<const void> owner_;
};

struct DriverSlot {
  Instance<Driver> inst;
  std::unique_ptr<Publisher> out;
};

struct SensorSlot {
  Instance<LogicalSensor> inst;
  std::string channel;      ///< `ls/<name>`: where its local grids go
  std::uint64_t seen = 0;   ///< sequence number of the input reading last mapped
  std::uint64_t fused = 0;  ///< sequence number of the local grid the last cycle fused
  CellWindow window;        ///< `observedWindow` of its latest local grid on the board
  Grid global;
  /// `global` cropped to the maps' extent, made on demand while its storage runs ahead of it
  /// (`Session::Impl::map_extent`) and forgotten when a cycle starts.
  std::optional<Grid> shown;
  std::optional<ScanFilterState> filter;  ///< which scans it maps, and their faults (designs)
  std::uint64_t scans = 0;                ///< scans of its input seen so far
  /// The reading that its latest grid replaced on the board, and that grid's window: lent back to
  /// the sensor (`LogicalSensor::lendGrid`) once the cycle no longer reads it.
  Reading replaced;
  CellWindow replaced_window;
};

struct FusionSlot {
  Instance<FusionAlgorithm> inst;
  std::string channel;             ///< `fusion/<name>`: where its fused grids go
  UpdateRule update;               ///< resolved: the entry's own, else global_grid's
  GlobalMap global;                ///< decision grid and layers
  std::optional<GlobalMap> shown;  ///< as `SensorSlot::shown`
  std::vector<MeasureRow> rows;
  /// The instance's fused grid of two cycles ago, handed back for its storage (`SpareGrid`), and
  /// for its grid on the blackboard the window outside which its cells are `kUnknown` (nullopt:
  /// not known).
  SpareGrid spare;
  std::optional<CellWindow> published_dirty;
};

/// Runs one sink instance on a thread of its own. The session's thread offers frames; the worker
/// hands them to `consume()` in order. A full queue drops or waits (`SinkConfig::when_full`); a
/// sink that throws is switched off (its error kept for the manifest) and the session goes on.
class SinkWorker {
 public:
  SinkWorker(Instance<Sink> inst, int queue, SinkConfig::WhenFull when_full);
  /// Joins the thread (the frames still queued are dropped), then calls `stop()`.
  ~SinkWorker();
  SinkWorker(const SinkWorker&) = delete;
  SinkWorker& operator=(const SinkWorker&) = delete;

  /// Calls the sink's `start()` and starts the thread. @throws PluginError.
  void start();
  /// Whether the sink takes a frame of this cycle (false once it has failed).
  [[nodiscard]] bool wants(int cycle, double time_s);
  /// Whether the sink takes the final maps (`Sink::wantsFinal`); false once it has failed.
  [[nodiscard]] bool wantsFinal();
  /// Queues a frame (the same frame may go to several sinks); the `last` frame of a run is never
  /// the one dropped.
  void offer(std::shared_ptr<const SinkFrame> frame, bool last = false);
  /// The cycle of the last frame queued (0 before the first): a newer frame only ever replaces it.
  [[nodiscard]] int lastQueued() const {
    const std::lock_guard lock(mutex_);
    return last_queued_;
  }
  /// Queues `summary` after the frames and waits until the sink has taken everything.
  void finish(const SinkSummary& summary);
  /// Counters, whether it failed and why, for the manifest.
  [[nodiscard]] Json stats() const;
  /// One line for the user when the sink failed, else empty.
  [[nodiscard]] std::string failure() const;
  [[nodiscard]] const Instance<Sink>& instance() const { return inst_; }

 private:
  void loop();
  void fail(const std::string& what);

  Instance<Sink> inst_;
  const std::size_t capacity_;
  const SinkConfig::WhenFull when_full_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::shared_ptr<const SinkFrame>> queue_;
  std::optional<SinkSummary>
      summary_;        ///< set by finish(): the worker calls finish() after the queue
  bool done_ = false;  ///< the worker has finished (or the session is closing)
  bool closing_ = false;
  bool failed_ = false;
  std::string error_;
  int last_queued_ = 0;
  std::uint64_t offered_ = 0, delivered_ = 0, dropped_ = 0, declined_ = 0;
  double waited_s_ = 0.0;  ///< time the session waited for a full queue (`wait`)
  std::thread thread_;
};

/// Everything that changes while a session runs.
struct RunState {
  RunResult result;
  Pose2D pose;   ///< the robot's
  Pose2D frame;  ///< the local grids' this cycle: `localFrame(local_heading, pose)`
  bool have_pose = false;
  std::uint64_t pose_seen = 0;
  int cycle = 0;
  /// The extreme poses so far (x min, x max, y min, y max) and where each came from: what a
  /// map that grows too large is blamed on.
  std::array<double, 4> pose_extent{};
  std::array<std::string, 4> pose_extent_where;
  /// The extent the growing maps would reach over a cycle at every pose the pose channel's driver
  /// says it will publish (`Driver::plannedPoses`), when it says (`Impl::plannedExtent`).
  std::optional<GridGeometry> planned_extent;
  /// This cycle's local grids, shifted and faulted, one per sensor: the board's grid itself when
  /// the shift moves nothing and no fault applies (`held` keeps it), else the sensor's buffer.
  std::vector<const Grid*> inputs;
  std::vector<Reading> held;        ///< per sensor: the board's reading its input shows, if any
  std::vector<Grid> buffers;        ///< per sensor: its input when the host made it
  std::vector<std::uint8_t> fresh;  ///< per sensor: a new local grid since the last cycle
  std::vector<CellWindow> windows;  ///< per sensor: `observedWindow` of its input (kept with it)
  CellWindow observed_window;       ///< their union
  /// Per local cell in the rows of `observed_window`: some input is not unknown there.
  std::vector<std::uint8_t> observed;
  /// Per fusion output, once the host marked its free cells: 1 when it is unknown wherever no
  /// input observed anything, 0 when not, −1 when not checked (evidence-aware outputs).
  std::vector<int> fused_within;
  /// Per fusion output, its occupied cells: counted while marking its free cells, or (an
  /// evidence-aware output) right after it was fused, in the same task.
  std::vector<long> fused_occupied;
  /// Per sensor, the cells its input occupies (listed once per cycle for the measures).
  std::vector<OccupiedCells> occupied;
  /// The threads of `RunOptions::threads`: the cycle's independent parts run on them.
  std::unique_ptr<TaskPool> pool;
  std::chrono::steady_clock::time_point wall0;  ///< when the run started
  std::shared_ptr<void> progress;               ///< the progress display (session.cpp)
  bool ended = false;                           ///< an end condition was met
};

/// A layer name becomes part of a file name (`global/<fusion>.<layer>.csv`): letters, digits, '_'
/// and '-' only. @throws PluginError naming the instance otherwise.
inline void checkLayerName(const InstanceConfig& inst, const std::string& name) {
  const bool ok = !name.empty() && name.find_first_not_of(
                                       "abcdefghijklmnopqrstuvwxyz"
                                       "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                       "0123456789_-") == std::string::npos;
  if (!ok) {
    throw PluginError("instance '" + inst.name + "' (plugin '" + inst.plugin +
                      "') named a layer '" + name +
                      "'; layer names use letters, digits, '_' "
                      "and '-' only");
  }
}

/// Resolved parameters as JSON (for the manifest): every schema entry with its configured value
/// or default; paths absolute.
Json resolvedParams(const Params& params);
/// A YAML tree as JSON (scalars typed as YAML would read them, quoted scalars stay text).
Json yamlToJson(const YAML::Node& node);

}  // namespace gridfuse::detail

namespace gridfuse {

struct Session::Impl {
  // Plugins first: the blackboard, declared last, is destroyed first, so readings never outlive
  // the code that made them.
  std::vector<detail::DriverSlot> drivers;
  std::vector<detail::SensorSlot> sensors;
  bool chained_sensors = false;  ///< some logical sensor reads another's local grids (wiring)
  std::vector<detail::FusionSlot> fusions;
  std::vector<std::unique_ptr<detail::SinkWorker>> sinks;
  std::vector<std::function<void(const CycleView&)>> observers;
  std::vector<Pose2D> path;               ///< the pose of every fusion cycle of the last run
  std::unique_ptr<detail::RunState> run;  ///< the run, from the first `step()` on
  std::atomic<int> cycles_done{0};        ///< `run->cycle`, readable from any thread
  /// `size: auto`: the extent the global maps have, while their storage may run ahead of it
  /// (`growGlobals`); empty when the storage is the extent. Every reader sees the extent.
  std::optional<GridGeometry> map_extent;
  /// `size: auto`: how often the maps' storage was allocated, and its largest size [cells] (the
  /// manifest's `growing_maps`).
  int storage_allocations = 0;
  std::int64_t storage_cells = 0;
  std::mutex shown_mutex;  ///< guards the slots' `shown` crops
  Blackboard board;

  // Wiring (wiring.cpp). Each instance is wired on its own and its configuration errors are
  // recorded in `errors`; a logical sensor reading from a driver that failed is not checked.
  void wireDrivers(const SessionConfig& config, PluginRegistry& registry, const PluginContext& base,
                   ConfigErrorList& errors, std::set<std::string>& failed);
  [[nodiscard]] std::string findPoseChannel(const SessionConfig& config) const;
  void wireSensors(const SessionConfig& config, PluginRegistry& registry, const PluginContext& base,
                   ConfigErrorList& errors, const std::set<std::string>& failed_drivers);
  void wireFusions(const SessionConfig& config, PluginRegistry& registry, const PluginContext& base,
                   ConfigErrorList& errors);
  void wireDriver(const SessionConfig& config, PluginRegistry& registry, const PluginContext& base,
                  const InstanceConfig& cfg);
  void wireSensor(const SessionConfig& config, PluginRegistry& registry, const PluginContext& base,
                  const InstanceConfig& cfg, bool check_input);
  void wireFusion(const SessionConfig& config, PluginRegistry& registry, const PluginContext& base,
                  const InstanceConfig& cfg);
  void wireSinks(const SessionConfig& config, PluginRegistry& registry, const PluginContext& base,
                 ConfigErrorList& errors);

  // The run (session.cpp): the next reading, the pose, the logical sensors.
  [[nodiscard]] std::optional<std::pair<std::size_t, double>> nextDriver() const;
  void stepDriver(std::size_t driver, double time, RunResult& result);
  /// How far the run is, 0 to 1, when an end condition or the input's end says so.
  [[nodiscard]] std::optional<double> fractionDone(const SessionConfig& config,
                                                   const RunResult& result) const;
  void updatePose(const std::string& pose_channel, std::size_t driver,
                  detail::RunState& state) const;
  [[nodiscard]] bool updateSensors(const GridGeometry& local, double time, TaskPool& pool);
  /// One sensor's map of `reading` (through its scan filter, if any), checked against `local`.
  [[nodiscard]] static std::optional<LocalGrid> mapReading(detail::SensorSlot& s,
                                                           const Reading& reading,
                                                           const GridGeometry& local, double time);

  // One fusion cycle (cycle.cpp): shift → faults → grow → fuse and plan → paste and measure.
  void runCycle(const SessionConfig& config, detail::RunState& state);
  void shiftInputs(const GridGeometry& local, const Pose2D& pose, detail::RunState& state);
  void applyFaults(const SessionConfig& config, detail::RunState& state) const;
  /// Tasks run in a batch beside others: `run(k)` for each k < `count`.
  struct ExtraTasks {
    std::size_t count = 0;
    std::function<void(std::size_t)> run;
  };
  /// Fuses with every algorithm, marks the free cells of each fused grid that needs it, and
  /// lists each input's occupied cells: one task per algorithm and per input, in one batch with
  /// `extra` (which must not touch what these do).
  [[nodiscard]] std::vector<FusionOutput> fuseAll(const GridGeometry& local,
                                                  const FusionInput& input, detail::RunState& state,
                                                  const ExtraTasks& extra);
  void markFree(detail::RunState& state, std::size_t k, FusionOutput& fused) const;
  void growGlobals(const SessionConfig& config, const detail::RunState& state);
  [[nodiscard]] std::optional<GridGeometry> plannedExtent(const SessionConfig& config,
                                                          const std::vector<Pose2D>& poses) const;
  /// A map as readers see it: cropped to `map_extent` when the storage runs ahead of it.
  [[nodiscard]] const Grid& shown(detail::SensorSlot& slot);
  [[nodiscard]] const GlobalMap& shown(detail::FusionSlot& slot);
  /// A copy of `storage` as readers see it.
  template <typename T>
  [[nodiscard]] BasicGrid<T> shownCopy(const BasicGrid<T>& storage) const {
    return map_extent && !(storage.geometry() == *map_extent) ? crop(storage, *map_extent)
                                                              : storage;
  }
  /// At the run's end: every map's storage cropped to the extent, which it then is.
  void settleMaps();
  /// Drops the crops `shown` made.
  void forgetShownMaps();
  void markObserved(detail::RunState& state) const;
  [[nodiscard]] static bool withinObserved(const detail::RunState& state, const Grid& g);
  /// Pastes every map and measures every fused grid: one task per map and per fused grid.
  void pasteAndMeasure(const SessionConfig& config, const FusionInput& input,
                       const std::vector<FusionOutput>& fused, const detail::RunState& state);
  void pasteFused(const FusionInput& input, std::size_t f, const FusionOutput& fused,
                  const detail::RunState& state);
  void measure(const detail::RunState& state, std::size_t f, const FusionOutput& fused);
  void publishFused(std::vector<FusionOutput> fused, const Pose2D& pose, double time,
                    const CellWindow& observed);
  void notify(int cycle, const Pose2D& pose, GridSpan inputs) const;

  // Sinks (sinks.cpp): a frame for the sinks that want this cycle; the final frame and the end.
  [[nodiscard]] std::shared_ptr<const SinkFrame> frame(const detail::RunState& state,
                                                       double time) const;
  void offerSinks(const detail::RunState& state, double time);
  void finishSinks(const detail::RunState& state);
};

}  // namespace gridfuse
