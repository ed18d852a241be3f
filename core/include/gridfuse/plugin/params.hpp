#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gridfuse/config/config_node.hpp"
#include "gridfuse/export.hpp"

namespace gridfuse {

/// The three plugin kinds the host loads.
enum class PluginKind { kDriver, kLogicalSensor, kFusion };

GRIDFUSE_API const char* toString(PluginKind kind);

/// Value type of one plugin parameter (what the host checks before the plugin sees it).
enum class ParamType {
  kBool,        ///< true / false
  kInt,         ///< integer, optional [min, max]
  kNumber,      ///< real number, optional [min, max]
  kString,      ///< free text (paths, expressions)
  kChoice,      ///< one of `choices`
  kNumberList,  ///< flow list of numbers, each within [min, max] if given
  kTable,       ///< structured value (maps, lists of lists); the plugin validates it
};

GRIDFUSE_API const char* toString(ParamType type);

/// Schema of one parameter: drives validation, defaults, `gridfuse plugins` and the docs.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kNumber;
  std::string unit;                  ///< e.g. "cm", "deg", "" for dimensionless
  std::string default_value;         ///< YAML text; empty = required parameter
  std::optional<double> min;         ///< inclusive lower bound (numbers, ints, list entries)
  std::optional<double> max;         ///< inclusive upper bound
  std::vector<std::string> choices;  ///< for kChoice
  std::string description;           ///< one sentence
};

/// What a plugin says about itself; returned by its exported `gridfuse_info` function.
struct PluginInfo {
  std::string name;  ///< type name used in session files (`plugin: vote`)
  PluginKind kind = PluginKind::kFusion;
  std::string version;  ///< plugin's own semantic version
  std::string summary;  ///< one line
  std::vector<ParamSpec> params;
};

/// A plugin instance's validated parameters (the session file's `params:` map).
///
/// Construction checks every key against the schema (unknown keys, types, ranges, choices,
/// missing required values). Accessors return the configured value or the schema default.
class GRIDFUSE_API Params {
 public:
  /// @throws ConfigError with `file:line:col: key.path: ...` for any violation of `specs`.
  Params(ConfigNode node, std::vector<ParamSpec> specs);

  [[nodiscard]] bool boolean(const std::string& name) const;
  [[nodiscard]] long integer(const std::string& name) const;
  [[nodiscard]] double number(const std::string& name) const;
  [[nodiscard]] std::string text(const std::string& name) const;
  [[nodiscard]] std::vector<double> numbers(const std::string& name) const;
  /// The configured node, or the parsed default, for kTable (and any other) parameters.
  [[nodiscard]] ConfigNode node(const std::string& name) const;
  /// True if the session file set this parameter explicitly.
  [[nodiscard]] bool isSet(const std::string& name) const;

  /// Throws a ConfigError located at parameter `name` (or at `params` if it is unset).
  [[noreturn]] void fail(const std::string& name, const std::string& message) const;

  [[nodiscard]] const std::vector<ParamSpec>& specs() const { return specs_; }

 private:
  [[nodiscard]] const ParamSpec& spec(const std::string& name) const;
  void check(const ParamSpec& spec, const ConfigNode& value) const;

  ConfigNode node_;
  std::vector<ParamSpec> specs_;
  std::vector<ConfigNode> defaults_;  // parsed default per spec
};

}  // namespace gridfuse
