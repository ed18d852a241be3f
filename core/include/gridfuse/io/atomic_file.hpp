#pragma once

#include <filesystem>
#include <string>

#include "gridfuse/export.hpp"

namespace gridfuse {

/// Writes `content` to `path` via a temporary file in the same folder and a rename, so readers
/// never see a half-written file. Creates parent folders. @throws Error on I/O failure.
GRIDFUSE_API void writeFileAtomic(const std::filesystem::path& path, const std::string& content);

}  // namespace gridfuse
