#pragma once

// Symbols of the shared core library are hidden unless marked GRIDFUSE_API, so the host and
// every plugin share one copy of each exported type's vtable and typeinfo.
#define GRIDFUSE_API __attribute__((visibility("default")))
