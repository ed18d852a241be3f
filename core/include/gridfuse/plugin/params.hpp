#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gridfuse/config/config_node.hpp"
#include "gridfuse/error.hpp"
#include "gridfuse/export.hpp"

namespace gridfuse {

/// The plugin kinds the host loads.
enum class PluginKind { kDriver, kLogicalSensor, kFusion, kSink };

GRIDFUSE_API const char* toString(PluginKind kind);

/// Value type of one plugin parameter (what the host checks before the plugin sees it).
enum class ParamType {
  kBool,        ///< true / false
  kInt,         ///< integer, optional [min, max]
  kNumber,      ///< real number, optional [min, max]
  kString,      ///< free text (expressions, names)
  kChoice,      ///< one of `choices`
  kNumberList,  ///< flow list of numbers, each within [min, max] if given
  kTable,       ///< structured value (maps, lists of lists); the plugin validates it
  kPath,        ///< a file or folder; relative paths are resolved by the host (see `Params::path`)
};

GRIDFUSE_API const char* toString(ParamType type);

/// Schema of one parameter: drives validation, defaults, `gridfuse plugins` and the docs.
/// Written with designated initializers, e.g.
/// `{.name = "stride", .type = ParamType::kInt, .unit = "beams", .default_value = "1", .min = 1,
///   .description = "use every n-th beam"}`.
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
  std::string name;     ///< type name used in session files (`plugin: vote`)
  std::string version;  ///< plugin's own semantic version
  std::string summary;  ///< one line
  std::vector<ParamSpec> params;
  /// Set by the export macro from the class's interface; a plugin does not fill it in.
  PluginKind kind = PluginKind::kFusion;
};

/// A plugin instance's validated parameters (the session file's `params:` map).
///
/// Construction checks every key against the schema (unknown keys, types, ranges, choices,
/// missing required values). Accessors return the configured value or the schema default. Plugins
/// read them once, into their own Options struct.
/// Where relative data files (logs, bags, calibrations) are looked for after the session file's
/// folder: the folders of `GRIDFUSE_DATA_PATH` (colon-separated), then
/// `<prefix>/share/gridfuse/data` of an installed GridFuse, or `datasets/` of the source tree for a
/// build-tree binary.
[[nodiscard]] GRIDFUSE_API std::vector<std::filesystem::path> dataSearchPath();

class GRIDFUSE_API Params {
 public:
  /// `path_base` is the folder relative `kPath` parameters are resolved against (the session
  /// file's folder; empty = the current directory).
  /// @throws ConfigError with `file:line:col: key.path: ...` for any violation of `specs`.
  Params(const ConfigNode& node, std::vector<ParamSpec> specs,
         std::filesystem::path path_base = {});

  [[nodiscard]] bool boolean(const std::string& name) const;
  [[nodiscard]] long integer(const std::string& name) const;
  [[nodiscard]] double number(const std::string& name) const;
  [[nodiscard]] std::string text(const std::string& name) const;
  [[nodiscard]] std::vector<double> numbers(const std::string& name) const;
  /// A `kPath` parameter: absolute as given; a relative one is looked up in the session file's
  /// folder, then in every folder of `dataSearchPath()`, and the first that exists is returned
  /// (the session-relative path when none does); empty if the parameter is unset and has no
  /// default.
  [[nodiscard]] std::filesystem::path path(const std::string& name) const;
  /// "searched: A, B, C (...)": the folders `path()` looked in, for a "not found" message.
  [[nodiscard]] std::string pathSearchNote() const;
  /// The configured node, or the parsed default, for kTable (and any other) parameters.
  [[nodiscard]] ConfigNode node(const std::string& name) const;
  /// True if the session file set this parameter explicitly.
  [[nodiscard]] bool isSet(const std::string& name) const;

  /// Throws a ConfigError located at parameter `name` (or at `params` if it is unset).
  [[noreturn]] void fail(const std::string& name, const std::string& message) const;

  /// Runs `f`; a ParamError it throws becomes a ConfigError located at the parameter it blames.
  template <typename F>
  void locateErrors(F&& f) const {
    try {
      f();
    } catch (const ParamError& e) {
      fail(e.param(), e.what());
    }
  }

  [[nodiscard]] const std::vector<ParamSpec>& specs() const { return specs_; }

 private:
  [[nodiscard]] const ParamSpec& spec(const std::string& name) const;
  void check(const ParamSpec& spec, const ConfigNode& value) const;

  ConfigNode node_;
  std::vector<ParamSpec> specs_;
  std::vector<ConfigNode> defaults_;  // parsed default per spec
  std::filesystem::path path_base_;
};

}  // namespace gridfuse
