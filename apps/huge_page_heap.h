// The process heap on transparent huge pages. On the VMs this project runs on, every first
// touch of a 4 KiB page costs about 8 us (the guest's fault and the host's behind it): a
// short `cablefit simulate` took ~370 of its ~560 page faults in the heap, HDF5's 512 KiB
// metadata-cache table and the output buffers, about 3 ms of a 15 ms process. A 2 MiB huge
// page is one fault of about 50 us. See docs/performance.md, "Session thirteen".
#pragma once

namespace cablefit::app {

// Moves the main heap's top to a 2 MiB boundary, reserves 30 MiB above it for the heap to
// grow into and asks the kernel (madvise MADV_HUGEPAGE) to back that range with huge pages;
// allocations up to 32 MiB then come from the heap rather than from their own mappings,
// and up to 64 MiB of freed top stays with each arena. Call it first in main, before the
// heap is in use. It does nothing where it cannot apply: not glibc on Linux, under a
// sanitizer (its own allocator), with malloc's perturbation on, or with the environment
// variable CABLEFIT_HUGE_PAGES=0 (or off, false, no: for timing the difference; another
// value than those or 1, on, true, yes gets a warning if `warn`). Where the heap is not as it
// expects, it gives up and sets glibc's initial thresholds again. The kernel's THP
// setting decides the rest ("never" leaves 4 KiB pages).
void BackTheHeapWithHugePages(bool warn = true);

}  // namespace cablefit::app
