#!/usr/bin/env bash
# Builds the unit tests with AddressSanitizer and UndefinedBehaviorSanitizer
# into ./build-asan and runs them through CTest; any report fails the run.
# The suites that run the CLI binaries (cli, sweep_cli, optimize_cli), the
# MPI tests, the plot test, the install test and the Python module test
# (the module is not a unit-test target) run in the normal build
# (scripts/test.sh).
# Usage: scripts/test-sanitizers.sh   (after scripts/install-deps.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >/dev/null
cmake --build build-asan -j"$(nproc)" --target unit_tests
cd build-asan
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --output-on-failure -j"$(nproc)" -E "^(Cli|SweepCli|OptimizeCli|Mpi|MpiSweep|MpiOptimize)\.|^include_layering$|^plot_sweep$|^install_moved_prefix$|^python_module_test$|_NOT_BUILT$"
