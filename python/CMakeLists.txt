# The fowtccd Python module (docs/python.md): built with the rest when the
# Python 3 headers (python3-dev) and pybind11 (pybind11-dev) are found,
# skipped with a message otherwise. Output: <build>/python/fowtccd*.so.
# Debian's python3 (its python3-dev headers, its numpy) unless
# -DPython3_EXECUTABLE=... names another.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "fowtccd Python module: skipped (needs the Python 3 headers and pybind11: "
                 "apt-get install python3-dev pybind11-dev)")
  return()
endif()
message(STATUS "fowtccd Python module: building with Python ${Python3_VERSION}, "
               "pybind11 ${pybind11_VERSION}")

# The module is a shared object over the static core libraries: they are
# compiled position independent (the CLI links the same objects).
get_property(fowtccd_layers GLOBAL PROPERTY FOWTCCD_LAYERS)
foreach(layer IN LISTS fowtccd_layers)
  set_property(TARGET fowtccd_${layer} PROPERTY POSITION_INDEPENDENT_CODE ON)
endforeach()
set_property(TARGET fowtccd_version PROPERTY POSITION_INDEPENDENT_CODE ON)

# sweep and optimize are the CLI's commands themselves, compiled in with
# the flags they read (apps/fowtccd/cli_common.cc).
pybind11_add_module(fowtccd_python MODULE NO_EXTRAS
  module.cc py_common.cc py_evaluate.cc py_solve.cc py_outer.cc
  ${PROJECT_SOURCE_DIR}/apps/fowtccd/cli_common.cc
  ${PROJECT_SOURCE_DIR}/apps/fowtccd/command_sweep.cc
  ${PROJECT_SOURCE_DIR}/apps/fowtccd/command_optimize.cc)
set_target_properties(fowtccd_python PROPERTIES
  OUTPUT_NAME fowtccd
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(fowtccd_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fowtccd_python PRIVATE fowtccd_apps_common fowtccd_apps_mpi fowtccd_core fowtccd_version
                      gflags nlohmann_json::nlohmann_json)

# Installed into the prefix's Python path (Debian's dist-packages layout):
# PYTHONPATH=<prefix>/lib/python3/dist-packages.
set(FOWTCCD_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "where cmake --install puts the fowtccd Python module, relative to the prefix")
install(TARGETS fowtccd_python LIBRARY DESTINATION ${FOWTCCD_PYTHON_INSTALL_DIR})

# The module's tests, with Debian's python3 (unittest), beside the CLI they
# compare with.
if(BUILD_TESTING)
  add_test(NAME python_module_test
           COMMAND ${Python3_EXECUTABLE} -m unittest -v fowtccd_module_test
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_module_test PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};FOWTCCD_CLI=$<TARGET_FILE:fowtccd>"
    TIMEOUT 900)
endif()
