#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gridfuse/grid/geometry.hpp"

namespace gridfuse {

/// What the host tells a plugin instance when it configures it.
struct PluginContext {
  std::string instance;    ///< instance name from the session file (e.g. "US1")
  std::uint64_t seed = 0;  ///< this instance's seed, derived from the session seed
  GridGeometry local_grid{1, 1, 1.0, {0.0, 0.0}};  ///< the common local grid
  std::vector<std::string> sensors;   ///< logical-sensor names, session order (fusion input order)
  std::vector<std::string> fusions;   ///< fusion instance names, session order
  std::filesystem::path session_dir;  ///< folder of the session file
  bool strict = false;                ///< `--strict`: turn recoverable input problems into errors
};

}  // namespace gridfuse
