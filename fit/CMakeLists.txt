# cablefit_experiment: the readers of experiment files and measured histories
# (experiment.cc, history_csv.cc) on their own, without Ceres, so that the fuzzers
# (fuzz/, CABLEFIT_FUZZ) build and cover only what they fuzz.
add_library(cablefit_experiment history_csv.cc experiment.cc)
target_include_directories(cablefit_experiment PUBLIC ${CABLEFIT_SOURCE_DIR})
target_link_libraries(cablefit_experiment PUBLIC cablefit_case PRIVATE cablefit_toml)
cablefit_fuzz_coverage(cablefit_experiment)

# cablefit_fit_record: fit.json read back, and its coefficients applied to a case (for
# `cablefit simulate --coefficients`), without Ceres, so that the light `cablefit` binary
# can link it (issue 11: simulate maps no library it does not use).
add_library(cablefit_fit_record fit_json.cc fitted_coefficients.cc)
target_include_directories(cablefit_fit_record PUBLIC ${CABLEFIT_SOURCE_DIR})
target_link_libraries(cablefit_fit_record PUBLIC cablefit_experiment cablefit_sim PRIVATE nlohmann_json::nlohmann_json)

# cablefit_fit: parameter identification; depends on the readers, the simulator library
# and Ceres.
add_library(cablefit_fit active_set.cc chi_square.cc cost_roughness.cc experiment_cost.cc fit.cc fit_output.cc fit_problem.cc goodness_of_fit.cc bootstrap.cc identifiability_check.cc local_solve.cc multi_start.cc profile_likelihood.cc
            numeric_experiment_cost.cc parameter_layout.cc sigma_estimate.cc steady_state_check.cc student_t.cc time_shift_scan.cc
            uncertainty.cc)
cablefit_numeric_sources(experiment_cost.cc uncertainty.cc)
# The fit's plain sources in one unit; not the Jet passes (experiment_cost.cc,
# uncertainty.cc: numeric, and a third of the library's compile time on their own).
cablefit_unity_group(cablefit_fit fit active_set.cc chi_square.cc cost_roughness.cc fit.cc fit_problem.cc goodness_of_fit.cc
                     local_solve.cc numeric_experiment_cost.cc sigma_estimate.cc student_t.cc time_shift_scan.cc)
target_include_directories(cablefit_fit PUBLIC ${CABLEFIT_SOURCE_DIR})
target_link_libraries(cablefit_fit PUBLIC cablefit_fit_record cablefit_experiment cablefit_sim Ceres::ceres PRIVATE cablefit_toml nlohmann_json::nlohmann_json)
# Off the hot path too (the simulations and their Jets are in experiment_cost.cc and src/):
# reading experiments and their CSVs, and the fit's orchestration (parameter layout,
# starts, profiles, bootstrap resampling, the identifiability check): 40% less compile
# time at -O1, and the buoy's fit with 4 starts and 40 replicates took 12.56 s before and
# after (docs/performance.md).
cablefit_cold_sources(fit_output.cc parameter_layout.cc identifiability_check.cc multi_start.cc profile_likelihood.cc bootstrap.cc
                      steady_state_check.cc)
# The same files as one unit where they carry no options of their own, the sanitizer tree
# (in Release their -O1 keeps CMake from grouping them).
cablefit_unity_group(cablefit_fit fit_orchestration fit_output.cc parameter_layout.cc identifiability_check.cc multi_start.cc
                     profile_likelihood.cc bootstrap.cc steady_state_check.cc)
cablefit_cold_target(cablefit_experiment SANITIZED_O1)
cablefit_cold_target(cablefit_fit_record)
