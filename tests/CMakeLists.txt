# One GTest binary per test file; cablefit_test(NAME [LIBS...] [SLOW] [NUMERIC]) adds tests/NAME.cc.
# Each test is labelled with its binary's name, SLOW ones (fits that take seconds in
# Release, minutes under the sanitizers) with NAME_slow (`ctest -LE slow` leaves them out;
# one label each, as gtest_discover_tests cannot pass a list). scripts/test.sh runs
# everything in the Release build; the sanitizer build is configured with
# CABLEFIT_SLOW_TESTS=OFF, which leaves the slow ones out of the build altogether (they
# are also its slowest to compile).
option(CABLEFIT_SLOW_TESTS "Build and run the slow tests (multi-second fits, the browser test)" ON)
find_package(GTest REQUIRED)
include(GoogleTest)

# Tests find data and shared references by absolute path, never the working directory.
set(CABLEFIT_TEST_DEFINES
  CABLEFIT_SOURCE_DIR="${CABLEFIT_SOURCE_DIR}"
  CABLEFIT_BINARY_DIR="${PROJECT_BINARY_DIR}")


# A test file holds test logic; the numerics it exercises are the libraries', compiled at
# the tree's level (-O3, or -O1 under the sanitizers). So test files compile at -O1 in
# Release and -O0 under the sanitizers, which halves their build there; the files that
# instantiate heavy numerics themselves (the kernel on Jets, the integrators on the
# cable model) are marked NUMERIC and keep the tree's level.
if(CABLEFIT_SANITIZE)
  set(CABLEFIT_TEST_OPT -O0)
else()
  set(CABLEFIT_TEST_OPT -O1)
endif()

# Helpers compiled once for every test (the template-heavy ones: tests/eigenvalues.h), at
# -O1 in both trees: numerics, which -O0 would make several times slower under ASan.
add_library(cablefit_test_support STATIC eigenvalues.cc)
target_link_libraries(cablefit_test_support PUBLIC cablefit_sim)
target_compile_options(cablefit_test_support PRIVATE -O1)

set(CABLEFIT_LONG_TESTS crash_safety_test provenance_test cli_test bad_inputs_test fit_bounds_test student_t_test)

function(cablefit_test name)
  set(libraries ${ARGN})
  set(label ${name})
  if("SLOW" IN_LIST libraries)
    if(NOT CABLEFIT_SLOW_TESTS)
      return()
    endif()
    list(REMOVE_ITEM libraries SLOW)
    set(label ${name}_slow)
  endif()
  add_executable(${name} ${name}.cc)
  if("NUMERIC" IN_LIST libraries)
    list(REMOVE_ITEM libraries NUMERIC)
  else()
    target_compile_options(${name} PRIVATE ${CABLEFIT_TEST_OPT})
  endif()
  target_link_libraries(${name} PRIVATE cablefit_sim cablefit_test_support GTest::gtest_main ${libraries})
  target_compile_definitions(${name} PRIVATE ${CABLEFIT_TEST_DEFINES})
  # The files whose tests run whole fits in subprocesses start first (COST: ctest -j runs
  # the costliest first until it has measured them), so that no long test starts last.
  set(cost 1)
  if(name IN_LIST CABLEFIT_LONG_TESTS)
    set(cost 100)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label} COST ${cost})
endfunction()

cablefit_test(collocation_test)
cablefit_test(case_file_test)
cablefit_test(integrators_test Ceres::ceres)
cablefit_test(integrator_limits_test Ceres::ceres)
cablefit_test(statics_test)
# Spectral elements, the state layout, the anchored end; K = 1 against the replaced kernel.
cablefit_test(sem_test)
cablefit_test(modes_test)
cablefit_test(dynamics_test NUMERIC)
cablefit_test(jet_test Ceres::ceres NUMERIC)
cablefit_test(reference_data_test nlohmann_json::nlohmann_json)
# The cablefit binary (cli_test) and the result files it writes (result_files_test).
cablefit_test(cli_test nlohmann_json::nlohmann_json)
add_dependencies(cli_test cablefit)
cablefit_test(result_files_test nlohmann_json::nlohmann_json)
add_dependencies(result_files_test cablefit)
# The experiment-file and CSV readers: bundled files, CSV forms, bad inputs.
cablefit_test(experiment_test cablefit_fit)
cablefit_test(history_csv_test cablefit_fit)
cablefit_test(experiment_errors_test cablefit_fit)
cablefit_test(fit_test cablefit_fit SLOW)
cablefit_test(fit_numeric_test cablefit_fit)
cablefit_test(fit_synthetic_test cablefit_fit nlohmann_json::nlohmann_json SLOW)
# The validation metrics one by one, and CompareHistories, which combines them.
cablefit_test(metrics_test cablefit_metrics)
cablefit_test(compare_histories_test cablefit_metrics)
cablefit_test(handbook_test cablefit_handbook)
# The report end to end: validate one bundled experiment, check metrics.json against its
# schema and open index.html in headless Chromium (tests/report_browser_check.py).
if(CABLEFIT_SLOW_TESTS)
  add_test(NAME report_browser
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_check.py
      --cablefit $<TARGET_FILE:cablefit> --source ${CABLEFIT_SOURCE_DIR} --out ${PROJECT_BINARY_DIR}/report_browser_out)
  set_tests_properties(report_browser PROPERTIES LABELS report_browser_slow TIMEOUT 600)
endif()
cablefit_test(report_test cablefit_reports nlohmann_json::nlohmann_json)
# docs/bad-inputs.md, entry by entry, against the cablefit binary.
cablefit_test(bad_inputs_test nlohmann_json::nlohmann_json)
add_dependencies(bad_inputs_test cablefit)
# SIGKILL while simulate and fit write, SIGINT during a fit (tests/crash_safety_test.cc).
cablefit_test(crash_safety_test nlohmann_json::nlohmann_json)
add_dependencies(crash_safety_test cablefit)
# Bit-identical outputs across runs and thread counts; input digests, command line and
# version in every output (tests/provenance_test.cc, tests/h5_digest.py).
cablefit_test(provenance_test nlohmann_json::nlohmann_json)
add_dependencies(provenance_test cablefit)
# The reader bugs found while fuzzing (fuzz/, docs/reliability.md), on their minimised inputs.
cablefit_test(fuzz_regression_test cablefit_fit)
# The fit's active set and time-shift bounds; Student's t and the fit's intervals.
cablefit_test(fit_bounds_test cablefit_fit)
cablefit_test(student_t_test cablefit_fit)
# One model path: fit.h5 and the report's runs are the fitted model's numbers.
cablefit_test(model_path_test cablefit_fit)
# fit.json written by the fit and read back by fit/fit_json.h, field for field.
cablefit_test(fit_json_test cablefit_fit nlohmann_json::nlohmann_json)
