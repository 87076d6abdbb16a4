#!/usr/bin/env bash
# Configures one build tree with Ninja: bash scripts/cmake-tree.sh DIR [CMAKE_ARGS...]
# (with CC/CXX from the environment). Ninja compiles a target's objects while the
# libraries it links are still building, which keeps both cores busy. A tree configured
# with another generator or compiler (earlier versions used Make, and GCC for
# build-asan/) cannot switch in place: its cache is removed and it is configured again.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$1"
shift
cache="$build/CMakeCache.txt"
if [[ -f "$cache" ]]; then
  want="$(command -v "${CXX:-c++}" || true)"
  have="$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$cache")"
  if ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$cache" ||
     [[ "$have" != "$want" && "$(readlink -f "$have")" != "$(readlink -f "$want")" ]]; then
    echo "cmake-tree: $build was configured with another generator or compiler; configuring it again"
    rm -rf "$cache" "$build/CMakeFiles"
  fi
fi
cmake -S "$root" -B "$build" -G Ninja "$@"
