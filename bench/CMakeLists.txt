# Benchmarks print tables; they are run by hand (docs/performance.md), never by ctest.
