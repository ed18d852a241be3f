#pragma once

#include <filesystem>
#include <string>

#include "gridfuse/export.hpp"

namespace gridfuse {

/// Writes `content` to `path` via a temporary file in the same folder and a rename, so readers
/// never see a half-written file. Creates parent folders. @throws Error on I/O failure.
GRIDFUSE_API void writeFileAtomic(const std::filesystem::path& path, const std::string& content);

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
