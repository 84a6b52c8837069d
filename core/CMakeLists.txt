# One library per folder, lowest first; each names only the layers it
# includes directly (cmake/FowtccdLayers.cmake checks that at build time).

fowtccd_add_layer(util DIR core/util
  SOURCES util/error.cc util/staged_output.cc util/paths.cc util/text.cc util/clock.cc
          util/folder_lock.cc)
target_compile_definitions(fowtccd_util PRIVATE
  FOWTCCD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fowtccd_util PRIVATE ${CMAKE_DL_LIBS})  # dladdr (paths.cc)

fowtccd_add_layer(config DIR core/config
  SOURCES config/yaml_section.cc config/study_config.cc config/peak_shaving_table.cc config/capital_cost_table.cc config/table_row.cc config/canonical_settings.cc
  PRIVATE util)
target_link_libraries(fowtccd_config PRIVATE yaml-cpp)

fowtccd_add_layer(model DIR core/model
  SOURCES model/rotor_performance.cc model/platform.cc model/fowt_model.cc
          model/trim.cc
  PUBLIC config
  PRIVATE util)
target_link_libraries(fowtccd_model PUBLIC Eigen3::Eigen PRIVATE Ceres::ceres)

fowtccd_add_layer(linear DIR core/linear
  SOURCES linear/linear_model_set.cc linear/linearize.cc linear/model_database.cc
          linear/torque_feedback.cc
  PUBLIC model
  PRIVATE util)
target_link_libraries(fowtccd_linear
  PUBLIC Eigen3::Eigen
  PRIVATE Ceres::ceres nlohmann_json::nlohmann_json Threads::Threads)

fowtccd_add_layer(io DIR core/io
  SOURCES io/openfast_lin.cc io/openfast_units.cc io/matlab_lpv.cc
  PUBLIC linear
  PRIVATE model util)
# PUBLIC: io/matio_util.h (used by the wind readers) includes <matio.h>.
target_link_libraries(fowtccd_io PUBLIC Eigen3::Eigen PkgConfig::MATIO)

fowtccd_add_layer(lpv DIR core/lpv
  SOURCES lpv/pchip.cc lpv/lpv_model.cc lpv/plant_grid.cc
          lpv/frequency_response.cc lpv/validation.cc
  PUBLIC linear model
  PRIVATE util)
target_link_libraries(fowtccd_lpv PUBLIC Eigen3::Eigen)

fowtccd_add_layer(wind DIR core/wind
  SOURCES wind/wind_series.cc wind/turbulence.cc
  PUBLIC config
  PRIVATE io util)
target_link_libraries(fowtccd_wind PUBLIC Eigen3::Eigen)

fowtccd_add_layer(ocp DIR core/ocp
  SOURCES ocp/ocp_problem.cc ocp/ocp_solution.cc ocp/ipopt_solver.cc
          ocp/ceres_solver.cc ocp/kkt_newton.cc ocp/banded_lu.cc
          ocp/banded_cholesky.cc ocp/infeasibility_certificate.cc
  PUBLIC config lpv wind
  PRIVATE util)
target_link_libraries(fowtccd_ocp
  PUBLIC Eigen3::Eigen
  PRIVATE Ceres::ceres LAPACK::LAPACK PkgConfig::IPOPT)

fowtccd_add_layer(replay DIR core/replay
  SOURCES replay/replay.cc
  PUBLIC model ocp wind
  PRIVATE util)
target_link_libraries(fowtccd_replay PUBLIC Eigen3::Eigen)

fowtccd_add_layer(economics DIR core/economics
  SOURCES economics/weibull.cc economics/aep.cc economics/capital_cost.cc
          economics/lcoe.cc
  PUBLIC config
  PRIVATE model util)

fowtccd_add_layer(outer DIR core/outer
  SOURCES outer/plant_evaluation.cc outer/results_store.cc
          outer/sweep.cc outer/warm_starts.cc outer/progress.cc outer/optimizer.cc
          outer/internal/optimizer_steps.cc outer/outer_loop_policy.cc
          outer/plant_problem.cc
  PUBLIC config economics ocp wind
  PRIVATE linear lpv model replay util surrogate)
target_link_libraries(fowtccd_outer PRIVATE Threads::Threads SQLite::SQLite3)

# All of core, for the apps and the tests.
add_library(fowtccd_core INTERFACE)
target_link_libraries(fowtccd_core INTERFACE
  fowtccd_util fowtccd_config fowtccd_model fowtccd_linear fowtccd_io
  fowtccd_lpv fowtccd_wind fowtccd_ocp fowtccd_replay fowtccd_economics fowtccd_outer)
