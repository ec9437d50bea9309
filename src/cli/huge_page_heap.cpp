#include "bifctl/cli/huge_page_heap.hpp"

#include <cstdint>
#include <cstdlib>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace bifctl {

// Under a sanitizer malloc is the sanitizer's: it neither grows the heap by
// sbrk nor takes mallopt's settings, so the set-up is left out there.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(__SANITIZE_MEMORY__)
#define BIFCTL_SANITIZED_HEAP 1
#endif

HugePageHeapStatus UseHugePagesForTheHeap() {
  HugePageHeapStatus status;
#if defined(__linux__) && defined(__GLIBC__) && !defined(BIFCTL_SANITIZED_HEAP)
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  // The break to the next 2 MB boundary: malloc takes the gap for a foreign
  // sbrk (one not its own) and starts its next growth there, aligned.
  const auto current = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t aligned = (current + kHugePage - 1) & ~(kHugePage - 1);
  if (sbrk(static_cast<std::intptr_t>(aligned - current)) == reinterpret_cast<void*>(-1))
    return status;
  mallopt(M_MMAP_THRESHOLD, 16 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  mallopt(M_TOP_PAD, 8 << 20);
  // One block larger than what is left of the heap makes malloc grow it
  // (by the block and the 8 MB pad); volatile, so that the pair is kept.
  void* volatile block = std::malloc(std::size_t{1} << 20);
  std::free(block);
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  status.grown = end >= aligned + kHugePage;
  if (!status.grown) {
    // malloc did not grow the heap there (another allocator, or the break
    // is taken): glibc's default values back (128 KB each; the mmap
    // threshold then no longer adapts to the blocks freed).
    mallopt(M_MMAP_THRESHOLD, 128 << 10);
    mallopt(M_TRIM_THRESHOLD, 128 << 10);
    mallopt(M_TOP_PAD, 128 << 10);
    return status;
  }
  void* start = reinterpret_cast<void*>(aligned);
  status.advised = madvise(start, end - aligned, MADV_HUGEPAGE) == 0;
#ifndef MADV_COLLAPSE
  constexpr int MADV_COLLAPSE = 25;  // Linux 6.1
#endif
  status.collapsed = status.advised && madvise(start, kHugePage, MADV_COLLAPSE) == 0;
#endif
  return status;
}

}  // namespace bifctl
