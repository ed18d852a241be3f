#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gridfuse/config/config_node.hpp"
#include "gridfuse/export.hpp"
#include "gridfuse/grid/geometry.hpp"
#include "gridfuse/grid/ops.hpp"
#include "gridfuse/plugin/context.hpp"
#include "gridfuse/session/scan_filter.hpp"

namespace gridfuse {

/// When a session stops (whichever comes first; drivers running dry always stops it).
struct EndCondition {
  std::optional<double> distance_cm;  ///< path length travelled [cm]
  std::optional<int> cycles;          ///< fusion cycles
  std::optional<double> time_s;       ///< simulated time [s]
};

/// How a fusion instance's global map is updated each cycle: the host pastes the local decision
/// with a rule, or the algorithm accumulates its own persistent map (log-odds, masses).
struct UpdateRule {
  bool accumulate = false;
  PasteRule paste = PasteRule::kOverwriteNonzero;  ///< when not accumulating
};

/// One `drivers:` / `logical_sensors:` / `fusion:` entry.
struct InstanceConfig {
  std::string name;
  std::string plugin;
  std::string input;                 ///< logical sensors: `<driver>/<channel>`
  ConfigNode params;                 ///< the `params:` map (may be undefined)
  ConfigNode node;                   ///< the whole entry (for error locations)
  std::optional<UpdateRule> update;  ///< fusion: the entry's own `update:` (else global_grid's)
};

/// One `sinks:` entry: the instance and how its queue behaves when the sink falls behind.
struct SinkConfig {
  /// What the host does with a new frame when the sink's queue is full.
  enum class WhenFull {
    kDropOldest,  ///< drop the oldest queued frame (live views: the newest state matters)
    kDropNewest,  ///< drop the new frame
    kWait,        ///< wait until the sink takes one (recorders: every frame matters)
  };
  InstanceConfig inst;
  int queue = 2;  ///< frames queued at most (each holds a copy of every global map)
  WhenFull when_full = WhenFull::kDropOldest;
};

/// Fault injection on one logical sensor's LGM (algorithms.md §9.1).
struct FaultConfig {
  enum class Mode { kEmpty, kFull, kShift };
  std::string sensor;
  Mode mode = Mode::kEmpty;
  double dx_cm = 0.0;
  double dy_cm = 0.0;
  int from_cycle = 0;
  std::optional<int> to_cycle;  ///< inclusive
  ConfigNode node;

  [[nodiscard]] bool activeAt(int cycle) const {
    return cycle >= from_cycle && (!to_cycle || cycle <= *to_cycle);
  }
};

/// `session.limits`: sizes checked before anything is allocated.
struct SizeLimits {
  /// Cells of one local grid (and of the evaluation truth map): 4096 x 4096 by default.
  std::int64_t max_grid_cells = std::int64_t{1} << 24;
  /// Cells of one global map, fixed or grown by `size: auto`: 8192 x 8192 by default (a 400 m
  /// square at 5 cm cells; 256 MiB per map).
  std::int64_t max_map_cells = std::int64_t{1} << 26;
};

/// A parsed, validated session file (structure only; plugins are resolved by `Session`).
struct SessionConfig {
  std::string name;
  std::uint64_t seed = 1;
  EndCondition end;
  std::string pose_channel;  ///< `<driver>/<channel>` with the robot pose; empty = auto
  SizeLimits limits;
  GridGeometry local_grid{1, 1, 1.0, {0.0, 0.0}};
  LocalHeading local_heading = LocalHeading::kRobot;  ///< `local_grid.heading`
  GridGeometry global_grid{1, 1, 1.0, {0.0, 0.0}};
  bool global_auto = false;  ///< `size: auto`: the global grid grows to the data's bounding box
  /// `global_grid.update`: the paste rule of the per-sensor maps and of every fusion instance
  /// without its own `update:`.
  PasteRule global_update = PasteRule::kOverwriteNonzero;
  /// `global_grid.update: accumulate`: fusion instances whose algorithm can accumulate do;
  /// the others (and the per-sensor maps) paste with `overwrite_nonzero`.
  bool global_accumulate = false;
  std::vector<std::filesystem::path> plugin_paths;  ///< resolved against the file's folder
  std::vector<InstanceConfig> drivers;
  std::vector<InstanceConfig> logical_sensors;
  std::vector<InstanceConfig> fusion;
  std::vector<SinkConfig> sinks;
  std::vector<FaultConfig> faults;
  /// Which scans each listed logical sensor maps, and their faults (set by evaluation designs
  /// on logs; a session file has none).
  std::vector<ScanFilter> scan_filters;
  std::vector<std::string> formats{"csv", "pgm", "png"};
  std::filesystem::path evaluation_world;  ///< world whose truth map scores the maps (optional)
  ConfigNode root;
  std::filesystem::path file;

  [[nodiscard]] std::filesystem::path dir() const { return file.parent_path(); }
};

/// Parses a session document (strict keys; every error `file:line:col: key.path: message`).
/// @throws ConfigError.
GRIDFUSE_API SessionConfig parseSession(const ConfigNode& root);

/// Loads a session file, appends `extra_sinks` (entries the command line made, such as `--live`'s,
/// each with the option that made it) to its `sinks:`, applies `--set key.path=value` overrides,
/// and parses it. @throws ConfigError.
GRIDFUSE_API SessionConfig
loadSession(const std::filesystem::path& file, const std::vector<std::string>& overrides = {},
            const std::vector<std::pair<YAML::Node, std::string>>& extra_sinks = {});

}  // namespace gridfuse
