#include "gridfuse/session/allocator.hpp"

#include <cstdlib>  // defines __GLIBC__ on glibc
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace gridfuse {

void keepFreedMapsInTheHeap() {
#if defined(__GLIBC__)
  // 32 MiB is the largest mmap threshold glibc accepts on 64-bit (larger values are refused and
  // the default kept); setting it also turns off glibc's own sliding threshold.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // The heap grows 64 MiB beyond each block that needs it, so that the memory advised huge pages
  // past a map (adviseHugePages) is there when the next map is carved from it.
  mallopt(M_TOP_PAD, 64 << 20);
  // One heap for every thread: a map freed on one thread serves the next map wherever it is
  // allocated (with an arena per thread, the Intel replay on two threads peaked 30 % higher).
  // The allocations are few and large, so sharing one lock costs nothing measurable.
  mallopt(M_ARENA_MAX, 1);
#endif
}

}  // namespace gridfuse
