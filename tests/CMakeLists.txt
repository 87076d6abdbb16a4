# The GTest suite. scripts/test.sh runs everything in the Release build; the sanitizer
# build is configured with CABLEFIT_SLOW_TESTS=OFF, which leaves the slow ones out of the
# build altogether (they are also its slowest to compile), and so are the NUMERIC groups
# (below).
option(CABLEFIT_SLOW_TESTS "Build and run the slow tests (multi-second fits, the browser test)" ON)
if(CABLEFIT_SANITIZE)
  set(sharded_default ON)
else()
  set(sharded_default OFF)
endif()
option(CABLEFIT_SHARDED_TESTS "Run each test group as a few gtest shards instead of a process per case" ${sharded_default})
# Test files per unity translation unit; 0: a group's files in one (a test file is mostly the
# parse of gtest, Eigen and the project's headers: batches of 3 cost the Release tree 169
# job-seconds of test compile, one per group 139, docs/performance.md).
set(CABLEFIT_TEST_UNITY_BATCH 0 CACHE STRING "Test files per unity translation unit (0: all of a group's)")
find_package(GTest REQUIRED)
include(GoogleTest)

# Tests find data and shared references by absolute path, never the working directory.
set(CABLEFIT_TEST_DEFINES
  CABLEFIT_SOURCE_DIR="${CABLEFIT_SOURCE_DIR}"
  CABLEFIT_BINARY_DIR="${PROJECT_BINARY_DIR}")
if(CABLEFIT_SANITIZE)
  list(APPEND CABLEFIT_TEST_DEFINES CABLEFIT_SANITIZED_TESTS=1)
else()
  list(APPEND CABLEFIT_TEST_DEFINES CABLEFIT_SANITIZED_TESTS=0)
endif()

# A test file holds test logic; the numerics it exercises are the libraries', compiled at
# the tree's level. In Release the NUMERIC groups compile at -O1 (a quarter less build
# time than -O3: measured at -O3 and -O1, jet_test compiled in 17.9 and 13.2 s and ran in
# 1.02 and 1.22 s, dynamics_test 9.4 and 6.9 s and 1.85 s both, its heavy numerics running
# in the libraries). The other groups compile at -Og, 20% less than -O1 (fit_unit_test
# 13.1 -> 10.5 s, binary_test 6.9 -> 5.6 s; -O0 saves less, 11.7 s), and the Release
# suite's time did not move (63.6 and 64.3 s against 63-64 s at -O1). In the sanitizer
# tree they compile at -O0, which halves clang's time there (binary_test 24.4 -> 10.9 s,
# reports_test 23.0 -> 9.6 s, integrators_test 23 -> 8.7 s: the optimiser and code
# generation of instrumented gtest bodies; integrators_test then runs in under a second
# instead of 0.10 s, at its group below). The -O0 objects would lend the kernel their -O0 copies of the inline functions
# they share with it (a fit test 13 -> 24 s, docs/performance.md): each group loads its
# kernel libraries first (cablefit_kernel_copies_first, ../CMakeLists.txt).
if(CABLEFIT_SANITIZE)
  set(CABLEFIT_TEST_OPT -O0)
else()
  set(CABLEFIT_TEST_OPT -Og)
endif()
# The NUMERIC groups' level in a tree without the sanitizers (above; the sanitizer tree does
# not build them).
set(CABLEFIT_TEST_NUMERIC_OPT -O1)

# Helpers compiled once for every test (the template-heavy ones: tests/eigenvalues.h), at
# -O1 in both trees: numerics, which -O0 would make several times slower under ASan (at -O0
# two SpectralMesh eigenvalue tests took 2.0 s each instead of 0.07 s, for 5 s less compile).
add_library(cablefit_test_support STATIC eigenvalues.cc)
cablefit_numeric_sources(eigenvalues.cc)  # Eigen's EigenSolver: kernel-like numerics (../CMakeLists.txt)
target_link_libraries(cablefit_test_support PUBLIC cablefit_sim)
target_compile_options(cablefit_test_support PRIVATE -O1)

# Test files are grouped into one executable per concern, each compiled as a unity build
# (CMake's UNITY_BUILD, CABLEFIT_TEST_UNITY_BATCH files per translation unit): a test file is mostly gtest,
# Eigen and the project's headers, which a unity batch parses and code-generates once, and
# eight executables link instead of thirty. Each file's helpers live in a namespace named
# after the file instead of an anonymous one, so that the files of one batch cannot
# collide. Tests are labelled with their group (`ctest -L '^binary_test$'`), the SLOW group
# (fits that take seconds in Release, minutes under the sanitizers) NAME_slow, so that
# `ctest -LE slow` leaves it out.
#
# Each gtest case is a ctest test of its own (gtest_discover_tests), except with
# CABLEFIT_SHARDED_TESTS, the sanitizer tree's default: there a group runs as SHARDS
# processes, gtest's own sharding (GTEST_TOTAL_SHARDS, GTEST_SHARD_INDEX: case i in shard
# i mod SHARDS). An instrumented process costs ~0.07 s to start and to leak-check at exit,
# more than half of a typical case there: 544 processes summed to 165 s, the same cases
# in one process per group to 109 s of CPU (docs/performance.md). The Release tree keeps
# one process per case, so that no case passes there only because another ran before it.
#
# cablefit_test_group(NAME FILES f... [LIBS l...] [SLOW] [NUMERIC] [COST c] [SHARDS n] [DEPENDS t...])
function(cablefit_test_group name)
  cmake_parse_arguments(G "SLOW;NUMERIC" "COST;SHARDS" "FILES;LIBS;DEPENDS" ${ARGN})
  set(label ${name})
  if(G_NUMERIC AND CABLEFIT_SANITIZE)
    return()
  endif()
  if(G_SLOW)
    if(NOT CABLEFIT_SLOW_TESTS)
      return()
    endif()
    set(label ${name}_slow)
  endif()
  list(TRANSFORM G_FILES APPEND .cc)
  add_executable(${name} ${G_FILES})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${CABLEFIT_TEST_UNITY_BATCH})
  target_link_libraries(${name} PRIVATE cablefit_sim cablefit_test_support GTest::gtest_main ${G_LIBS})
  if(G_NUMERIC)
    target_compile_options(${name} PRIVATE ${CABLEFIT_TEST_NUMERIC_OPT})
  else()
    target_compile_options(${name} PRIVATE ${CABLEFIT_TEST_OPT})
  endif()
  set(kernel cablefit_sim)
  if(cablefit_fit IN_LIST G_LIBS)
    list(APPEND kernel cablefit_fit)
  endif()
  cablefit_kernel_copies_first(${name} ${kernel})
  target_compile_definitions(${name} PRIVATE ${CABLEFIT_TEST_DEFINES})
  if(G_DEPENDS)
    add_dependencies(${name} ${G_DEPENDS})
  endif()
  # The groups whose tests run whole fits in subprocesses start first (COST: ctest -j runs
  # the costliest first until it has measured them), so that no long test starts last.
  if(NOT G_COST)
    set(G_COST 1)
  endif()
  if(NOT CABLEFIT_SHARDED_TESTS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label} COST ${G_COST})
    return()
  endif()
  if(NOT G_SHARDS)
    set(G_SHARDS 1)
  endif()
  foreach(shard RANGE 1 ${G_SHARDS})
    math(EXPR index "${shard} - 1")
    set(test_name ${name}/shard_${shard}_of_${G_SHARDS})
    add_test(NAME ${test_name} COMMAND ${name})
    set_tests_properties(${test_name} PROPERTIES LABELS ${label} COST ${G_COST}
      ENVIRONMENT "GTEST_TOTAL_SHARDS=${G_SHARDS};GTEST_SHARD_INDEX=${index}")
  endforeach()
endfunction()

# The discretisation, statics, spectral elements (K = 1 against the replaced kernel), the
# state layout, the anchored end, small-amplitude modes.
cablefit_test_group(kernel_test FILES collocation_test statics_test sem_test modes_test seabed_test SHARDS 3)
# At -O0 with the whole of UBSan in the sanitizer tree: the kernel's reduced set
# (../CMakeLists.txt) is for the inlining the other checks block, which -O0 does not do
# (8.7 s to compile and 0.54 s to run with the reduced set, 10.5 s and 0.90 s without).
cablefit_test_group(integrators_test FILES integrators_test integrator_limits_test LIBS Ceres::ceres)
# The two that instantiate the kernel and the integrators on their own scalars (NUMERIC:
# in the Release tree only). They verify numerics, orders of convergence and
# derivatives against differences; the same templates run under the sanitizers through
# the libraries' instantiations in every simulate and fit test, and these two were a
# tenth of the sanitizer tree's compile time.
cablefit_test_group(dynamics_test FILES dynamics_test lindahl_test NUMERIC)
cablefit_test_group(jet_test FILES jet_test LIBS Ceres::ceres NUMERIC)
# The case-file, experiment-file and CSV readers: bundled files, CSV forms, bad inputs,
# and the reader bugs found while fuzzing (fuzz/, docs/reliability.md) on their inputs.
cablefit_test_group(readers_test
  FILES case_file_test case_file_errors_test case_checks_test experiment_test history_csv_test experiment_errors_test fuzz_regression_test
  LIBS cablefit_fit)
# The fit's active set and time-shift bounds, Student's t and the intervals, the numeric
# Jacobian, one model path (fit.h5 holds the fitted model's numbers), fit.json round trips,
# the goodness-of-fit checks, campaigns in process.
cablefit_test_group(fit_unit_test
  FILES fit_numeric_test fit_bounds_test student_t_test model_path_test fit_json_test goodness_of_fit_test time_shift_scan_test
        multi_start_test campaign_test identifiability_check_test steady_state_test
  LIBS cablefit_fit cablefit_campaign nlohmann_json::nlohmann_json COST 100 SHARDS 6)
cablefit_test_group(fit_test FILES fit_test fit_synthetic_test fit_coverage_test clock_offset_test multi_start_fit_test
  LIBS cablefit_fit nlohmann_json::nlohmann_json SLOW COST 200)
# The validation metrics one by one, CompareHistories, the handbook, the report, the
# bundled reference histories.
cablefit_test_group(reports_test
  FILES metrics_test record_gaps_test compare_histories_test handbook_test report_test reference_data_test svg_compact_test verdict_test
  LIBS cablefit_metrics cablefit_handbook cablefit_reports nlohmann_json::nlohmann_json SHARDS 2)
# The cablefit binary: its command line (cli_test), the result files (result_files_test),
# docs/bad-inputs.md entry by entry (bad_inputs_test), SIGKILL and SIGINT while simulate and
# fit run (crash_safety_test), bit-identical outputs and input digests in every output
# (provenance_test, tests/h5_digest.py).
cablefit_test_group(binary_test
  FILES cli_test result_files_test bad_inputs_test crash_safety_test provenance_test
  LIBS nlohmann_json::nlohmann_json COST 100 SHARDS 10 DEPENDS cablefit)
# The heap on huge pages (apps/huge_page_heap.h), in a process of its own whose main calls
# it first, as cablefit's does; 77 where the machine cannot give huge pages.
add_executable(huge_page_heap_check huge_page_heap_check.cc)
target_link_libraries(huge_page_heap_check PRIVATE cablefit_huge_page_heap)
add_test(NAME huge_page_heap COMMAND huge_page_heap_check)
set_tests_properties(huge_page_heap PROPERTIES SKIP_RETURN_CODE 77 LABELS binary_test)
# The report end to end: validate one bundled experiment, check metrics.json against its
# schema and open index.html in headless Chromium (tests/report_browser_check.py).
if(CABLEFIT_SLOW_TESTS)
  add_test(NAME report_browser
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_check.py
      --cablefit $<TARGET_FILE:cablefit> --source ${CABLEFIT_SOURCE_DIR} --out ${PROJECT_BINARY_DIR}/report_browser_out)
  set_tests_properties(report_browser PROPERTIES LABELS report_browser_slow TIMEOUT 600)
endif()
# docs/tutorial.md as written: every command in order, and the lines it says they print
# (tests/tutorial_check.py). Release only: it fits twice and writes three reports.
if(CABLEFIT_SLOW_TESTS)
  add_test(NAME tutorial
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tutorial_check.py
      --cablefit $<TARGET_FILE:cablefit> --source ${CABLEFIT_SOURCE_DIR})
  set_tests_properties(tutorial PROPERTIES TIMEOUT 300)
endif()
# Campaigns on a real scheduler: the bundled campaign as a loop, with GNU parallel and as a
# Slurm job array on a single-node Slurm the script starts (munged, slurmctld, slurmd as
# root), the three merges byte for byte, and a SIGKILLed task resubmitted
# (tests/campaign_slurm_test.sh). It fails, not skips, where Slurm cannot start.
if(CABLEFIT_SLOW_TESTS)
  add_test(NAME campaign_slurm
    COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_slurm_test.sh $<TARGET_FILE:cablefit> ${CABLEFIT_SOURCE_DIR}
      ${PROJECT_BINARY_DIR}/campaign_slurm_out)
  set_tests_properties(campaign_slurm PROPERTIES LABELS campaign_slurm_slow TIMEOUT 300 COST 150)
endif()
