# cablefit_sim: the forward simulator. Never links or includes Ceres.
add_library(cablefit_sim
  collocation.cc
  schedules.cc
  cable_system.cc
  case_file.cc
  simulation.cc
  statics.cc
  initial_state.cc
  result_writer.cc
  atomic_file.cc
  summary.cc
)
target_include_directories(cablefit_sim PUBLIC ${CABLEFIT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(cablefit_sim
  PUBLIC Eigen3::Eigen
  PRIVATE tomlplusplus::tomlplusplus hdf5::hdf5 Threads::Threads)
