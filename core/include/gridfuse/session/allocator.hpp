#pragma once

// Process-wide allocator settings for programs that run sessions.

#include "gridfuse/export.hpp"

namespace gridfuse {

/// Tells the C library's allocator (glibc; elsewhere this does nothing) to keep freed blocks of
/// up to 32 MiB in the heap, to keep up to 1 GiB of freed memory at the heap's top instead of
/// returning it to the system, and to grow the heap 64 MiB beyond each block that needs it
/// (address space, not memory, until written: the room where the huge-page advice of a map
/// reaches the next ones, see adviseHugePages). A session's global maps grow by reallocation: by
/// default each new map of more than a few MiB is a fresh mapping whose every page faults on first
/// touch, and the old one is unmapped. Kept in the heap, the freed maps' pages serve the next ones
/// — one heap for all threads, so that this holds when the maps are grown and written on several.
/// Call once at the start of a program's `main` (the `gridfuse` CLI and the benchmarks do); the
/// price is a higher resident size after big maps are freed. A library loaded into someone else's
/// process (the Python module) leaves the allocator alone.
GRIDFUSE_API void keepFreedMapsInTheHeap();

}  // namespace gridfuse
