add_executable(cablefit cablefit_main.cc)
target_link_libraries(cablefit PRIVATE cablefit_fit cablefit_sim CLI11::CLI11)
