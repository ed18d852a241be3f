#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "gridfuse/export.hpp"

namespace gridfuse {

/// True when `name` may become one component of a file name on every common file system: 1 to 64
/// letters, digits, '_', '-' or '.', not starting with '.' or '-'.
[[nodiscard]] GRIDFUSE_API bool isPortableName(std::string_view name);

/// What `isPortableName` accepts, for error messages.
inline constexpr const char* kPortableNameRule =
    "names become file names: use 1 to 64 letters, digits, '_', '-' or '.', not starting with "
    "'.' or '-'";

/// An output folder written as a whole. Everything goes into a sibling staging folder
/// (`.<name>.staging-<pid>`); `commit()` swaps it in place of the target, so no file of an earlier
/// run survives next to the new one and a failed or interrupted run leaves the earlier run intact.
///
/// A non-empty target that holds no GridFuse run (no `.gridfuse-run` marker, manifest.json or
/// stats.json) is refused unless `force`. Staging folders of processes that no longer exist are
/// removed on the way. The destructor removes an uncommitted staging folder.
class GRIDFUSE_API OutputDir {
 public:
  /// @param kind written into the marker ("run", "evaluate").
  /// @throws Error when the target is refused or the staging folder cannot be made.
  OutputDir(std::filesystem::path target, std::string kind, bool force = false);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Where to write until `commit()`.
  [[nodiscard]] const std::filesystem::path& staging() const { return staging_; }
  /// The final folder.
  [[nodiscard]] const std::filesystem::path& target() const { return target_; }
  /// Writes the marker and puts the staging folder in place of the target (an atomic exchange
  /// where the file system supports it). @throws Error when the swap fails.
  void commit();

 private:
  std::filesystem::path target_, staging_;
  std::string kind_;
  bool committed_ = false;
};

/// True when `dir` holds a GridFuse run (its `.gridfuse-run` marker, manifest.json or stats.json):
/// what OutputDir replaces without `force`.
[[nodiscard]] GRIDFUSE_API bool holdsRun(const std::filesystem::path& dir);

/// Writes the `.gridfuse-run` marker of a run of `kind` ("run", "evaluate") into `dir`.
GRIDFUSE_API void writeRunMarker(const std::filesystem::path& dir, const std::string& kind);

/// The staging-folder name for `target` and process `pid` (exposed for the signal handler and the
/// tests).
[[nodiscard]] GRIDFUSE_API std::filesystem::path stagingPath(const std::filesystem::path& target,
                                                             long pid);

}  // namespace gridfuse
