#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "gridfuse/config/config_node.hpp"
#include "gridfuse/export.hpp"
#include "gridfuse/session/session_config.hpp"

namespace gridfuse {

/// One experiment: the condition of every logical sensor and of the environment (SPEC 9.1).
struct Experiment {
  std::string name;
  struct SensorCondition {
    std::string sensor;
    std::string mode;  ///< "empty", "full" or "shift" (regular sensors are not listed)
    double dx_cm = 0, dy_cm = 0;
  };
  std::vector<SensorCondition> sensors;
  std::vector<std::pair<std::string, std::string>>
      sets;                 ///< session overrides (key.path, YAML value)
  std::string environment;  ///< human-readable, for the report
};

/// An experiment design: what to compare, how often, and under which conditions.
struct Design {
  std::string name;
  std::filesystem::path file;
  std::filesystem::path base_session;
  std::vector<std::string> algorithms;  ///< fusion instances of the base session
  std::vector<std::string> measures;    ///< subset of OO, EE, OE, EO
  int repetitions = 7;
  double alpha = 0.05, beta = 0.2, delta = 0.15;
  std::uint64_t seed = 1;  ///< repetition r uses session seed `seed + r` (same in every experiment)
  std::vector<Experiment> experiments;
  SessionConfig base;  ///< the parsed base session
};

/// Loads and validates a design and its base session (sensor and algorithm names, conditions).
/// @throws ConfigError with `file:line:col: key.path: ...`.
GRIDFUSE_API Design loadDesign(const std::filesystem::path& file);

/// True for measures where lower is better (OE, EO).
[[nodiscard]] inline bool lowerIsBetter(const std::string& measure) {
  return measure == "OE" || measure == "EO";
}

}  // namespace gridfuse
