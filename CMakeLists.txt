# cablefit: calibration and validation of underwater-cable models against tank tests.
cmake_minimum_required(VERSION 3.25)
project(cablefit VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CABLEFIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CABLEFIT_BUILD_TESTS "Build the GTest suite" ON)
option(CABLEFIT_BUILD_BENCH "Build the benchmarks" ON)
# libFuzzer targets for the three input readers (fuzz/, docs/reliability.md "Fuzzing"):
# Clang only, in the sanitizer tree (the option turns CABLEFIT_SANITIZE on), so that one
# build serves the sanitized tests and the fuzzers (scripts/sanitizer-tree.sh). Only the
# readers (cablefit_case, cablefit_experiment) and the targets carry libFuzzer's coverage
# instrumentation (cablefit_fuzz_coverage); scripts/fuzz.sh drives them.
option(CABLEFIT_FUZZ "Also build the libFuzzer targets in fuzz/ (Clang; implies CABLEFIT_SANITIZE)" OFF)

add_compile_options(-Wall -Wextra)
if(CABLEFIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CABLEFIT_FUZZ needs Clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                        "configure with CC=clang CXX=clang++ (scripts/sanitizer-tree.sh does)")
  endif()
  set(CABLEFIT_SANITIZE ON)
endif()
if(CABLEFIT_SANITIZE)
  # -O1 -g1, the usual level for ASan: half the build time of -O3 on the Jet-heavy
  # sources, line numbers in reports (they come after, so they override the build type's).
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
  # The numerical kernel's translation units (the simulator on double and on Jets, the
  # integrators, the statics, the fit's Jet passes, the dense eigen- and least-squares
  # solvers; cablefit_numeric_sources) leave out
  # five UBSan checks that ASan or Eigen's own assertions already cover there: alignment
  # and null (Eigen asserts its alignment; a null dereference is a SEGV that ASan
  # reports), object-size (ASan checks every access against the allocation), vptr (no
  # polymorphism in the kernel) and pointer-overflow. With them, every packet access of
  # a Jet's derivative vector is checked and clang stops inlining Eigen's evaluators: a
  # sanitized fit of the nylon reel-in took 26 s, without them 2.6 s (Release: 0.36 s);
  # the sanitized tests are mostly such fits. Everything else, the readers, the fuzz
  # targets, the outputs and the command line, keeps the whole of -fsanitize=undefined in
  # its own code, and the kernel keeps the arithmetic checks (signed overflow, shifts,
  # float-to-int casts, division by zero, bounds, bool and enum values). The inline
  # functions the kernel shares with the rest (Eigen's, the standard library's, where not
  # inlined) are the kernel's copies in every executable (cablefit_kernel_copies_first),
  # so there they carry the kernel's set of checks.
  set(CABLEFIT_NUMERIC_SANITIZE_OPTIONS -fno-sanitize=alignment,null,object-size,vptr,pointer-overflow)
endif()
# Marks sources (in the calling directory) as the numerical kernel: see above.
function(cablefit_numeric_sources)
  if(CABLEFIT_SANITIZE)
    set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                                PROPERTIES COMPILE_OPTIONS "${CABLEFIT_NUMERIC_SANITIZE_OPTIONS}")
  endif()
endfunction()
# Sources off the numerical hot path (reading and writing files, the command line, the
# report, campaigns) compile at -O1 in an optimised tree: 40% less compile time than -O3
# (campaign_merge.cc 13.0 -> 7.7 s, cablefit_main.cc 9.6 -> 6.1 s), and nothing measured
# runs in them (docs/performance.md). For files in a target with hot ones; a target
# that is cold as a whole says so with cablefit_cold_target (below). In the sanitizer
# tree these files stay at its -O1.
function(cablefit_cold_sources)
  if(NOT CABLEFIT_SANITIZE AND CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
    set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} PROPERTIES COMPILE_OPTIONS -O1)
  endif()
endfunction()
# The libraries that hold the numerical kernel and its hot paths (the simulator, the fit's
# cost functions and Jet passes).
set(CABLEFIT_KERNEL_LIBRARIES cablefit_sim cablefit_fit)
# Loads the named kernel libraries whole ahead of the target's own objects (the link flags
# precede the objects on the link line), so that their -O1 copies of shared inline
# functions are the ones kept (above). A no-op outside the sanitizer tree.
function(cablefit_kernel_copies_first target)
  if(NOT CABLEFIT_SANITIZE)
    return()
  endif()
  set(archives)
  foreach(lib IN LISTS ARGN)
    if(NOT lib IN_LIST CABLEFIT_KERNEL_LIBRARIES)
      message(FATAL_ERROR "cablefit_kernel_copies_first: ${lib} is not one of CABLEFIT_KERNEL_LIBRARIES")
    endif()
    list(APPEND archives $<TARGET_FILE:${lib}>)
  endforeach()
  target_link_options(${target} PRIVATE "LINKER:--whole-archive" ${archives} "LINKER:--no-whole-archive")
endfunction()
# One translation unit for a library's sources that share its own compile options: each
# file is mostly the parse and instantiation of the same Eigen, Ceres and project headers,
# which a unity source does once (by hand, GCC Release: fit/'s eleven such files 26.7 ->
# 8.2 s, src/'s eight 40.3 -> 24.4 s; docs/performance.md). Only the files named, and
# never one with per-source options (the cold and numeric sources above), so that no file
# compiles with other options than its own. CABLEFIT_LIBRARY_UNITY=OFF compiles them one
# by one (a check that each includes what it uses).
option(CABLEFIT_LIBRARY_UNITY "Compile the libraries' plain sources as unity translation units" ON)
function(cablefit_unity_group target group)
  if(NOT CABLEFIT_LIBRARY_UNITY)
    return()
  endif()
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} TARGET_DIRECTORY ${target}
                              PROPERTIES UNITY_GROUP ${group})
endfunction()
# A library or executable off the hot path as a whole (the command line, the report,
# campaigns, fit.json, the experiment readers): cablefit_cold_sources's -O1 set on the
# target, so that its files share one unity translation unit. In the sanitizer tree it
# compiles at -O0 instead, half of clang's -O1 time with the sanitizers (campaign_merge.cc
# 13.5 -> 6.3 s, cablefit_main.cc 11.6 -> 5.0 s) and ASan's most thorough level, unless
# SANITIZED_O1: the fuzzed readers, whose executions a second matter, and loops over whole
# histories (the metrics, 1.6-2.8 times slower at -O0). An -O0 object carries -O0 copies of
# the Eigen and standard-library inline functions it shares with the kernel, and the
# linker keeps the first copy it meets: every executable with such objects loads its
# kernel libraries first (cablefit_kernel_copies_first). A file of the target that sets
# its own options (below, in its directory) compiles apart with them.
function(cablefit_cold_target target)
  cmake_parse_arguments(C "SANITIZED_O1" "" "" ${ARGN})
  if(CABLEFIT_SANITIZE)
    if(NOT C_SANITIZED_O1)
      target_compile_options(${target} PRIVATE -O0)
    endif()
  elseif(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
    target_compile_options(${target} PRIVATE -O1)
  endif()
  if(CABLEFIT_LIBRARY_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE BATCH UNITY_BUILD_BATCH_SIZE 0)
  endif()
endfunction()
# In the sanitizer tree, files of an -O0 cold target that loop over whole histories, at
# the tree's -O1 (see cablefit_cold_target).
function(cablefit_sanitized_at_O1)
  if(CABLEFIT_SANITIZE)
    set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} PROPERTIES COMPILE_OPTIONS -O1)
  endif()
endfunction()
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # The sources silence GCC-only warnings (-Wstringop-truncation) that Clang does not know.
  add_compile_options(-Wno-unknown-warning-option)
endif()
# Coverage instrumentation for libFuzzer on one target's own sources (the readers and the
# fuzz targets); a no-op without CABLEFIT_FUZZ. The sanitizer runtime provides the hooks,
# so the tests linking an instrumented reader run as before.
function(cablefit_fuzz_coverage target)
  if(CABLEFIT_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

# Version and commit, recorded in every output file: generated now and refreshed at every
# build (cmake/version.cmake), so a build tree reused across commits records the right one.
set(CABLEFIT_VERSION_ARGS
  -DVERSION_IN=${PROJECT_SOURCE_DIR}/src/version.h.in
  -DVERSION_OUT=${PROJECT_BINARY_DIR}/generated/src/version.h
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DPROJECT_VERSION=${PROJECT_VERSION}
  -DPROJECT_SOURCE_DIR=${PROJECT_SOURCE_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} ${CABLEFIT_VERSION_ARGS} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake)
add_custom_target(cablefit_version
  COMMAND ${CMAKE_COMMAND} ${CABLEFIT_VERSION_ARGS} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/src/version.h
  COMMENT "cablefit: version and git commit"
  VERBATIM)

set(CABLEFIT_SOURCE_DIR ${PROJECT_SOURCE_DIR})
add_subdirectory(src)
add_subdirectory(fit)
add_subdirectory(campaign)
add_subdirectory(reports)
add_subdirectory(apps)
if(CABLEFIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CABLEFIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CABLEFIT_FUZZ)
  add_subdirectory(fuzz)
endif()
