cmake_minimum_required(VERSION 3.18)
project(fowtccd VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Every dependency comes from a Debian 12 package (scripts/install-deps.sh).
find_package(Ceres 2.1 REQUIRED)          # Jets for exact Jacobians; NLS solver
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)           # study configuration
find_package(nlohmann_json 3 REQUIRED)    # summaries and the model database
find_package(gflags REQUIRED)             # CLI flags (apps/ only)
find_package(Threads REQUIRED)
find_package(LAPACK REQUIRED)             # banded LU of the KKT matrix (dgbtrf)
find_package(SQLite3 REQUIRED)            # the outer loop's results store
find_package(MPI REQUIRED COMPONENTS CXX) # sweeps across processes and nodes (OpenMPI)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)    # .mat files
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET GLOBAL ipopt)    # reference solver

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(FowtccdLayers)

add_subdirectory(surrogate)  # independent maths, below the outer loop
add_subdirectory(core)
add_subdirectory(apps)
include(FowtccdInstall)      # cmake --install: bin/, share/fowtccd/
fowtccd_write_layer_table(${PROJECT_BINARY_DIR}/fowtccd_layers.cmake)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# The Python module, when the Python headers and pybind11 are found.
add_subdirectory(python)
