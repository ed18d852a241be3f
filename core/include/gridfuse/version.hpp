#pragma once

#include "gridfuse/export.hpp"

namespace gridfuse {

/// The GridFuse version string (e.g. "0.1.0").
GRIDFUSE_API const char* version();

}  // namespace gridfuse
