// toml++'s parser, compiled once into cablefit (TOML_IMPLEMENTATION) instead of linked from
// Debian's libtomlplusplus.so: that shared library needs the shared libstdc++, and the two
// cost the light `cablefit` executable ~2 ms of every process's start-up (dynamic loading
// and relocation; docs/performance.md, issue 16). Every other file includes toml++ with
// TOML_HEADER_ONLY=0 (the cablefit_toml target's definition), as declarations only.
//
// The parser's internal assertions are off in every build, as they were in Debian's
// library. One of them is false on a malformed table header such as `[[[1]]]`, `[[=` or
// `[%water]` (toml++ 3.3 calls parse_key() before checking the key's first character;
// upstream marzer/tomlplusplus#301). The parser's own check right after it gives the
// syntax error with its line and column. An active assertion would abort instead (the
// sanitizer tree has no NDEBUG: docs/reliability.md, F6). Under Clang with NDEBUG,
// TOML_ASSERT_ASSUME becomes __builtin_assume of a false condition, which is undefined
// behaviour. Without NDEBUG, TOML_ASSERT_ASSUME is TOML_ASSERT, which is defined here to
// do nothing.
#undef NDEBUG
#define TOML_ASSERT(expr) static_assert(true)
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
