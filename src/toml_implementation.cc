// toml++'s parser, compiled once into cablefit (TOML_IMPLEMENTATION) instead of linked from
// Debian's libtomlplusplus.so: that shared library needs the shared libstdc++, and the two
// cost the light `cablefit` executable ~2 ms of every process's start-up (dynamic loading
// and relocation; docs/performance.md, issue 16). Every other file includes toml++ with
// TOML_HEADER_ONLY=0 (the cablefit_toml target's definition), as declarations only.
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
