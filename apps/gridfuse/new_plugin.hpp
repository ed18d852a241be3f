#pragma once

#include <filesystem>
#include <string>

namespace gridfuse::app {

/// Writes a buildable plugin skeleton of `kind` ("fusion", "logical-sensor" or "driver") named
/// `name` (a C identifier) into `dir / name`: CMakeLists.txt (using the installed GridFuse
/// package), src/<name>.hpp/.cpp (interface implemented, Options struct), test/<name>_test.cpp
/// and README.md. Returns the folder. @throws Error if the name is invalid or the folder exists.
std::filesystem::path writePluginSkeleton(const std::string& kind, const std::string& name,
                                          const std::filesystem::path& dir);

}  // namespace gridfuse::app
