# Source-string parsing and loading shared by the CLI, the bench and the
# validation report: rom | lin:DIR | mat:FILE -> LinearModelSet.
fowtccd_add_layer(apps_common DIR apps/common
  SOURCES common/lpv_source.cc
  PUBLIC config io linear lpv
  PRIVATE util)

# The processes of an MPI job as rank 0's pool of plant evaluators (the
# sweep, the optimizer), the plant messages; the only code with <mpi.h>.
fowtccd_add_layer(apps_mpi DIR apps/mpi
  SOURCES mpi/mpi_session.cc mpi/plant_message.cc mpi/plant_pool.cc mpi/distributed_sweep.cc
  PUBLIC outer
  PRIVATE util)
target_link_libraries(fowtccd_apps_mpi PRIVATE MPI::MPI_CXX Threads::Threads)

# fowtccd::Version(), git describe at build time (cmake/FowtccdVersion.cmake).
include(FowtccdVersion)

add_executable(fowtccd
  fowtccd/main.cc
  fowtccd/cli_common.cc
  fowtccd/command_trim.cc
  fowtccd/command_linearize.cc
  fowtccd/command_lpv.cc
  fowtccd/command_wind.cc
  fowtccd/command_solve.cc
  fowtccd/command_evaluate.cc
  fowtccd/command_sweep.cc
  fowtccd/command_optimize.cc)
target_link_libraries(fowtccd PRIVATE fowtccd_apps_common fowtccd_apps_mpi fowtccd_core gflags
                      nlohmann_json::nlohmann_json fowtccd_version)

add_executable(fowtccd_bench bench/fowtccd_bench.cc)
target_link_libraries(fowtccd_bench PRIVATE fowtccd_apps_common fowtccd_core gflags nlohmann_json::nlohmann_json)

add_executable(resample_rotor_table tools/resample_rotor_table.cc)
target_link_libraries(resample_rotor_table PRIVATE fowtccd_core gflags)

add_executable(validation_report tools/validation_report.cc)
target_link_libraries(validation_report PRIVATE fowtccd_apps_common fowtccd_core gflags)

add_executable(make_peak_shaving_table tools/make_peak_shaving_table.cc)
target_link_libraries(make_peak_shaving_table PRIVATE fowtccd_core gflags)

add_executable(make_capital_cost_table tools/make_capital_cost_table.cc)
target_link_libraries(make_capital_cost_table PRIVATE fowtccd_core gflags)
