// The process heap on transparent huge pages (huge_page_heap.h).
//
// glibc's main arena grows by brk. A huge page can back a 2 MiB-aligned extent only if no
// 4 KiB page of it has been touched and the range was madvised before the first touch, so:
//   1. allocate, and never touch, a block from the heap's top up to the next 2 MiB
//      boundary (its one header word lies below the boundary);
//   2. make the heap grow by 30 MiB with one allocation that is freed at once; the new
//      top's header, 30 MiB up, is the only word written;
//   3. madvise(MADV_HUGEPAGE) from the boundary to the new break.
// M_MMAP_THRESHOLD keeps allocations of up to 32 MiB in the heap (HDF5's cache table, the
// CSV reader's buffers) and M_TRIM_THRESHOLD keeps the freed top instead of returning it
// and faulting it in again.
#include "apps/huge_page_heap.h"

#include <cstdint>
#include <cstdlib>  // and with it __GLIBC__, which the #if below reads
#include <cstring>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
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

// The never-touched block below the boundary, held for the process's life.
void* volatile g_alignment_block = nullptr;

bool Disabled() {
  const char* setting = std::getenv("CABLEFIT_HUGE_PAGES");
  return setting != nullptr && std::strcmp(setting, "0") == 0;
}

}  // namespace

void BackTheHeapWithHugePages() {
  if (Disabled()) return;
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(kReserve));
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(2 * kReserve));
  void* volatile first = std::malloc(16);  // the heap exists and its top is known
  std::free(first);
  const auto brk_end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t top_size = mallinfo2().keepcost;
  if (brk_end == static_cast<std::uintptr_t>(-1) || top_size == 0 || top_size > brk_end) return;
  const std::uintptr_t top_start = brk_end - top_size;
  // The boundary at least a page above the top's header, so that header's page is not in it.
  const std::uintptr_t boundary = (top_start + 4096 + kHugePage - 1) & ~(kHugePage - 1);
  // The block's chunk (its size word ahead of it, rounded to 16) ends at or just below the
  // boundary, where the next allocation's chunk begins.
  g_alignment_block = std::malloc(boundary - top_start - 32);
  if (g_alignment_block == nullptr) return;
  void* volatile growth = std::malloc(kReserve - kHugePage);
  const auto growth_at = reinterpret_cast<std::uintptr_t>(static_cast<void*>(growth));
  std::free(growth);
  const auto new_end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  // Anything but a contiguous heap that grew past the boundary leaves the pages as they are.
  if (growth_at < boundary || growth_at >= boundary + kHugePage || new_end <= boundary + kHugePage) return;
  madvise(reinterpret_cast<void*>(boundary), new_end - boundary, MADV_HUGEPAGE);
}
#else
void BackTheHeapWithHugePages() {}
#endif

}  // namespace cablefit::app
