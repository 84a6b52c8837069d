// The functions of the fowtccd Python module (python/module.cc binds them).
// Each throws fowtccd::InputError (UsageError) on bad input, raised in
// Python as ValueError with the message.
#ifndef FOWTCCD_PYTHON_PY_MODULE_H_
#define FOWTCCD_PYTHON_PY_MODULE_H_

#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apps/common/lpv_source.h"
#include "core/lpv/lpv_model.h"

namespace fowtccd::py {

namespace pyb = pybind11;

// fowtccd.evaluate (python/py_evaluate.cc).
pyb::dict Evaluate(double cs, double cd, const pyb::object& theta_max_deg,
                   const pyb::object& omega_max_radps, const pyb::object& config,
                   int threads, const std::string& plant_model);

// fowtccd.solve's arguments other than the wind, the plant and the config,
// parsed (python/py_solve.cc).
struct SolveArgs {
  int wind_case = 0;  // 1-based, when no wind array is given
  std::optional<double> theta_max_deg, omega_max_radps;
  std::optional<std::string> solver;  // nullopt: the config's
  std::optional<int> nodes;           // nullopt: the config's
  // nullopt: the config's (constraints.output_bounds).
  std::optional<std::vector<std::string>> output_constraints;
  LpvSource source;
  SourceOptions source_options;  // .plant from cs/cd
  LpvOptions lpv_options;
};

pyb::dict Solve(const pyb::object& wind_case, const pyb::object& wind, const pyb::object& dt,
                const pyb::object& cs, const pyb::object& cd, SolveArgs args,
                const pyb::object& config);

// fowtccd.sweep and fowtccd.optimize (python/py_outer.cc): the CLI's
// commands themselves (apps/fowtccd/command_sweep.cc, command_optimize.cc)
// with their gflags set from the arguments; `flags` are (gflags name,
// Python value) pairs, None values left unset.
pyb::dict Sweep(const std::vector<std::pair<std::string, pyb::object>>& flags,
                const pyb::object& config, bool quiet);
pyb::dict Optimize(const std::vector<std::pair<std::string, pyb::object>>& flags,
                   const pyb::object& config, bool quiet);

}  // namespace fowtccd::py

#endif  // FOWTCCD_PYTHON_PY_MODULE_H_
