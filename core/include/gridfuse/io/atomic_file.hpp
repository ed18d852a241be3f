#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "gridfuse/export.hpp"

namespace gridfuse {

/// Writes `content` to `path` via a temporary file in the same folder and a rename, so readers
/// never see a half-written file. Creates parent folders. @throws Error on I/O failure.
GRIDFUSE_API void writeFileAtomic(const std::filesystem::path& path, const std::string& content);

/// A file written in pieces the way writeFileAtomic writes it: into a temporary file beside
/// `path`, renamed to `path` by `commit()`. Destroyed without `commit()` (an error on the way),
/// it removes the temporary file, so a partial file never looks complete. @throws Error on I/O
/// failure, from every member but the destructor.
class GRIDFUSE_API AtomicFileWriter {
 public:
  /// Creates the parent folders and the temporary file.
  explicit AtomicFileWriter(std::filesystem::path path);
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  ~AtomicFileWriter();

  void write(std::string_view bytes);
  /// Flushes, closes and renames the file into place.
  void commit();

 private:
  std::filesystem::path path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Copies `from` to `to` as writeFileAtomic does. @throws Error as readWholeFile and
/// writeFileAtomic.
GRIDFUSE_API void copyFileAtomic(const std::filesystem::path& from,
                                 const std::filesystem::path& to);

/// The whole content of the file `path` (a regular file, a pipe or a character device). @throws
/// DataError naming the file when it does not exist, is a folder, a block device or a socket, or
/// cannot be read; `what` says what the file was
/// meant to be ("session file", "log").
[[nodiscard]] GRIDFUSE_API std::string readWholeFile(const std::filesystem::path& path,
                                                     const std::string& what = "file");

/// Throws the DataError of readWholeFile without reading: for readers that stream a file.
GRIDFUSE_API void checkReadableFile(const std::filesystem::path& path,
                                    const std::string& what = "file");

}  // namespace gridfuse
