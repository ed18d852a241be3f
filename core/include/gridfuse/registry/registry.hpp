#pragma once

#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gridfuse/export.hpp"
#include "gridfuse/plugin/kind.hpp"

namespace gridfuse {

/// A loaded, compatible plugin library.
struct PluginEntry {
  PluginInfo info;
  std::filesystem::path file;
  std::shared_ptr<void> library;  ///< keeps the shared library mapped (type-erased)
};

/// Why a file that looks like a GridFuse plugin cannot be used.
enum class RejectReason {
  kNotLoadable,     ///< the dynamic loader refused it (missing library, undefined symbol, ...)
  kMissingExport,   ///< one of the four `gridfuse` exports is absent
  kApiVersion,      ///< built for another plugin API version
  kFingerprint,     ///< built with another compiler / library set (kBuildFingerprint)
  kBadDescription,  ///< its description threw or has no name
  kShadowed,        ///< a plugin of the same kind and name comes earlier in the search path
};

/// A file in the search path that looks like a GridFuse plugin but cannot be used.
struct RejectedPlugin {
  std::filesystem::path file;
  RejectReason reason = RejectReason::kNotLoadable;
  std::string detail;  ///< completes "<file> ...", e.g. "was built for plugin API version 1, ..."

  /// True when rebuilding the plugin against this GridFuse would fix it.
  [[nodiscard]] bool isAbiMismatch() const {
    return reason == RejectReason::kApiVersion || reason == RejectReason::kFingerprint;
  }
};

/// Where to look for plugins, in priority order: `--plugin-path`
/// flags, then `GRIDFUSE_PLUGIN_PATH` (colon-separated), then the session's `plugin_paths`,
/// then the build/install default next to the running executable.
struct SearchPath {
  std::vector<std::filesystem::path> cli;
  std::vector<std::filesystem::path> session;
  bool use_environment = true;
  bool use_default = true;

  [[nodiscard]] GRIDFUSE_API std::vector<std::filesystem::path> resolve() const;
};

/// The plugin libraries found in a search path, loaded with Boost.DLL.
///
/// Scanning skips files that are not GridFuse plugins (no `gridfuse` section), records files
/// that are plugins but unusable (load failure, API version or fingerprint mismatch) without
/// calling into them, and loads the rest. A file named `libgridfuse_<name>.so` must hold the
/// plugin `<name>` (one that describes itself otherwise is refused), so such files are loaded
/// only when a plugin of that name is looked up or every plugin is listed: a session loads the
/// plugins it uses, not every plugin found (each loads its own libraries: Python, OpenCV, ROS).
/// Other files are loaded when the registry is made. Either way the same plugins are found, and
/// the same files refused, as if all were loaded up front. Objects created here hold their
/// library alive: it is unmapped only after the registry and the last object of the plugin are
/// gone.
class GRIDFUSE_API PluginRegistry {
 public:
  explicit PluginRegistry(std::vector<std::filesystem::path> search_path);

  [[nodiscard]] const std::vector<std::filesystem::path>& searchPath() const { return path_; }
  /// Every usable plugin, in search-path order, then those loaded by path (loads every file).
  [[nodiscard]] const std::vector<PluginEntry>& plugins() const;
  /// Every refused file, in search-path order (loads every file).
  [[nodiscard]] const std::vector<RejectedPlugin>& rejected() const;

  /// The plugin of `kind` called `name`, or a plugin file given by path (contains '/' or ends in
  /// `.so`), loaded on demand.
  /// @throws PluginLoadError naming the plugin and listing every available plugin of that kind
  /// (and the rejected files), or naming the file and why it was refused.
  const PluginEntry& find(PluginKind kind, const std::string& name);

  /// A new instance of the plugin `name` implementing `Interface` (Driver, LogicalSensor or
  /// FusionAlgorithm); the object keeps its library mapped for as long as it lives.
  /// @throws PluginLoadError as `find`, or if the factory throws.
  template <typename Interface>
  std::shared_ptr<Interface> create(const std::string& name);

  /// Inspects one file without adding it: the entry, or the reason it is not usable.
  /// `std::nullopt` reason + no entry means "not a GridFuse plugin".
  struct Probe {
    std::optional<PluginEntry> entry;
    std::optional<RejectedPlugin> rejection;
  };
  static Probe probe(const std::filesystem::path& file);

 private:
  /// A plugin file of the search path, in search order.
  struct Slot {
    std::filesystem::path file;
    std::string presumed;  ///< `<name>` of a `libgridfuse_<name>.so`, empty for other names
    bool probed = false;
    std::optional<std::size_t> entry;  ///< in `loaded_`: a usable plugin
    std::optional<RejectedPlugin> rejection;
  };
  /// Loads slot `k` (and first every earlier slot that may hold the same plugin name).
  void probeSlot(std::size_t k) const;
  /// Loads every slot and lists the results in `plugins_` and `rejected_`.
  void probeAll() const;

  std::vector<std::filesystem::path> path_;
  mutable std::vector<Slot> slots_;
  mutable std::deque<PluginEntry> loaded_;  ///< every usable plugin loaded (references stay valid)
  std::vector<std::size_t> by_path_;        ///< in `loaded_`: the plugins loaded by path
  mutable std::vector<PluginEntry> plugins_;
  mutable std::vector<RejectedPlugin> rejected_;
  /// 1 + the plugins loaded by path when `plugins_` and `rejected_` were last listed; 0 before.
  mutable std::size_t listed_ = 0;
};

/// Every plugin of `registry` (name, kind, version, summary, file, parameters with types, units,
/// defaults and ranges), its search path and the rejected files, as a JSON document.
GRIDFUSE_API std::string registryJson(const PluginRegistry& registry);

/// Default plugin folder: `<exe>/../lib/gridfuse/plugins` when installed, and the build tree's
/// plugin folder (compiled in) otherwise.
GRIDFUSE_API std::vector<std::filesystem::path> defaultPluginDirs();

}  // namespace gridfuse
