// The heap on transparent huge pages (apps/huge_page_heap.h), which cablefit's main sets up
// first. Reference: the kernel's own account of this process's mappings, /proc/self/smaps:
// after the call, a fresh allocation lies in a mapping madvised MADV_HUGEPAGE (VmFlags
// "hg"), and where the kernel's THP setting allows huge pages, that mapping holds some
// (AnonHugePages > 0). Each ctest case is its own process, so the heap is as main finds it
// but for gtest's own allocations, which the function allows for (it works from the heap's
// current top). Under a sanitizer the function does nothing: the sanitizer's allocator is
// not glibc's heap.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "apps/huge_page_heap.h"

namespace cablefit::huge_page_heap_test {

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

std::string ThpSetting() {
  std::ifstream file("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string text;
  std::getline(file, text);
  return text;  // e.g. "always [madvise] never"
}

TEST(HugePageHeap, AFreshAllocationLiesInAMadvisedMappingOfHugePages) {
  if (UnderASanitizer()) GTEST_SKIP() << "the sanitizer's allocator: the function does nothing";
  unsetenv("CABLEFIT_HUGE_PAGES");
  app::BackTheHeapWithHugePages();
  constexpr std::size_t kSize = std::size_t{3} << 20;  // spans at least one 2 MiB extent
  auto* block = static_cast<unsigned char*>(std::malloc(kSize));
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kSize);
  const Mapping mapping = MappingOf(block);
  ASSERT_TRUE(mapping.found) << "no mapping in /proc/self/smaps holds the allocation";
  EXPECT_NE(mapping.vm_flags.find(" hg "), std::string::npos)
      << "the heap's mapping is not madvised MADV_HUGEPAGE; VmFlags:" << mapping.vm_flags;
  if (ThpSetting().find("[never]") == std::string::npos) {
    EXPECT_GT(mapping.anon_huge_kb, 0) << "THP is '" << ThpSetting() << "' but the mapping has no huge pages";
  }
  std::free(block);
}

}  // namespace cablefit::huge_page_heap_test
