// fowtccd solve: Problem (OC) for one plant design and wind case.
#include <iostream>
#include <sstream>

#include "apps/fowtccd/cli_common.h"
#include "apps/fowtccd/commands.h"
#include "core/lpv/lpv_source.h"
#include "core/ocp/ceres_solver.h"
#include "core/ocp/ipopt_solver.h"
#include "core/util/error.h"
#include "core/util/staged_output.h"
#include "core/wind/turbulence.h"

DECLARE_int32(case);
DEFINE_double(theta_max_deg, 0.0, "platform pitch bound Theta_p,max, deg (default: config)");
DEFINE_double(omega_max_radps, 0.0, "generator speed bound, rad/s (default: config)");
DEFINE_string(solver, "", "ceres or ipopt (default: config solver.backend)");
DEFINE_int32(nodes, 0, "mesh points (default: config solver.nodes)");
DEFINE_string(wind_file, "", "use this .wnd/.mat wind series instead of --case");
DEFINE_bool(trace, false, "ceres: print every augmented-Lagrangian iteration to stderr");
DEFINE_string(output_constraints, "twr_bs_fxt_N,twr_bs_mxt_Nm",
              "bounded outputs, comma separated (empty: none)");

namespace fowtccd::cli {

namespace {
std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}
}  // namespace

int RunSolve() {
  const StudyConfig config = LoadConfigFromFlags();
  StagedOutput out(OutFromFlags());
  const LpvSource src = ParseLpvSource(FLAGS_source);
  const SourceOptions so = SourceOptionsFromFlags(config);
  const LpvOptions lo = LpvOptionsFromFlags();
  const LpvModel lpv = LpvModel::Build(LoadModelSet(src, config, so), lo);

  WindSeries wind;
  if (!FLAGS_wind_file.empty()) {
    wind = ReadWindFile(FLAGS_wind_file);
  } else {
    if (FLAGS_case == 0) throw InputError("--case=N (1..11) or --wind-file=F is required");
    wind = GenerateRotorEffectiveWind(WindCaseOptions(config, FLAGS_case));
  }
  const int nodes = FLAGS_nodes > 0 ? FLAGS_nodes : config.solver.nodes;
  if (nodes < 3) throw InputError("--nodes: expected >= 3");
  const double horizon = std::min(config.wind_cases.horizon_s, wind.Duration());
  const WindOnMesh mesh = ResampleWind(wind, nodes, horizon, wind.t_s.front());

  std::optional<double> theta_max_deg, omega_max_radps;
  if (FlagGiven("theta_max_deg")) theta_max_deg = FLAGS_theta_max_deg;
  if (FlagGiven("omega_max_radps")) omega_max_radps = FLAGS_omega_max_radps;
  if (theta_max_deg && !(*theta_max_deg > 0)) throw InputError("--theta-max-deg: expected > 0");
  if (omega_max_radps && !(*omega_max_radps > 0)) throw InputError("--omega-max-radps: expected > 0");
  OcpOptions oo = OcpOptionsFromConfig(config, theta_max_deg, omega_max_radps);
  std::vector<OutputBound> kept;
  const std::vector<std::string> wanted = Split(FLAGS_output_constraints);
  for (const std::string& name : wanted) {
    bool found = false;
    for (const OutputBound& b : oo.output_bounds) {
      if (b.name == name) kept.push_back(b), found = true;
    }
    if (!found) {
      throw InputError("--output-constraints: unknown constraint '" + name +
                       "' (known: twr_bs_fxt_N, twr_bs_mxt_Nm)");
    }
  }
  std::vector<std::string> disabled;
  for (const OutputBound& b : oo.output_bounds) {
    bool on = false;
    for (const auto& k : kept) on |= k.name == b.name;
    if (!on) disabled.push_back(b.name);
  }
  oo.output_bounds = kept;
  const OcpProblem problem(lpv, mesh, oo);

  const std::string backend = FLAGS_solver.empty() ? config.solver.backend : FLAGS_solver;
  OcpResult r;
  if (backend == "ipopt") {
    r = SolveWithIpopt(problem);
  } else if (backend == "ceres") {
    CeresOcpOptions co;
    if (FLAGS_trace) co.trace = &std::cerr;
    r = SolveWithCeres(problem, co);
  } else {
    throw InputError("--solver: expected ceres or ipopt, got '" + backend + "'");
  }
  const OcpSummary& s = r.summary;
  nlohmann::json j = {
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
      {"source", src.Describe()},
      {"nodes", nodes},
      {"horizon_s", horizon},
      {"theta_max_deg", oo.theta_max_rad * 180 / M_PI},
      {"omega_max_radps", oo.omega_max_radps},
      {"wind", FLAGS_wind_file.empty() ? "case " + std::to_string(FLAGS_case) : FLAGS_wind_file},
      {"wind_mean_mps", mesh.w_mps.mean()}};
  out.Add("trajectory.csv", TrajectoryCsv(problem, lpv.training().state_names, r.z));
  out.Add("summary.json", j.dump(2) + "\n");
  out.Commit();
  std::cerr << "fowtccd solve: " << OcpStatusName(s.status) << ", mean power "
            << s.avg_power_W / 1e6 << " MW, " << s.solve_time_s << " s ("
            << s.backend << ")\n";
  return 0;
}

}  // namespace fowtccd::cli
