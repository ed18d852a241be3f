#include "gridfuse/version.hpp"

#ifndef GRIDFUSE_VERSION
#define GRIDFUSE_VERSION "0.0.0"
#endif

namespace gridfuse {

const char* version() { return GRIDFUSE_VERSION; }

}  // namespace gridfuse
