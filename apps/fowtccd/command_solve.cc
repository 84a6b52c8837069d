// fowtccd solve: Problem (OC) for one plant design and wind case.
#include <iostream>
#include <optional>
#include <sstream>

#include "apps/common/lpv_source.h"
#include "apps/fowtccd/cli_common.h"
#include "apps/fowtccd/commands.h"
#include "core/ocp/ceres_solver.h"
#include "core/ocp/ipopt_solver.h"
#include "core/model/trim.h"
#include "core/replay/replay.h"
#include "core/util/error.h"
#include "core/util/staged_output.h"
#include "core/wind/turbulence.h"

// A flag whose default comes from the config is read only when given
// (FlagGiven); its gflags default is never used.
DEFINE_string(solver, "", "ceres or ipopt (default: the config's solver.backend)");
DEFINE_int32(nodes, 0, "mesh points, 3..100000 (default: the config's solver.nodes)");
DEFINE_string(wind_file, "", "an OpenFAST .wnd or WEIS .mat wind series instead of --case");
DEFINE_bool(trace, false, "ceres only: print every augmented-Lagrangian iteration to stderr");
DEFINE_string(output_constraints, "",
              "bounded outputs of twr_bs_fxt_N,twr_bs_mxt_Nm (the config's "
              "constraints bounds), comma separated, empty for none (default: "
              "both when the config's constraints.output_bounds is true, none "
              "when false)");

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

// The bounds and weights from the config, with the bound flags given and
// the output bounds of the paper's Table 1 that --output-constraints keeps
// (when given; else the config's, by constraints.output_bounds); *disabled:
// the others.
OcpOptions OcpOptionsFromFlags(const StudyConfig& config, std::vector<std::string>* disabled) {
  std::optional<double> theta_max_deg, omega_max_radps;
  theta_max_deg = ThetaMaxFromFlags();
  omega_max_radps = OmegaMaxFromFlags();
  OcpOptions oo = OcpOptionsFromConfig(config, theta_max_deg, omega_max_radps);
  StudyConfig bounded = config;
  bounded.constraints.output_bounds = true;
  const std::vector<OutputBound> table1 = OcpOptionsFromConfig(bounded).output_bounds;
  std::vector<OutputBound> kept = oo.output_bounds;
  if (FlagGiven("output_constraints")) {
    kept.clear();
    for (const std::string& name : Split(FLAGS_output_constraints)) {
      bool found = false;
      for (const OutputBound& b : table1) {
        if (b.name == name) kept.push_back(b), found = true;
      }
      if (!found) {
        throw FlagError("output_constraints", "unknown constraint '" + name +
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

// summary.json's "replay": the replay's verdict and measures, or why there
// is none (no trim at the initial wind), and which ROM was replayed.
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
}  // namespace

int RunSolve() {
  // Everything the flags say is checked before the models are built.
  const StudyConfig config = LoadConfigFromFlags();
  StagedOutput out(OutFromFlags());
  const LpvSource src = SourceFromFlags();
  const SourceOptions so = SourceOptionsFromFlags(config, src);
  const LpvOptions lo = LpvOptionsFromFlags();

  const std::string backend = FlagGiven("solver") ? FLAGS_solver : config.solver.backend;
  if (backend != "ceres" && backend != "ipopt") {
    throw FlagError("solver", "expected ceres or ipopt, got '" + backend + "'");
  }
  if (FlagGiven("trace") && backend != "ceres") {
    throw FlagError("trace", "traces the Ceres backend only, not " + backend);
  }
  if (FlagGiven("nodes") && !(FLAGS_nodes >= 3 && FLAGS_nodes <= kMaxSolverNodes)) {
    throw FlagError("nodes", "expected 3.." + std::to_string(kMaxSolverNodes) +
                                 " mesh points (kMaxSolverNodes, core/config/study_config.h), got " +
                                 std::to_string(FLAGS_nodes));
  }
  const int nodes = FlagGiven("nodes") ? FLAGS_nodes : config.solver.nodes;
  std::vector<std::string> disabled;
  OcpOptions oo = OcpOptionsFromFlags(config, &disabled);

  if (FlagGiven("case") == FlagGiven("wind_file")) {
    throw InputError(FlagGiven("case")
                         ? "--case and --wind-file exclude each other: give one"
                         : "--case=N (1.." + std::to_string(config.wind_cases.seeds.size()) +
                               ") or --wind-file=F is required");
  }
  WindSeries wind;
  if (FlagGiven("wind_file")) {
    if (FLAGS_wind_file.empty()) throw FlagError("wind_file", "expected a file, got an empty path");
    wind = ReadWindFile(FLAGS_wind_file);
  } else {
    wind = GenerateRotorEffectiveWind(WindCaseOptions(config, CaseFromFlags(config)));
  }
  const double horizon = std::min(config.wind_cases.horizon_s, wind.Duration());
  const WindOnMesh mesh = ResampleWind(wind, nodes, horizon, wind.t_s.front());

  const LpvModel lpv = LpvModel::Build(LoadModelSet(src, config, so), lo);
  const OcpProblem problem(lpv, mesh, oo);

  OcpResult r;
  if (backend == "ipopt") {
    r = SolveWithIpopt(problem);
  } else {
    CeresOcpOptions co;
    if (FLAGS_trace) co.trace = &std::cerr;
    r = SolveWithCeres(problem, co);
  }
  const OcpSummary& s = r.summary;

  // The nonlinear replay on the ROM of the plant solved (rom) or of the
  // nominal plant (lin:/mat: sources hold one design, not a ROM), and the
  // rotor's power ceiling in this wind. The replay starts from the ROM's
  // trim at w(0); a wind the ROM cannot trim at (below ~3 m/s it makes no
  // power) is not replayed, and the summary says why.
  double cs = 0, cd = 0;
  PlantFromFlags(config, &cs, &cd);
  const FowtModel rom(config, LoadRotorPerformance(config), cs, cd);
  const bool plant_is_source = src.kind == LpvSource::Kind::kRom;
  const TrimResult start = Trim(rom, problem.wind(0));
  std::optional<ReplayResult> rp;
  const PowerCeiling ceiling = ComputeCaseCeiling(rom.params(), CpMax(rom.rotor()).cp, problem);
  if (start.ok) rp = ReplaySolution(rom, problem, r.z, plant_is_source);
  const nlohmann::json replay = ReplayJson(rp, start, plant_is_source);
  const bool above_ceiling = s.avg_power_W > ceiling.total_W();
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
      {"torque_feedback", TorqueFeedbackJson(src, so, TorqueFeedbackReport())["mode"]},
      {"nodes", nodes},
      {"horizon_s", horizon},
      {"theta_max_deg", oo.theta_max_rad * 180 / M_PI},
      {"omega_max_radps", oo.omega_max_radps},
      {"wind", FLAGS_wind_file.empty() ? "case " + std::to_string(FLAGS_case) : FLAGS_wind_file},
      {"wind_mean_mps", mesh.w_mps.mean()},
      {"replay", replay},
      {"power_ceiling_W", ceiling.total_W()},
      {"power_ceiling_aero_W", ceiling.aero_W},
      {"power_ceiling_kinetic_W", ceiling.kinetic_W},
      {"above_ceiling", above_ceiling}};
  out.Add("trajectory.csv", TrajectoryCsv(problem, lpv.training().state_names, r.z));
  if (rp) out.Add("replay.csv", ReplayCsv(*rp));
  out.Add("summary.json", SummaryText(j));
  out.Commit();
  std::cerr << "fowtccd solve: " << s.BriefReport() << ", mean power " << s.avg_power_W / 1e6
            << " MW, " << s.solve_time_s << " s\n"
            << "fowtccd solve: "
            << (rp ? rp->BriefReport() : "not replayed: " + start.message)
            << "\n";
  if (above_ceiling) {
    std::cerr << "fowtccd solve: warning: the optimum's mean power " << s.avg_power_W / 1e6
              << " MW is above the rotor's power ceiling " << ceiling.total_W() / 1e6
              << " MW in this wind: the linear model gives power the rotor cannot\n";
  }
  return 0;
}

}  // namespace fowtccd::cli
