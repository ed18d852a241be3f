#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "gridfuse/error.hpp"
#include "gridfuse/export.hpp"

namespace gridfuse {

/// The candidate closest to `word` by edit distance (insertions, deletions, substitutions and
/// adjacent swaps; a candidate that starts with `word` counts as distance 1), if it is within
/// `max_distance`; empty otherwise. For "did you mean ...?" hints.
[[nodiscard]] GRIDFUSE_API std::string closestName(std::string_view word,
                                                   const std::vector<std::string>& candidates,
                                                   std::size_t max_distance = 2);

/// The configuration errors of the independent parts of a file (sections, list entries,
/// parameters), so that one run reports them all instead of one per attempt.
///
/// `attempt` runs a part and records the ConfigError or PluginLoadError it throws (one message per
/// line of it); `throwIfAny` then throws one error of the first recorded kind whose message lists
/// them, one per line, at most `limit` and a count of the rest. A part that depends on a failed
/// one should be skipped (its errors would only repeat the first).
class GRIDFUSE_API ConfigErrorList {
 public:
  explicit ConfigErrorList(std::size_t limit = 20) : limit_(limit) {}

  /// Runs `part`; returns false if it threw a ConfigError or PluginLoadError (recorded).
  template <typename Part>
  bool attempt(Part&& part) {
    try {
      part();
      return true;
    } catch (const ApiVersionMismatch& e) {
      record(Kind::kApiMismatch, e.what());
    } catch (const PluginLoadError& e) {
      record(Kind::kPluginLoad, e.what());
    } catch (const ConfigError& e) {
      record(Kind::kConfig, e.what());
    }
    return false;
  }
  [[nodiscard]] bool empty() const { return lines_.empty() && dropped_ == 0; }
  /// @throws ConfigError, PluginLoadError or ApiVersionMismatch (the first recorded kind).
  void throwIfAny() const;

 private:
  enum class Kind { kConfig, kPluginLoad, kApiMismatch };
  void record(Kind kind, const std::string& message);
  std::size_t limit_;
  std::vector<std::string> lines_;
  std::size_t dropped_ = 0;
  Kind first_ = Kind::kConfig;
};

/// A YAML node that knows where it came from, so every error can say
/// `file:line:col: key.path: what is wrong`.
///
/// yaml-cpp 0.7 marks are 0-based; locations printed here are 1-based. A key that is missing
/// reports its parent's mark. Values replaced with `--set` report `--set key.path` instead.
class GRIDFUSE_API ConfigNode {
 public:
  ConfigNode() = default;
  ConfigNode(const ConfigNode&) = default;
  /// Rebinds this handle to `other`'s node. (Assigning yaml-cpp nodes would merge the memory of
  /// the two documents, which also makes two threads working on separate copies share state.)
  ConfigNode& operator=(const ConfigNode& other);

  /// Parses a YAML file. @throws ConfigError on unreadable or malformed YAML (with location).
  static ConfigNode loadFile(const std::filesystem::path& file);
  /// Parses YAML text; `source` names it in error messages.
  static ConfigNode loadString(const std::string& text, const std::string& source);

  /// Replaces (or creates) the value at `key_path` (e.g. `drivers[0].params.file`) with the YAML
  /// scalar or flow value `value`. Must be called on the root node.
  /// @throws ConfigError if the path is malformed or runs through a scalar.
  void override(const std::string& key_path, const std::string& value);
  /// As above with an already parsed value.
  void override(const std::string& key_path, const YAML::Node& value);

  /// Appends `value` to the top-level list `key` (created if absent); errors inside it are located
  /// at `origin` (e.g. `--live 8765`). Must be called on the root node.
  /// @throws ConfigError if `key` holds something other than a list.
  void append(const std::string& key, const YAML::Node& value, const std::string& origin);

  /// A deep copy of this document (same source file for error locations): overriding the copy
  /// leaves the original untouched.
  [[nodiscard]] ConfigNode clone() const;

  [[nodiscard]] bool defined() const { return node_.IsDefined() && !node_.IsNull(); }
  [[nodiscard]] bool isMap() const { return node_.IsMap(); }
  [[nodiscard]] bool isSequence() const { return node_.IsSequence(); }
  [[nodiscard]] bool isScalar() const { return node_.IsScalar(); }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const YAML::Node& yaml() const { return node_; }
  [[nodiscard]] std::filesystem::path file() const;
  /// `file:line:col` of this node (or of the nearest existing parent).
  [[nodiscard]] std::string location() const;

  /// Child by key (undefined node with the parent's location if missing).
  [[nodiscard]] ConfigNode operator[](const std::string& key) const;
  /// Element of a sequence.
  [[nodiscard]] ConfigNode operator[](std::size_t index) const;
  [[nodiscard]] std::size_t size() const { return node_.size(); }
  /// Keys of a map, in file order.
  [[nodiscard]] std::vector<std::string> keys() const;

  /// Converts a scalar. Supported: bool, int, long, unsigned long, double, std::string.
  /// @throws ConfigError naming the expected type.
  template <typename T>
  [[nodiscard]] T as() const;

  /// Value of `key` or `fallback` if absent. @throws ConfigError on a wrong type.
  template <typename T>
  [[nodiscard]] T get(const std::string& key, const T& fallback) const {
    const ConfigNode child = (*this)[key];
    return child.defined() ? child.as<T>() : fallback;
  }
  /// Value of a required key. @throws ConfigError if missing or of a wrong type.
  template <typename T>
  [[nodiscard]] T require(const std::string& key) const {
    return requireChild(key).as<T>();
  }
  /// The child `key`, which must exist. @throws ConfigError if missing.
  [[nodiscard]] ConfigNode requireChild(const std::string& key) const;

  /// Requires a map whose keys all appear in `allowed` (strict keys: typos are errors).
  /// @throws ConfigError at the first unknown key, listing the allowed ones.
  void expectMap(std::initializer_list<std::string_view> allowed) const;
  void expectMap(const std::vector<std::string>& allowed) const;
  /// @throws ConfigError unless this node is a sequence (an absent node counts as empty).
  void expectSequence() const;

  /// Throws `ConfigError("location: path: message")`.
  [[noreturn]] void fail(const std::string& message) const;

 private:
  struct Source {
    std::filesystem::path file;
    std::map<std::string, std::string> overridden;  ///< key path (indices) → as given to --set
  };
  ConfigNode(const YAML::Node& node, std::string path, std::shared_ptr<Source> source,
             YAML::Mark mark);
  [[nodiscard]] std::string childPath(const std::string& key) const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<Source> source_;
  YAML::Mark mark_;  // of this node, or the parent's if this one is missing
};

}  // namespace gridfuse
