// The heap on transparent huge pages (apps/huge_page_heap.h), checked in a process of its
// own whose main calls it first, as cablefit's does (a gtest process has used its heap
// before any test runs). Reference: the kernel's account of the process's mappings,
// /proc/self/smaps. After the call, a 4 MiB allocation must lie in a mapping madvised
// MADV_HUGEPAGE (VmFlags "hg") and, once written, every 2 MiB extent it touches must be a
// huge page (AnonHugePages at least 2048 kB each). It is among the first allocations after
// the call, so the first of them is the reserved range's first extent, which a write into
// it before the madvise would have left on 4 KiB pages. Exit 0: passed; 1: failed; 77: skipped (ctest's SKIP_RETURN_CODE)
// where huge pages cannot be had: a sanitizer's allocator, THP "never" or absent, THP
// disabled for the process, or the kernel falling back to 4 KiB pages for want of a free
// huge page (/proc/vmstat thp_fault_fallback).
#include <sys/prctl.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "apps/huge_page_heap.h"

namespace {

struct Mapping {
  bool found = false;
  std::string vm_flags;
  long anon_huge_kb = 0;
};

// The smaps entry of the mapping that holds `address`.
Mapping MappingOf(const void* address) {
  const auto at = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  Mapping mapping;
  bool inside = false;
  std::string line;
  while (std::getline(smaps, line)) {
    std::uintptr_t low = 0, high = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> low >> dash >> high && dash == '-' && line.find(':') > line.find(' ')) {
      if (inside) break;  // the next mapping's header: ours is complete
      inside = low <= at && at < high;
      mapping.found = mapping.found || inside;
      continue;
    }
    if (!inside) continue;
    if (line.rfind("VmFlags:", 0) == 0) mapping.vm_flags = line.substr(8) + " ";
    if (line.rfind("AnonHugePages:", 0) == 0) mapping.anon_huge_kb = std::atol(line.c_str() + 14);
  }
  return mapping;
}

long VmstatCounter(const char* name) {
  std::ifstream vmstat("/proc/vmstat");
  std::string key;
  long value = 0;
  while (vmstat >> key >> value)
    if (key == name) return value;
  return -1;
}

bool UnderASanitizer() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#endif
#endif
  return false;
}

int Skip(const std::string& why) {
  std::printf("huge_page_heap: skipped: %s\n", why.c_str());
  return 77;
}

int Fail(const std::string& why) {
  std::printf("huge_page_heap: FAILED: %s\n", why.c_str());
  return 1;
}

}  // namespace

int main() {
  unsetenv("CABLEFIT_HUGE_PAGES");  // read by the call below: the default, on
  cablefit::app::BackTheHeapWithHugePages();
  if (UnderASanitizer()) return Skip("the sanitizer's allocator: the function does nothing there");
  std::ifstream setting_file("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string setting;
  if (!std::getline(setting_file, setting)) return Skip("no /sys/kernel/mm/transparent_hugepage/enabled: no THP");
  if (setting.find("[never]") != std::string::npos) return Skip("THP is '" + setting + "'");
  if (prctl(PR_GET_THP_DISABLE, 0, 0, 0, 0) == 1) return Skip("THP is disabled for this process (PR_SET_THP_DISABLE)");
  const long fallbacks_before = VmstatCounter("thp_fault_fallback");
  constexpr std::size_t kSize = (std::size_t{4} << 20) + (std::size_t{64} << 10);
  auto* block = static_cast<unsigned char*>(std::malloc(kSize));
  if (block == nullptr) return Fail("malloc of 4 MiB returned null");
  std::memset(block, 1, kSize);
  const Mapping mapping = MappingOf(block);
  if (!mapping.found) return Fail("no mapping in /proc/self/smaps holds the allocation");
  if (mapping.vm_flags.find(" hg ") == std::string::npos)
    return Fail("the heap's mapping is not madvised MADV_HUGEPAGE; VmFlags:" + mapping.vm_flags);
  // Every 2 MiB extent the written block touches must be a huge page: the first of them
  // is the reserved range's first (the block is among the first allocations after it).
  const auto begin = reinterpret_cast<std::uintptr_t>(block), end = begin + kSize;
  const long extents = static_cast<long>(((end - 1) >> 21) - (begin >> 21) + 1);
  if (mapping.anon_huge_kb < 2048 * extents) {
    const long fallbacks_after = VmstatCounter("thp_fault_fallback");
    if (fallbacks_before >= 0 && fallbacks_after > fallbacks_before)
      return Skip("the kernel fell back to 4 KiB pages (thp_fault_fallback " + std::to_string(fallbacks_before) +
                  " -> " + std::to_string(fallbacks_after) + "): no free huge page");
    return Fail("THP is '" + setting + "' but the allocation's mapping holds " + std::to_string(mapping.anon_huge_kb) +
                " kB of huge pages, not the " + std::to_string(2048 * extents) + " kB of the " +
                std::to_string(extents) + " extents it touches");
  }
  std::free(block);
  std::printf("huge_page_heap: passed: %ld kB of huge pages, VmFlags:%s\n", mapping.anon_huge_kb, mapping.vm_flags.c_str());
  return 0;
}
