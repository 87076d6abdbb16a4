// The process heap on transparent huge pages (huge_page_heap.h).
//
// glibc's main arena grows by brk. A huge page can back a 2 MiB-aligned extent only if no
// 4 KiB page of it has been touched and the range was madvised before the first touch, so:
//   1. allocate, and never touch, a block from the heap's top up to the first 2 MiB
//      boundary above the break (its one header word lies below the boundary);
//   2. make the heap grow by 30 MiB with one allocation that is freed at once; the new
//      top's header, 30 MiB up, is the only word written;
//   3. madvise(MADV_HUGEPAGE) from the boundary to the new break.
// M_MMAP_THRESHOLD keeps allocations of up to 32 MiB in the heap (HDF5's 512 KiB cache
// table) and M_TRIM_THRESHOLD keeps the freed top instead of returning it and faulting it
// in again; both apply to every arena (a fit's worker threads' arenas may keep up to 64 MiB
// of free top each). The heap's growth past the 30 MiB is a mapping of 4 KiB pages again,
// and other threads' arenas are not covered.
#include "apps/huge_page_heap.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>  // and with it __GLIBC__, which the #if below reads
#include <cstdio>
#include <cstring>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#include <strings.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define CABLEFIT_OWN_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define CABLEFIT_OWN_ALLOCATOR 1
#endif
#endif

namespace cablefit::app {

#if defined(__linux__) && defined(__GLIBC__) && !defined(CABLEFIT_OWN_ALLOCATOR)
namespace {

constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
constexpr std::size_t kReserve = std::size_t{32} << 20;
// glibc's chunk header ahead of the pointer malloc returns (prev_size and size).
constexpr std::uintptr_t kChunkHeader = 2 * sizeof(std::size_t);

// The never-touched block below the boundary, held for the process's life.
void* volatile g_alignment_block = nullptr;

bool Disabled(bool warn) {
  if (const char* setting = std::getenv("CABLEFIT_HUGE_PAGES"); setting != nullptr && *setting != '\0') {
    for (const char* off : {"0", "off", "false", "no"})
      if (strcasecmp(setting, off) == 0) return true;
    bool on = false;
    for (const char* word : {"1", "on", "true", "yes"}) on = on || strcasecmp(setting, word) == 0;
    if (!on && warn) std::fprintf(stderr, "cablefit: warning: CABLEFIT_HUGE_PAGES=%s is not 0 or 1; huge pages stay on\n", setting);
  }
  // With perturbation on, malloc and free fill every block they hand out or take back:
  // the 30 MiB would be written through 4 KiB pages before the madvise.
  if (std::getenv("MALLOC_PERTURB_") != nullptr) return true;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  return tunables != nullptr && std::strstr(tunables, "perturb") != nullptr;
}

// glibc's thresholds again (fixed at their initial values: once set, glibc no longer
// adjusts them itself).
void RestoreThresholds() {
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  mallopt(M_TRIM_THRESHOLD, 128 * 1024);
}

}  // namespace

void BackTheHeapWithHugePages(bool warn) {
  if (Disabled(warn)) return;
  // Before the two allocations below, which must come from the heap, not from mappings.
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(kReserve));
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(2 * kReserve));
  void* volatile first = std::malloc(16);  // the heap exists and its top is known
  std::free(first);
  const auto brk_end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t top_size = mallinfo2().keepcost;  // the main arena's top chunk
  if (brk_end == static_cast<std::uintptr_t>(-1) || top_size == 0 || top_size > brk_end) return RestoreThresholds();
  const std::uintptr_t top_start = brk_end - top_size;
  // The boundary above the break (the top's pages below it may have been written by
  // blocks freed into it) and at least a page above the top's header.
  const std::uintptr_t lowest = std::max(top_start + 4096, brk_end);
  const std::uintptr_t boundary = (lowest + kHugePage - 1) & ~(kHugePage - 1);
  // The block's chunk (its size word ahead of it, rounded to 16) ends just below the
  // boundary, where the next allocation's chunk begins. malloc may take it from a free
  // chunk elsewhere instead (it prefers its bins to the top): then this gives up.
  g_alignment_block = std::malloc(boundary - top_start - 2 * kChunkHeader);
  if (g_alignment_block == nullptr) return RestoreThresholds();
  if (reinterpret_cast<std::uintptr_t>(static_cast<void*>(g_alignment_block)) != top_start + kChunkHeader) {
    std::free(g_alignment_block);
    g_alignment_block = nullptr;
    return RestoreThresholds();
  }
  void* volatile growth = std::malloc(kReserve - kHugePage);
  const auto growth_at = reinterpret_cast<std::uintptr_t>(static_cast<void*>(growth));
  std::free(growth);
  const auto new_end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  // Anything but a contiguous heap that grew past the boundary leaves the pages as they
  // are (the block stays allocated, never touched).
  if (growth_at != boundary || new_end <= boundary + kHugePage) return RestoreThresholds();
  madvise(reinterpret_cast<void*>(boundary), new_end - boundary, MADV_HUGEPAGE);
}
#else
void BackTheHeapWithHugePages(bool) {}
#endif

}  // namespace cablefit::app
