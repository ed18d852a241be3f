#include "gridfuse/grid/huge_pages.hpp"

#include <cstdint>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace gridfuse {

void adviseHugePages(void* data, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  constexpr std::uintptr_t kAhead = std::uintptr_t{32} << 20;
  if (bytes < kHuge) return;
  // Pointer arithmetic from `data`, so that the range keeps its provenance.
  char* const p = static_cast<char*>(data);
  const std::uintptr_t at = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t before = at % kHuge;
  const std::uintptr_t length = (before + bytes + kHuge - 1) / kHuge * kHuge + kAhead;
  // Fails with ENOMEM where part of the range is not mapped (past the heap's top); the mapped
  // part is advised all the same.
  madvise(p - before, length, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace gridfuse
