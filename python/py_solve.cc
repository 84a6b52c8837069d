// fowtccd.solve: Problem (OC) for one design and wind, the path of
// `fowtccd solve` (apps/fowtccd/command_solve.cc): the LPV model of the
// source, the problem on the resampled wind, the solve, the nonlinear
// replay on the ROM and the power ceiling.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "apps/common/lpv_source.h"
#include "core/model/trim.h"
#include "core/ocp/ceres_solver.h"
#include "core/ocp/ipopt_solver.h"
#include "core/replay/replay.h"
#include "core/util/error.h"
#include "core/wind/turbulence.h"
#include "python/py_common.h"
#include "python/py_module.h"

namespace fowtccd::py {

namespace {

nlohmann::json Finite(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// The wind argument: a 1-D array of speeds in m/s sampled every dt s from
// t = 0, or an (N, 2) array of (t_s, wind_mps) rows (dt None).
WindSeries WindFromArray(const pyb::object& wind, const pyb::object& dt) {
  const auto a = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>::ensure(wind);
  if (!a) throw UsageError("wind: expected a NumPy array of wind speeds in m/s");
  WindSeries w;
  w.source = "wind";
  if (a.ndim() == 1) {
    const std::optional<double> step = OptionalFloat(dt, "dt");
    if (!step || !(*step > 0) || !std::isfinite(*step)) {
      throw UsageError("dt: a 1-D wind needs its time step dt > 0 in s");
    }
    for (pyb::ssize_t k = 0; k < a.shape(0); ++k) {
      w.t_s.push_back(*step * static_cast<double>(k));
      w.speed_mps.push_back(a.at(k));
    }
  } else if (a.ndim() == 2 && a.shape(1) == 2) {
    if (!dt.is_none()) throw UsageError("dt: an (N, 2) wind holds its times; give no dt");
    for (pyb::ssize_t k = 0; k < a.shape(0); ++k) {
      w.t_s.push_back(a.at(k, 0));
      w.speed_mps.push_back(a.at(k, 1));
    }
  } else {
    throw UsageError("wind: expected a 1-D array (with dt) or an (N, 2) array of (t_s, wind_mps)");
  }
  ValidateWindSeries(w);
  return w;
}

// The config's bounds with the ones given and the output bounds of the
// paper's Table 1 named in `kept` (None: the config's); *disabled the others.
OcpOptions BoundsFor(const StudyConfig& config, const SolveArgs& a,
                     std::vector<std::string>* disabled) {
  OcpOptions oo = OcpOptionsFromConfig(config, a.theta_max_deg, a.omega_max_radps);
  StudyConfig bounded = config;
  bounded.constraints.output_bounds = true;
  const std::vector<OutputBound> table1 = OcpOptionsFromConfig(bounded).output_bounds;
  std::vector<OutputBound> kept = oo.output_bounds;
  if (a.output_constraints) {
    kept.clear();
    for (const std::string& name : *a.output_constraints) {
      bool found = false;
      for (const OutputBound& b : table1) {
        if (b.name == name) kept.push_back(b), found = true;
      }
      if (!found) {
        throw UsageError("output_constraints: unknown constraint '" + name +
                         "' (known: twr_bs_fxt_N, twr_bs_mxt_Nm)");
      }
    }
  }
  for (const OutputBound& b : table1) {
    bool on = false;
    for (const auto& k : kept) on |= k.name == b.name;
    if (!on) disabled->push_back(b.name);
  }
  oo.output_bounds = kept;
  return oo;
}

nlohmann::json ReplayJson(const std::optional<ReplayResult>& rp, const TrimResult& start,
                          bool plant_is_source) {
  nlohmann::json replay;
  if (rp) {
    replay = {{"verdict", ReplayVerdictName(rp->verdict)},
              {"reason", rp->reason},
              {"avg_power_W", Finite(rp->avg_power_W)},
              {"power_error", Finite(rp->power_error)},
              {"max_platform_pitch_deg", Finite(rp->max_platform_pitch_deg)},
              {"max_gen_speed_radps", Finite(rp->max_gen_speed_radps)},
              {"min_gen_speed_radps", Finite(rp->min_gen_speed_radps)},
              {"time_above_speed_s", Finite(rp->time_above_speed_s)},
              {"time_above_pitch_s", Finite(rp->time_above_pitch_s)},
              {"max_twr_bs_fxt_N", Finite(rp->max_twr_bs_fxt_N)},
              {"max_twr_bs_myt_Nm", Finite(rp->max_twr_bs_myt_Nm)},
              {"replay_time_s", rp->replay_time_s}};
  } else {
    replay = {{"verdict", nullptr}, {"reason", "not replayed: " + start.message}};
  }
  replay["model"] = plant_is_source ? "the solved plant's ROM" : "the nominal plant's ROM";
  return replay;
}

// Everything solve computes, without Python objects (built with the GIL
// released).
struct SolveOutput {
  nlohmann::json summary;
  std::string trajectory, replay;  // CSV texts; replay "" when not replayed
};

SolveOutput RunSolve(const StudyConfig& config, const SolveArgs& a, const WindSeries* given) {
  const std::string backend = a.solver.value_or(config.solver.backend);
  if (backend != "ceres" && backend != "ipopt") {
    throw UsageError("solver: expected ceres or ipopt, got '" + backend + "'");
  }
  const int nodes = a.nodes.value_or(config.solver.nodes);
  std::vector<std::string> disabled;
  const OcpOptions oo = BoundsFor(config, a, &disabled);
  const int n = static_cast<int>(config.wind_cases.mean_speeds_mps.size());
  if (!given && !(a.wind_case >= 1 && a.wind_case <= n)) {
    throw UsageError("case: expected a wind case 1.." + std::to_string(n) +
                     " (the config's wind_cases), got " + std::to_string(a.wind_case));
  }
  const WindSeries wind =
      given ? *given : GenerateRotorEffectiveWind(WindCaseOptions(config, a.wind_case));
  const double horizon = std::min(config.wind_cases.horizon_s, wind.Duration());
  const WindOnMesh mesh = ResampleWind(wind, nodes, horizon, wind.t_s.front());
  const LpvModel lpv = LpvModel::Build(LoadModelSet(a.source, config, a.source_options),
                                       a.lpv_options);
  const OcpProblem problem(lpv, mesh, oo);
  const OcpResult r = backend == "ipopt" ? SolveWithIpopt(problem) : SolveWithCeres(problem);
  const OcpSummary& s = r.summary;

  const double cs = a.source_options.plant ? a.source_options.plant->first
                                           : config.platform.nominal_column_spacing_m;
  const double cd = a.source_options.plant ? a.source_options.plant->second
                                           : config.platform.nominal_column_diameter_m;
  const FowtModel rom(config, LoadRotorPerformance(config), cs, cd);
  const bool plant_is_source = a.source.kind == LpvSource::Kind::kRom;
  const TrimResult start = Trim(rom, problem.wind(0));
  std::optional<ReplayResult> rp;
  const PowerCeiling ceiling = ComputeCaseCeiling(rom.params(), CpMax(rom.rotor()).cp, problem);
  if (start.ok) rp = ReplaySolution(rom, problem, r.z, plant_is_source);
  SolveOutput out;
  out.summary = {
      {"status", OcpStatusName(s.status)},
      {"message", s.message},
      {"backend", s.backend},
      {"avg_power_W", s.avg_power_W},
      {"objective", s.objective},
      {"max_defect", s.max_defect},
      {"max_violation", s.max_violation},
      {"iterations", s.iterations},
      {"outer_iterations", s.outer_iterations},
      {"solve_time_s", s.solve_time_s},
      {"active_constraints", s.active_constraints},
      {"disabled_constraints", disabled},
      {"source", a.source.Describe()},
      {"nodes", nodes},
      {"horizon_s", horizon},
      {"theta_max_deg", oo.theta_max_rad * 180 / M_PI},
      {"omega_max_radps", oo.omega_max_radps},
      {"wind", given ? std::string("array") : "case " + std::to_string(a.wind_case)},
      {"wind_mean_mps", mesh.w_mps.mean()},
      {"replay", ReplayJson(rp, start, plant_is_source)},
      {"power_ceiling_W", ceiling.total_W()},
      {"power_ceiling_aero_W", ceiling.aero_W},
      {"power_ceiling_kinetic_W", ceiling.kinetic_W},
      {"above_ceiling", s.avg_power_W > ceiling.total_W()}};
  out.trajectory = TrajectoryCsv(problem, lpv.training().state_names, r.z);
  if (rp) out.replay = ReplayCsv(*rp);
  return out;
}

}  // namespace

pyb::dict Solve(const pyb::object& wind_case, const pyb::object& wind, const pyb::object& dt,
                const pyb::object& cs, const pyb::object& cd, SolveArgs a,
                const pyb::object& config) {
  if (wind_case.is_none() == wind.is_none()) {
    throw UsageError(wind_case.is_none() ? "case=N or wind=ARRAY is required"
                                         : "case and wind exclude each other: give one");
  }
  std::optional<WindSeries> given;
  if (!wind.is_none()) given = WindFromArray(wind, dt);
  if (!wind_case.is_none()) a.wind_case = wind_case.cast<int>();
  const std::optional<double> c_s = OptionalFloat(cs, "cs"), c_d = OptionalFloat(cd, "cd");
  if (c_s.has_value() != c_d.has_value()) {
    throw UsageError("cs and cd go together: give both or neither");
  }
  if (c_s) {
    a.source_options.plant = std::make_pair(CheckLength(*c_s, "cs"), CheckLength(*c_d, "cd"));
    if (a.source.kind != LpvSource::Kind::kRom) {
      throw UsageError("cs/cd: source " + a.source.Describe() +
                       " holds one design; a plant design needs source='rom'");
    }
  }
  if (a.theta_max_deg) CheckThetaMax(*a.theta_max_deg);
  if (a.omega_max_radps) CheckOmegaMax(*a.omega_max_radps);
  if (a.nodes && !(*a.nodes >= 3 && *a.nodes <= kMaxSolverNodes)) {
    throw UsageError("nodes: expected 3.." + std::to_string(kMaxSolverNodes) +
                     " mesh points, got " + std::to_string(*a.nodes));
  }
  const ConfigFile file(config);
  SolveOutput out;
  {
    const pyb::gil_scoped_release release;
    out = file.Named([&] { return RunSolve(LoadStudyConfig(file.path()), a, given ? &*given : nullptr); });
  }
  pyb::dict d = FromJson(out.summary);
  d["trajectory"] = ColumnsFromCsv(out.trajectory);
  d["replay_trajectory"] = out.replay.empty() ? pyb::object(pyb::none())
                                              : pyb::object(ColumnsFromCsv(out.replay));
  return d;
}

}  // namespace fowtccd::py
