# The command line. Two executables, so that `cablefit simulate` and `--version` load only
# what they use (docs/performance.md, "Start-up"):
#   cablefit-analysis  every subcommand in process (fit: Ceres; report: PLplot);
#   cablefit           the same parser; simulate, --help and --version here, and fit,
#                      report and validate by becoming cablefit-analysis (execv, same argv:
#                      apps/analysis_exec.cc), which is built with it.
# cablefit_cli: the parser and dispatch (the one file with CLI11) and simulate, compiled once.
# cablefit_huge_page_heap: the heap on huge pages, which main sets up first (its own library
# for its check, tests/huge_page_heap_check.cc).
add_library(cablefit_huge_page_heap STATIC huge_page_heap.cc)
target_include_directories(cablefit_huge_page_heap PUBLIC ${CABLEFIT_SOURCE_DIR})
add_library(cablefit_cli OBJECT cablefit_main.cc command_line.cc init_command.cc simulate_command.cc)
target_link_libraries(cablefit_cli PUBLIC cablefit_sim cablefit_fit_record cablefit_huge_page_heap CLI11::CLI11)

add_executable(cablefit-analysis campaign_command.cc check_command.cc coefficient_selection.cc fit_command.cc interrupt.cc report_command.cc report_builder.cc)
target_link_libraries(cablefit-analysis PRIVATE cablefit_cli cablefit_campaign cablefit_fit cablefit_reports cablefit_handbook cablefit_sim)

add_executable(cablefit analysis_exec.cc)
target_link_libraries(cablefit PRIVATE cablefit_cli cablefit_sim)
# The light executable links the C++ runtime statically: with toml++ compiled in
# (src/toml_implementation.cc) and HDF5 and nettle static, libc and libm are all it loads
# (docs/performance.md, issue 16). cablefit-analysis keeps the shared runtime Ceres needs;
# the sanitizer tree too (ASan replaces operator new, which a static libstdc++ also defines).
if(NOT CABLEFIT_SANITIZE)
  target_link_options(cablefit PRIVATE -static-libstdc++ -static-libgcc)
endif()
add_dependencies(cablefit cablefit-analysis)
cablefit_kernel_copies_first(cablefit-analysis cablefit_sim cablefit_fit)
cablefit_kernel_copies_first(cablefit cablefit_sim)
# The command line as a whole, simulate_command.cc and interrupt.cc included (they only
# parse and dispatch; the simulation and the fit run in the libraries).
cablefit_cold_target(cablefit_cli)
cablefit_cold_target(cablefit-analysis)
