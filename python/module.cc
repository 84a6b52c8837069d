// The fowtccd Python module: evaluate, solve, sweep and optimize over the
// core libraries (docs/python.md). Bad input (fowtccd::InputError and
// UsageError) is raised as ValueError with the same one-line message.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "core/lpv/pchip.h"
#include "core/lpv/plant_grid.h"
#include "core/util/error.h"
#include "core/util/paths.h"
#include "python/py_common.h"
#include "python/py_module.h"

namespace pyb = pybind11;
using namespace pybind11::literals;

namespace fowtccd::py {

namespace {

// Runs f; an InputError from it gets "name: " before its message.
template <class F>
auto Named(const char* name, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw UsageError(std::string(name) + ": " + e.what());
  }
}

pyb::dict SolveBinding(const pyb::object& wind_case, const pyb::object& wind,
                       const pyb::object& dt, const pyb::object& cs, const pyb::object& cd,
                       const pyb::object& theta_max_deg, const pyb::object& omega_max_radps,
                       const pyb::object& config, const std::string& source,
                       std::optional<std::string> solver, std::optional<int> nodes,
                       std::optional<std::vector<std::string>> output_constraints,
                       const std::string& extrapolation, const std::string& plant_interp) {
  SolveArgs a;
  a.theta_max_deg = OptionalFloat(theta_max_deg, "theta_max_deg");
  a.omega_max_radps = OptionalFloat(omega_max_radps, "omega_max_radps");
  a.solver = std::move(solver);
  a.nodes = nodes;
  a.output_constraints = std::move(output_constraints);
  a.source = Named("source", [&] { return ParseLpvSource(source); });
  a.lpv_options.extrapolation =
      Named("extrapolation", [&] { return ParseExtrapolation(extrapolation); });
  a.source_options.plant_interpolation =
      Named("plant_interp", [&] { return ParsePlantInterpolation(plant_interp); });
  return Solve(wind_case, wind, dt, cs, cd, std::move(a), config);
}

using Flags = std::vector<std::pair<std::string, pyb::object>>;

pyb::dict SweepBinding(const pyb::object& out, const pyb::object& grid,
                       const pyb::object& cs_range, const pyb::object& cd_range,
                       const pyb::object& theta_max_deg, const pyb::object& omega_max_radps,
                       const pyb::object& cost_factors, const pyb::object& threads,
                       const pyb::object& warm_start, const pyb::object& plot,
                       const pyb::object& config, bool quiet) {
  const Flags flags = {{"out", out},
                       {"grid", grid},
                       {"cs_range", cs_range},
                       {"cd_range", cd_range},
                       {"theta_max_deg", theta_max_deg},
                       {"omega_max_radps", omega_max_radps},
                       {"cost_factors", cost_factors},
                       {"threads", threads},
                       {"warm_start", warm_start},
                       {"plot", plot}};
  return Sweep(flags, config, quiet);
}

pyb::dict OptimizeBinding(const pyb::object& out, const pyb::object& theta_max_deg,
                          const pyb::object& omega_max_radps, const pyb::object& budget,
                          const pyb::object& initial, const pyb::object& batch,
                          const pyb::object& tolerance, const pyb::object& surrogate,
                          const pyb::object& model, const pyb::object& cost_factors,
                          const pyb::object& threads, const pyb::object& warm_start,
                          const pyb::object& plot, const pyb::object& config, bool quiet) {
  const Flags flags = {{"out", out},
                       {"theta_max_deg", theta_max_deg},
                       {"omega_max_radps", omega_max_radps},
                       {"budget", budget},
                       {"initial", initial},
                       {"batch", batch},
                       {"tolerance", tolerance},
                       {"surrogate", surrogate},
                       {"model", model},
                       {"cost_factors", cost_factors},
                       {"threads", threads},
                       {"warm_start", warm_start},
                       {"plot", plot}};
  return Optimize(flags, config, quiet);
}

const char* const kEvaluateDoc =
    "evaluate(cs, cd, theta_max_deg=None, omega_max_radps=None, config=None, threads=0,\n"
    "         plant_model='direct') -> dict\n\n"
    "One plant evaluation, as `fowtccd evaluate`: the design's static stability and\n"
    "trim, Problem (OC) for every wind case, AEP and LCOE. Returns summary.json's\n"
    "fields (cs_m, cd_m, feasible, reason, aep_MWh, capex_per_kW, opex_per_kW_yr,\n"
    "lcoe_per_MWh, n_infeasible_cases, n_replays_not_consistent,\n"
    "n_cases_above_ceiling, elapsed_s; None where the CLI writes null), the resolved\n"
    "theta_max_deg, omega_max_radps and plant_model, and 'cases': cases.csv's\n"
    "columns as NumPy arrays (status and replay_verdict lists of str).\n"
    "threads: 0 every hardware thread. Raises ValueError on bad input.";

const char* const kSolveDoc =
    "solve(case=None, wind=None, dt=None, cs=None, cd=None, theta_max_deg=None,\n"
    "      omega_max_radps=None, config=None, source='rom', solver=None, nodes=None,\n"
    "      output_constraints=None, extrapolation='linear', plant_interp='linear') -> dict\n\n"
    "Problem (OC) for one design and wind, as `fowtccd solve`. The wind: case=N (the\n"
    "config's DLC 1.1 case) or wind=a NumPy array, 1-D speeds in m/s every dt s, or\n"
    "(N, 2) rows of (t_s, wind_mps). Returns summary.json's fields (status,\n"
    "avg_power_W, objective, iterations, replay, power_ceiling_W, ...),\n"
    "'trajectory' (trajectory.csv's columns as NumPy arrays) and\n"
    "'replay_trajectory' (replay.csv's, or None when not replayed).";

const char* const kSweepDoc =
    "sweep(out, grid=None, cs_range=None, cd_range=None, theta_max_deg=None,\n"
    "      omega_max_radps=None, cost_factors=None, threads=None, warm_start=None,\n"
    "      plot=None, config=None, quiet=False) -> dict\n\n"
    "`fowtccd sweep` into the folder out (its results store out/results.sqlite,\n"
    "resumable). grid=(NS, ND); ranges and cost_factors as (a, b); theta_max_deg a\n"
    "number or a list. Returns summary.json's fields, 'lcoe' (lcoe.csv's columns as\n"
    "NumPy arrays) and 'store' (the results.sqlite path). None: the CLI's default.";

const char* const kOptimizeDoc =
    "optimize(out, theta_max_deg=None, omega_max_radps=None, budget=None, initial=None,\n"
    "         batch=None, tolerance=None, surrogate=None, model=None, cost_factors=None,\n"
    "         threads=None, warm_start=None, plot=None, config=None, quiet=False) -> dict\n\n"
    "`fowtccd optimize` through the results store of out. initial: (NS, ND),\n"
    "'lhs:N' or 'store'. Returns summary.json's fields, 'history' (history.csv's\n"
    "columns as NumPy arrays) and 'store'. None: the CLI's default.";

}  // namespace

}  // namespace fowtccd::py

PYBIND11_MODULE(fowtccd, m) {
  using namespace fowtccd::py;
  m.doc() = "fowtccd: control co-design of floating wind turbines (docs/python.md)";
  pyb::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fowtccd::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  const pyb::object none = pyb::none();
  m.def("evaluate", &Evaluate, kEvaluateDoc, "cs"_a, "cd"_a, "theta_max_deg"_a = none,
        "omega_max_radps"_a = none, "config"_a = none, "threads"_a = 0,
        "plant_model"_a = "direct");
  m.def("solve", &SolveBinding, kSolveDoc, "case"_a = none, "wind"_a = none, "dt"_a = none,
        "cs"_a = none, "cd"_a = none, "theta_max_deg"_a = none, "omega_max_radps"_a = none,
        "config"_a = none, "source"_a = "rom", "solver"_a = none, "nodes"_a = none,
        "output_constraints"_a = none, "extrapolation"_a = "linear",
        "plant_interp"_a = "linear");
  m.def("sweep", &SweepBinding, kSweepDoc, "out"_a, "grid"_a = none, "cs_range"_a = none,
        "cd_range"_a = none, "theta_max_deg"_a = none, "omega_max_radps"_a = none,
        "cost_factors"_a = none, "threads"_a = none, "warm_start"_a = none, "plot"_a = none,
        "config"_a = none, "quiet"_a = false);
  m.def("optimize", &OptimizeBinding, kOptimizeDoc, "out"_a, "theta_max_deg"_a = none,
        "omega_max_radps"_a = none, "budget"_a = none, "initial"_a = none, "batch"_a = none,
        "tolerance"_a = none, "surrogate"_a = none, "model"_a = none, "cost_factors"_a = none,
        "threads"_a = none, "warm_start"_a = none, "plot"_a = none, "config"_a = none,
        "quiet"_a = false);
  m.def("default_config_path", &fowtccd::DefaultConfigPath,
        "The shipped default study file (data/iea15-volturnus-s.yaml).");
}
