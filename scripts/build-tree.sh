#!/usr/bin/env bash
# Builds a configured tree: bash scripts/build-tree.sh DIR [cmake --build ARGS...]
# The compilers and the linker run with glibc's malloc on transparent huge pages
# (GLIBC_TUNABLES glibc.malloc.hugetlb=1; glibc 2.35 and later, older ones ignore it; a
# value of the caller's own comes after it and wins). Where THP is `madvise`, as on this
# machine kind, a compiler's heap is otherwise faulted in 4 KiB at a time, at ~8 us a
# fault here: clang's 168 000 faults for one test unit became 28 000 and the sanitizer
# tree built in 99 s instead of 114 s; GCC allocates its own pages and gains ~4% (the
# linker's), docs/performance.md. Only the build runs so (there the test executables are
# run only to list their cases, gtest_discover_tests): the tests see the environment as
# it was (tests/huge_page_heap_check.cc checks cablefit's own huge-page heap).
set -euo pipefail
if [[ $# -lt 1 ]]; then
  echo "usage: bash scripts/build-tree.sh DIR [cmake --build ARGS...]" >&2
  exit 2
fi
build="$1"
shift
GLIBC_TUNABLES="glibc.malloc.hugetlb=1${GLIBC_TUNABLES:+:$GLIBC_TUNABLES}" exec cmake --build "$build" "$@"
