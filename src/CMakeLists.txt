# Nettle for SHA-256 (src/sha256.h): provenance digests of every input file. Its static
# archive where Debian ships it (nettle-dev does), like HDF5's below: one shared library
# fewer for every process to load.
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
find_library(CABLEFIT_NETTLE_STATIC NAMES libnettle.a HINTS ${NETTLE_LIBRARY_DIRS})
if(CABLEFIT_NETTLE_STATIC)
  set(CABLEFIT_NETTLE ${CABLEFIT_NETTLE_STATIC})
else()
  set(CABLEFIT_NETTLE PkgConfig::NETTLE)
endif()

# cablefit_toml: toml++'s parser compiled in (src/toml_implementation.cc says why), with
# the package's headers; everything that reads TOML links this, not tomlplusplus::tomlplusplus.
add_library(cablefit_toml toml_implementation.cc)
target_compile_definitions(cablefit_toml PUBLIC TOML_HEADER_ONLY=0)
target_include_directories(cablefit_toml SYSTEM PUBLIC
  $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)

# cablefit_case: the case-file reader on its own (TOML with line and column in every
# message, its CSV tables, the inputs' SHA-256), so that the fuzzers (fuzz/,
# CABLEFIT_FUZZ) build and cover only what they fuzz.
add_library(cablefit_case case_file.cc case_checks.cc toml_section.cc value_range.cc sha256.cc)
target_include_directories(cablefit_case PUBLIC ${CABLEFIT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(cablefit_case
  PUBLIC Eigen3::Eigen cablefit_toml  # toml++: src/toml_section.h includes it
  PRIVATE ${CABLEFIT_NETTLE})
cablefit_fuzz_coverage(cablefit_case)

# cablefit_sim: the forward simulator. Never links or includes Ceres.
# Its numerics but the kernel's own file (statics, the initial state, the simulation
# drivers, the sampler, the mesh) as one unity unit, an object library so that the
# sanitizer tree can give them the kernel's options as a target (a file with options of
# its own is never grouped): by hand, GCC Release, these five and the three small inputs
# below (their own unit) took 40.3 s one by one and 24.4 s as one unit (docs/performance.md).
# cable_model.cc stays apart, compiled as it always was (the RHS's timing moves with its
# code's layout).
add_library(cablefit_sim_numerics OBJECT model_sampler.cc spectral_mesh.cc simulation.cc statics.cc initial_state.cc)
target_include_directories(cablefit_sim_numerics PUBLIC ${CABLEFIT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
add_dependencies(cablefit_sim_numerics cablefit_version)
target_link_libraries(cablefit_sim_numerics PUBLIC cablefit_case Threads::Threads)
if(CABLEFIT_SANITIZE)
  target_compile_options(cablefit_sim_numerics PRIVATE ${CABLEFIT_NUMERIC_SANITIZE_OPTIONS})
endif()
cablefit_unity_group(cablefit_sim_numerics simulator model_sampler.cc spectral_mesh.cc simulation.cc statics.cc initial_state.cc)
add_library(cablefit_sim
  $<TARGET_OBJECTS:cablefit_sim_numerics>
  collocation.cc
  cable_model.cc
  schedules.cc
  cable_system.cc
  result_writer.cc
  atomic_file.cc
  summary.cc
)
cablefit_numeric_sources(cable_model.cc)
cablefit_unity_group(cablefit_sim simulator_inputs collocation.cc schedules.cc cable_system.cc)
target_include_directories(cablefit_sim PUBLIC ${CABLEFIT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
add_dependencies(cablefit_sim cablefit_version)  # src/version.h, refreshed every build
target_link_libraries(cablefit_sim PUBLIC cablefit_case PRIVATE Threads::Threads)

# HDF5: Debian's shared libhdf5 links libcurl (for its S3 driver) and with it ~30 TLS and
# Kerberos libraries whose start-up costs 4.5 ms per process, a third of the nylon
# reel-in's time budget (docs/performance.md). The static archive, from the same package,
# pulls in only the objects we call, so no curl. Fall back to the shared one if absent.
option(CABLEFIT_STATIC_HDF5 "Link the static HDF5 archive (faster process start-up)" ON)
set(_hdf5_static "")
if(CABLEFIT_STATIC_HDF5)
  foreach(_dir IN LISTS HDF5_LIBRARY_DIRS HDF5_C_LIBRARY_DIRS)
    if(EXISTS "${_dir}/libhdf5.a")
      set(_hdf5_static "${_dir}/libhdf5.a")
    endif()
  endforeach()
  if(NOT _hdf5_static)
    foreach(_lib IN LISTS HDF5_C_LIBRARIES HDF5_LIBRARIES)
      get_filename_component(_dir "${_lib}" DIRECTORY)
      if(EXISTS "${_dir}/libhdf5.a")
        set(_hdf5_static "${_dir}/libhdf5.a")
      endif()
    endforeach()
  endif()
endif()
if(_hdf5_static)
  # Its compression filters' libraries static too where present (libsz needs libaec).
  find_library(CABLEFIT_SZ_LIBRARY_STATIC NAMES libsz.a sz)
  find_library(CABLEFIT_AEC_LIBRARY NAMES libaec.a aec)
  find_library(CABLEFIT_Z_LIBRARY NAMES libz.a z)
  target_include_directories(cablefit_sim PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(cablefit_sim PRIVATE ${_hdf5_static} ${CABLEFIT_SZ_LIBRARY_STATIC} ${CABLEFIT_AEC_LIBRARY}
    ${CABLEFIT_Z_LIBRARY} ${CMAKE_DL_LIBS} m)
  message(STATUS "cablefit: static HDF5 ${_hdf5_static}")
else()
  target_link_libraries(cablefit_sim PRIVATE hdf5::hdf5)
  message(STATUS "cablefit: shared HDF5")
endif()
cablefit_cold_sources(case_file.cc case_checks.cc toml_section.cc value_range.cc result_writer.cc atomic_file.cc summary.cc)
# toml++'s own code, not cablefit's, built as Debian built its shared library: optimised
# (-O1: it parses files of a few kB), without debug information and, in the sanitizer
# tree, without the sanitizers (it was not instrumented as a .so either; 11.7 -> ~4 s of
# that tree's build, docs/performance.md). No libstdc++ container annotations are on
# (_GLIBCXX_SANITIZE_VECTOR is not defined), so instrumented and plain code mix safely.
if(CABLEFIT_SANITIZE)
  set_source_files_properties(toml_implementation.cc PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all;-g0")
else()
  set_source_files_properties(toml_implementation.cc PROPERTIES COMPILE_OPTIONS "-O1;-g0")
endif()
