#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gridfuse/grid/geometry.hpp"
#include "gridfuse/grid/pose.hpp"

namespace gridfuse {

/// How the local grid is turned (`local_grid.heading`).
enum class LocalHeading {
  kRobot,  ///< with the robot: its x axis is the robot's heading (the thesis's frame)
  /// with the global map: it moves with the robot but keeps the map's axes, so that a local grid
  /// is pasted cell for cell, without resampling
  kMap,
};

/// The frame of the local grids with the robot at `robot`: the robot pose itself, or with
/// `LocalHeading::kMap` its position at the map's heading (yaw 0).
[[nodiscard]] inline Pose2D localFrame(LocalHeading heading, const Pose2D& robot) {
  if (heading == LocalHeading::kRobot) return robot;
  Pose2D frame = robot;
  frame.yaw = 0.0;
  return frame;
}

/// What the host tells a plugin instance when it configures it.
struct PluginContext {
  std::string instance;    ///< instance name from the session file (e.g. "US1")
  std::uint64_t seed = 0;  ///< this instance's seed, derived from the session seed
  GridGeometry local_grid{1, 1, 1.0, {0.0, 0.0}};  ///< the common local grid
  /// How the local grid is turned. With `kMap` a logical sensor that can draws its reading at the
  /// map's heading and returns the pose `localFrame(kMap, robot)`; a grid returned in the robot
  /// frame is turned into the map's heading by the host (resampled, as a stale grid is).
  LocalHeading local_heading = LocalHeading::kRobot;
  std::vector<std::string> sensors;   ///< logical-sensor names, session order (fusion input order)
  std::vector<std::string> fusions;   ///< fusion instance names, session order
  std::filesystem::path session_dir;  ///< folder of the session file
  bool strict = false;                ///< `--strict`: turn recoverable input problems into errors
};

}  // namespace gridfuse
