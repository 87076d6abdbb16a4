# cablefit_fit: parameter identification. Experiment files and measured histories
# (experiment.cc, history_csv.cc); depends on the simulator library and Ceres.
add_library(cablefit_fit history_csv.cc experiment.cc experiment_cost.cc fit.cc fit_output.cc
  numeric_experiment_cost.cc)
target_include_directories(cablefit_fit PUBLIC ${CABLEFIT_SOURCE_DIR})
target_link_libraries(cablefit_fit PUBLIC cablefit_sim Ceres::ceres PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
