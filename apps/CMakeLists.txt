add_executable(cablefit cablefit_main.cc command_line.cc interrupt.cc simulate_command.cc fit_command.cc
               report_command.cc report_builder.cc)
target_link_libraries(cablefit PRIVATE cablefit_fit cablefit_reports cablefit_handbook cablefit_sim
  CLI11::CLI11)
