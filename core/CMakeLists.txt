add_library(fowtccd_core
  util/error.cc
  util/staged_output.cc
  util/paths.cc
  util/text.cc
  config/yaml_section.cc
  config/study_config.cc
  model/rotor_performance.cc
  model/platform.cc
  model/fowt_model.cc
  model/trim.cc
  linear/linearize.cc
  linear/model_database.cc
  lpv/linear_model_set.cc
  io/openfast_lin.cc
  io/openfast_units.cc
  io/matlab_lpv.cc
  lpv/pchip.cc
  lpv/lpv_model.cc
  lpv/plant_grid.cc
  lpv/frequency_response.cc
  lpv/validation.cc
  lpv/lpv_source.cc
  wind/wind_series.cc
  wind/turbulence.cc
  ocp/ocp_problem.cc
  ocp/ocp_solution.cc
  ocp/ipopt_solver.cc
  ocp/ceres_solver.cc
  ocp/kkt_newton.cc
  ocp/banded_lu.cc
)
target_include_directories(fowtccd_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fowtccd_core
  PUBLIC Eigen3::Eigen
  PRIVATE Ceres::ceres LAPACK::LAPACK yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
target_link_libraries(fowtccd_core PRIVATE PkgConfig::MATIO PkgConfig::IPOPT)
target_compile_definitions(fowtccd_core PUBLIC
  FOWTCCD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
