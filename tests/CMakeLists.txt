include(GoogleTest)

set(FOWTCCD_TESTS
  config_test
  staged_output_test
  text_test
  rotor_performance_test
  platform_test
  fowt_model_test
  trim_test
  linearize_test
  model_database_test
  rbf_interpolator_test
  kriging_test
  expected_improvement_test
  cli_test
  openfast_lin_test
  pchip_test
  lpv_model_test
  matlab_lpv_test
  validation_test
  wind_test
  ocp_test
  replay_test
  banded_lu_test
  economics_test
  capital_cost_table_test
  infeasibility_certificate_test
  plant_evaluation_test
  reader_mutation_test
  results_store_test
  sweep_test
  optimizer_test
  plant_problem_test
  sweep_cli_test
  optimize_cli_test
  plant_message_test
  torque_feedback_test
)
foreach(t ${FOWTCCD_TESTS})
  add_executable(${t} ${t}.cc test_util.cc)
  target_link_libraries(${t} PRIVATE fowtccd_core fowtccd_surrogate Ceres::ceres
                        nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE
    FOWTCCD_CLI_PATH="$<TARGET_FILE:fowtccd>")
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
endforeach()
# The unit tests: every suite but those that run the CLI binaries (the
# sanitizer build of scripts/test-sanitizers.sh builds and runs these).
set(FOWTCCD_CLI_TESTS cli_test sweep_cli_test optimize_cli_test)
add_custom_target(unit_tests)
foreach(t ${FOWTCCD_TESTS})
  if(NOT t IN_LIST FOWTCCD_CLI_TESTS)
    add_dependencies(unit_tests ${t})
  endif()
endforeach()
add_dependencies(cli_test fowtccd)
# cli_test compares fowtccd --version with git describe of the source tree.
target_compile_definitions(cli_test PRIVATE
  FOWTCCD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FOWTCCD_PROJECT_VERSION="${PROJECT_VERSION}")
# config_test regenerates the shipped peak-shaving table with its tool.
add_dependencies(config_test make_peak_shaving_table)
target_compile_definitions(config_test PRIVATE
  FOWTCCD_PEAK_SHAVING_TOOL_PATH="$<TARGET_FILE:make_peak_shaving_table>")
# capital_cost_table_test regenerates the shipped cost table with its tool.
add_dependencies(capital_cost_table_test make_capital_cost_table)
target_compile_definitions(capital_cost_table_test PRIVATE
  FOWTCCD_CAPITAL_COST_TOOL_PATH="$<TARGET_FILE:make_capital_cost_table>")
target_link_libraries(capital_cost_table_test PRIVATE PkgConfig::MATIO)
add_dependencies(sweep_cli_test fowtccd)
add_dependencies(optimize_cli_test fowtccd)
target_link_libraries(sweep_cli_test PRIVATE SQLite::SQLite3)
target_link_libraries(optimize_cli_test PRIVATE SQLite::SQLite3)
target_link_libraries(matlab_lpv_test PRIVATE PkgConfig::MATIO)
target_link_libraries(plant_message_test PRIVATE fowtccd_apps_mpi)
target_link_libraries(torque_feedback_test PRIVATE fowtccd_apps_common)

# fowtccd sweep under mpirun, where an MPI launcher is installed (always
# with --allow-run-as-root --oversubscribe: CI runs as root on 2 cores).
if(MPIEXEC_EXECUTABLE)
  add_executable(mpi_sweep_test mpi_sweep_test.cc test_util.cc)
  target_link_libraries(mpi_sweep_test PRIVATE fowtccd_core nlohmann_json::nlohmann_json
                        SQLite::SQLite3 GTest::gtest GTest::gtest_main)
  target_compile_definitions(mpi_sweep_test PRIVATE
    FOWTCCD_CLI_PATH="$<TARGET_FILE:fowtccd>"
    FOWTCCD_MPIRUN_PATH="${MPIEXEC_EXECUTABLE}")
  add_dependencies(mpi_sweep_test fowtccd)
  gtest_discover_tests(mpi_sweep_test DISCOVERY_TIMEOUT 60)
else()
  message(STATUS "no mpirun found: mpi_sweep_test is not registered")
endif()

# The results store's kill -9 test runs this writer as a child process.
add_executable(store_writer store_writer_main.cc)
target_link_libraries(store_writer PRIVATE fowtccd_core)
target_link_libraries(results_store_test PRIVATE SQLite::SQLite3)
target_compile_definitions(results_store_test PRIVATE
  FOWTCCD_STORE_WRITER_PATH="$<TARGET_FILE:store_writer>")
add_dependencies(results_store_test store_writer)

# The include layering of core/, surrogate/ and apps/common/ (and that its
# check rejects upward includes).
add_test(NAME include_layering
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
          -DLAYERS_FILE=${PROJECT_BINARY_DIR}/fowtccd_layers.cmake
          -DCHECK=${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/include_layering
          -P ${CMAKE_CURRENT_SOURCE_DIR}/include_layering_test.cmake)
target_link_libraries(wind_test PRIVATE PkgConfig::MATIO)

# The sweep's maps (scripts/plot_sweep.py) need python3-matplotlib and
# python3-numpy, which Debian installs for its own /usr/bin/python3; the first
# python3 on PATH may be another interpreter without them, so take the first
# of the two that imports both (else the one on PATH, and the test fails
# naming the missing module).
if(NOT FOWTCCD_PYTHON3)
  find_program(FOWTCCD_PYTHON3_ON_PATH python3)
  foreach(candidate /usr/bin/python3 ${FOWTCCD_PYTHON3_ON_PATH})
    execute_process(COMMAND ${candidate} -c "import matplotlib, numpy"
                    RESULT_VARIABLE import_failed OUTPUT_QUIET ERROR_QUIET)
    if(NOT import_failed)
      set(FOWTCCD_PYTHON3 ${candidate} CACHE FILEPATH
          "python3 with matplotlib and numpy, for scripts/plot_sweep.py")
      break()
    endif()
  endforeach()
  if(NOT FOWTCCD_PYTHON3)
    message(WARNING "no python3 imports matplotlib and numpy "
                    "(scripts/install-deps.sh installs them); plot_sweep will fail")
    set(FOWTCCD_PYTHON3 python3)
  endif()
endif()
add_test(NAME plot_sweep
  COMMAND ${FOWTCCD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/plot_sweep_test.py
          ${FOWTCCD_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/plot_sweep.py
          ${CMAKE_CURRENT_BINARY_DIR}/plot_sweep)

# cmake --install into a temporary prefix that is then moved: the moved
# fowtccd runs evaluate (the build tree's LCOE) and trim from its own
# share/fowtccd (tests/install_test.sh).
add_test(NAME install_moved_prefix
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_COMMAND}
          ${PROJECT_BINARY_DIR} $<TARGET_FILE:fowtccd>)
set_tests_properties(install_moved_prefix PROPERTIES TIMEOUT 600)

# The version header's fallback (not a git checkout: the project version),
# and that an unchanged version leaves the header as it was.
add_test(NAME version_header
  COMMAND ${CMAKE_COMMAND} -DSCRIPT=${PROJECT_SOURCE_DIR}/cmake/write_version.cmake
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/version_header
          -P ${CMAKE_CURRENT_SOURCE_DIR}/version_header_test.cmake)
