#pragma once

#include <cstddef>

#include "gridfuse/export.hpp"

namespace gridfuse {

/// Asks the kernel to back the `bytes` bytes at `data` with 2 MiB pages (transparent huge pages,
/// which many kernels give only on request) before they are first written, which is when the
/// kernel decides. A map written in a footprint of scattered rows then needs a few TLB entries
/// instead of hundreds, and fresh memory faults in 512 times fewer pages. Grids do it for their
/// own storage; a plugin may for a large buffer of its own.
///
/// The kernel backs a 2 MiB span with one page only if all of it was advised and none of it has
/// been written yet. The allocator writes its bookkeeping just past a block when it carves the
/// block from the top of the heap, before the caller can advise it; so the advice covers the
/// spans the buffer touches and the 32 MiB after them, where the next blocks will be carved (in a
/// program that has the heap grow ahead, `keepFreedMapsInTheHeap`; in another, whatever lies
/// there may be backed by huge pages too). Buffers under 2 MiB are left alone. Advice only:
/// whatever the kernel does with it, the memory holds the same bytes (Linux; elsewhere this does
/// nothing).
GRIDFUSE_API void adviseHugePages(void* data, std::size_t bytes) noexcept;

}  // namespace gridfuse
