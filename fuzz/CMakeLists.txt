# libFuzzer targets for the three input readers (docs/reliability.md, "Fuzzing"); built
# only with -DCABLEFIT_FUZZ=ON in the clang sanitizer tree (top-level CMakeLists.txt:
# ASan and UBSan everywhere, libFuzzer's coverage on the readers and these targets).
# scripts/fuzz.sh configures, builds and runs them. Each target finds the repository's
# data through CABLEFIT_SOURCE_DIR.
function(cablefit_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_definitions(${name} PRIVATE CABLEFIT_SOURCE_DIR="${CABLEFIT_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  cablefit_fuzz_coverage(${name})
endfunction()

cablefit_fuzzer(fuzz_case_file cablefit_case)
cablefit_fuzzer(fuzz_experiment_file cablefit_experiment)
cablefit_fuzzer(fuzz_history_csv cablefit_experiment)
