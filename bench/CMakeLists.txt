# Benchmarks print tables; they are run by hand (docs/performance.md), never by ctest.
find_package(benchmark REQUIRED)
add_executable(rhs_bench rhs_bench.cc)
target_link_libraries(rhs_bench PRIVATE cablefit_sim benchmark::benchmark Ceres::ceres)
target_compile_definitions(rhs_bench PRIVATE CABLEFIT_SOURCE_DIR="${CABLEFIT_SOURCE_DIR}")
# simulate_bench.py times the whole `cablefit simulate` process.
