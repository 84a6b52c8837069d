// fowtccd_bench: prints one JSON line per measured figure.
//   fowtccd_bench [--suite=S] [--config=F] [--repeats=N]   (--help: the suites)
// Figures: building the default linear-model database with 1 thread and with
// all hardware threads (wall time, best of --repeats), and the time per
// trim + linearization. Compare ratios measured in one run: machines are noisy.
#include <gflags/gflags.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include <filesystem>

#include "apps/common/lpv_source.h"
#include "core/io/matlab_lpv.h"
#include "core/io/openfast_lin.h"
#include "core/linear/model_database.h"
#include "core/lpv/lpv_model.h"
#include "core/lpv/plant_grid.h"
#include "core/ocp/ceres_solver.h"
#include "core/ocp/ipopt_solver.h"
#include "core/outer/plant_evaluation.h"
#include "core/replay/replay.h"
#include "core/wind/turbulence.h"

#include <algorithm>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <fstream>
#include <sys/resource.h>
#include "core/util/clock.h"
#include "core/util/paths.h"

DEFINE_string(config, "", "study YAML (default: the shipped default)");
DEFINE_int32(repeats, 3, "repetitions; the best time is reported");
DEFINE_string(suite, "all", "database, lpv, ocp, warm, probe, ss2py, plant, replay or all (all: database, lpv, ocp, warm)");
DEFINE_bool(trace, false, "probe and warm suites: print the Ceres iterations to stderr");
DEFINE_int32(case, 5, "warm and probe suites: wind case");
DEFINE_int32(cases, 11, "ocp suite: how many of the 11 wind cases");
DEFINE_double(theta_max_deg, 6.0, "ocp suite: platform pitch bound");
DEFINE_bool(ipopt, true, "ocp suite: also solve with Ipopt (false: Ceres only, no comparison)");
DEFINE_bool(warm, true, "ocp suite: also run the warm-start suite");
DEFINE_double(cs, 0, "ocp suite: column spacing of the plant, m (0: the nominal design)");
DEFINE_double(cd, 0, "ocp suite: outer column diameter of the plant, m (0: the nominal design)");

namespace {

// Seconds since t0 (SteadySeconds).
double Seconds(double t0) { return fowtccd::SteadySeconds() - t0; }

long PeakRssKb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// The ROM LPV of the nominal plant.
// The ROM LPV of a plant design (nullopt: the nominal design).
fowtccd::LpvModel RomLpv(const fowtccd::StudyConfig& config,
                         std::optional<std::pair<double, double>> plant = std::nullopt) {
  using namespace fowtccd;
  SourceOptions so;
  so.plant = plant;
  return LpvModel::Build(LoadModelSet(LpvSource{}, config, so));
}

// The ocp suite's plant: --cs and --cd together, or neither (nominal).
std::optional<std::pair<double, double>> PlantFromFlags() {
  if (FLAGS_cs == 0 && FLAGS_cd == 0) return std::nullopt;
  if (FLAGS_cs <= 0 || FLAGS_cd <= 0) {
    throw std::invalid_argument("--cs and --cd: give both, in m and > 0 (got --cs=" +
                                std::to_string(FLAGS_cs) + " --cd=" + std::to_string(FLAGS_cd) +
                                "), or neither for the nominal design");
  }
  return std::make_pair(FLAGS_cs, FLAGS_cd);
}

// The fastest of --repeats runs of solve (the same iterations each time).
template <typename Solve>
fowtccd::OcpResult BestOf(Solve solve) {
  fowtccd::OcpResult r = solve();
  for (int i = 1; i < FLAGS_repeats; ++i) {
    fowtccd::OcpResult q = solve();
    if (q.summary.solve_time_s < r.summary.solve_time_s) r = std::move(q);
  }
  return r;
}

// Cold Ceres and Ipopt solves of the wind cases on the nominal ROM LPV, or
// on the plant-interpolated one of --cs, --cd.
void BenchOcp(const fowtccd::StudyConfig& config) {
  using namespace fowtccd;
  const auto plant = PlantFromFlags();
  const LpvModel lpv = RomLpv(config, plant);
  const OcpOptions opt = OcpOptionsFromConfig(config, FLAGS_theta_max_deg);
  const CeresOcpOptions co;
  std::vector<double> tc, ti;
  const long rss0 = PeakRssKb();
  for (int c = 1; c <= std::min(11, FLAGS_cases); ++c) {
    const WindSeries w = GenerateRotorEffectiveWind(WindCaseOptions(config, c));
    const OcpProblem p(lpv, ResampleWind(w, config.solver.nodes, config.wind_cases.horizon_s), opt);
    const OcpResult a = BestOf([&] { return SolveWithCeres(p, co); });
    tc.push_back(a.summary.solve_time_s);
    nlohmann::json line{{"bench", "ocp_case"},
                        {"case", c},
                        {"nodes", p.nodes()},
                        {"theta_max_deg", FLAGS_theta_max_deg},
                        {"ceres_status", OcpStatusName(a.summary.status)},
                        {"ceres_s", a.summary.solve_time_s},
                        {"ceres_iterations", a.summary.iterations},
                        {"ceres_outer", a.summary.outer_iterations},
                        {"ceres_method", OcpMethodName(a.summary.method)},
                        {"ceres_infeasibility", InfeasibilityRuleName(a.summary.infeasibility)}};
    if (FLAGS_ipopt) {
      const OcpResult b = BestOf([&] { return SolveWithIpopt(p); });
      ti.push_back(b.summary.solve_time_s);
      line["ipopt_status"] = OcpStatusName(b.summary.status);
      line["ipopt_s"] = b.summary.solve_time_s;
      line["ipopt_iterations"] = b.summary.iterations;
      line["power_rel_diff"] = std::abs(a.summary.avg_power_W / b.summary.avg_power_W - 1);
      line["objective_rel_diff"] = std::abs(a.summary.objective / b.summary.objective - 1);
    }
    std::cout << line.dump() << std::endl;
  }
  nlohmann::json median{{"bench", "ocp_median"},
                        {"cases", tc.size()},
                        {"plant", plant ? nlohmann::json{plant->first, plant->second} : nlohmann::json("nominal")},
                        {"theta_max_deg", FLAGS_theta_max_deg},
                        {"ceres_median_s", Median(tc)},
                        {"ceres_total_s", std::accumulate(tc.begin(), tc.end(), 0.0)},
                        {"peak_rss_growth_kb", PeakRssKb() - rss0}};
  if (FLAGS_ipopt) {
    median["ipopt_median_s"] = Median(ti);
    median["ipopt_total_s"] = std::accumulate(ti.begin(), ti.end(), 0.0);
    median["ipopt_over_ceres"] = Median(ti) / Median(tc);
  }
  std::cout << median.dump() << std::endl;
}

// The nonlinear replay against the solve it checks: the 11 wind cases at the
// nominal plant (ROM LPV, --theta_max_deg), each solved cold with Ceres and
// replayed (best of --repeats for both), in one run.
void BenchReplay(const fowtccd::StudyConfig& config) {
  using namespace fowtccd;
  const LpvModel lpv = RomLpv(config, std::nullopt);
  const OcpOptions opt = OcpOptionsFromConfig(config, FLAGS_theta_max_deg);
  const FowtModel rom(config, LoadRotorPerformance(config),
                      config.platform.nominal_column_spacing_m,
                      config.platform.nominal_column_diameter_m);
  const double t0 = SteadySeconds();
  const double cp_max = CpMax(rom.rotor()).cp;
  const double cp_max_s = Seconds(t0);
  double solve_total = 0, replay_total = 0, worst = 0;
  for (int c = 1; c <= std::min(11, FLAGS_cases); ++c) {
    const WindSeries w = GenerateRotorEffectiveWind(WindCaseOptions(config, c));
    const OcpProblem p(lpv, ResampleWind(w, config.solver.nodes, config.wind_cases.horizon_s), opt);
    const OcpResult a = BestOf([&] { return SolveWithCeres(p, CeresOcpOptions()); });
    ReplayResult r = ReplaySolution(rom, p, a.z, true);
    for (int i = 1; i < FLAGS_repeats; ++i) {
      ReplayResult q = ReplaySolution(rom, p, a.z, true);
      if (q.replay_time_s < r.replay_time_s) r = std::move(q);
    }
    const PowerCeiling ceiling = ComputeCaseCeiling(rom.params(), cp_max, p);
    solve_total += a.summary.solve_time_s;
    replay_total += r.replay_time_s;
    worst = std::max(worst, r.replay_time_s / a.summary.solve_time_s);
    std::cout << nlohmann::json{{"bench", "replay_case"},
                                {"case", c},
                                {"theta_max_deg", FLAGS_theta_max_deg},
                                {"status", OcpStatusName(a.summary.status)},
                                {"solve_s", a.summary.solve_time_s},
                                {"replay_s", r.replay_time_s},
                                {"replay_over_solve", r.replay_time_s / a.summary.solve_time_s},
                                {"rk4_steps", r.trajectory.steps},
                                {"verdict", ReplayVerdictName(r.verdict)},
                                {"optimum_power_W", a.summary.avg_power_W},
                                {"replay_power_W", r.avg_power_W},
                                {"power_error", r.power_error},
                                {"max_gen_speed_radps", r.max_gen_speed_radps},
                                {"max_platform_pitch_deg", r.max_platform_pitch_deg},
                                {"power_ceiling_W", ceiling.total_W()}}
                     .dump()
              << std::endl;
  }
  std::cout << nlohmann::json{{"bench", "replay_total"},
                              {"cases", std::min(11, FLAGS_cases)},
                              {"solve_total_s", solve_total},
                              {"replay_total_s", replay_total},
                              {"replay_over_solve", replay_total / solve_total},
                              {"worst_case_replay_over_solve", worst},
                              {"cp_max", cp_max},
                              {"cp_max_s", cp_max_s}}
                   .dump()
            << std::endl;
}

// Warm starts after a small plant change (plant-interpolated ROM LPV), case
// FLAGS_case.
void BenchWarmStart(const fowtccd::StudyConfig& config) {
  using namespace fowtccd;
  const OcpOptions opt = OcpOptionsFromConfig(config, FLAGS_theta_max_deg);
  const ModelDatabase db = BuildModelDatabase(config, LoadRotorPerformance(config));
  const PlantGridModels grid = PlantGridModels::FromDatabase(db, "rom");
  const WindSeries w = GenerateRotorEffectiveWind(WindCaseOptions(config, FLAGS_case));
  const WindOnMesh mesh = ResampleWind(w, config.solver.nodes, config.wind_cases.horizon_s);
  const OcpProblem p0(LpvModel::Build(grid.At(57.0, 15.0, PlantInterpolation::kLinear)), mesh, opt);
  const OcpProblem p1(LpvModel::Build(grid.At(57.5, 15.2, PlantInterpolation::kLinear)), mesh, opt);
  const OcpResult r0 = SolveWithCeres(p0);
  const OcpResult cold = SolveWithCeres(p1);
  const OcpResult warm = SolveWithCeres(p1, {}, &r0.z);
  CeresOcpOptions wo;
  if (FLAGS_trace) wo.trace = &std::cerr;
  const OcpResult warm_all = SolveWithCeres(p1, wo, r0);
  // The augmented-Lagrangian warm start alone, for comparison.
  CeresOcpOptions ao = wo;
  ao.warm_newton = false;
  const OcpResult warm_al = SolveWithCeres(p1, ao, r0);
  std::cout << nlohmann::json{{"bench", "ocp_warm_start"},
                              {"case", FLAGS_case},
                              {"cold_s", cold.summary.solve_time_s},
                              {"warm_s", warm.summary.solve_time_s},
                              {"warm_status", OcpStatusName(warm.summary.status)},
                              {"warm_iterations", warm.summary.iterations},
                              {"warm_with_multipliers_s", warm_all.summary.solve_time_s},
                              {"warm_with_multipliers_status", OcpStatusName(warm_all.summary.status)},
                              {"warm_with_multipliers_iterations", warm_all.summary.iterations},
                              {"warm_with_multipliers_method", OcpMethodName(warm_all.summary.method)},
                              {"warm_al_only_s", warm_al.summary.solve_time_s},
                              {"warm_al_only_status", OcpStatusName(warm_al.summary.status)},
                              {"warm_al_only_iterations", warm_al.summary.iterations},
                              {"objective_rel_diff", std::abs(warm_all.summary.objective / cold.summary.objective - 1)}}
                   .dump()
            << std::endl;
}

// Probe: case FLAGS_case cold, then the same problem re-solved from its
// own solution and multipliers (the end-game cost of the method).
void ProbeOcp(const fowtccd::StudyConfig& config) {
  using namespace fowtccd;
  const LpvModel lpv = RomLpv(config);
  const OcpOptions opt = OcpOptionsFromConfig(config, FLAGS_theta_max_deg);
  const WindSeries w = GenerateRotorEffectiveWind(WindCaseOptions(config, FLAGS_case));
  const OcpProblem p(lpv, ResampleWind(w, config.solver.nodes, config.wind_cases.horizon_s), opt);
  CeresOcpOptions co;
  if (FLAGS_trace) co.trace = &std::cerr;
  const OcpResult a = SolveWithCeres(p, co);
  const OcpResult b = SolveWithCeres(p, co, a);
  std::cout << nlohmann::json{{"bench", "ocp_probe"},
                              {"case", FLAGS_case},
                              {"cold_status", OcpStatusName(a.summary.status)},
                              {"cold_s", a.summary.solve_time_s},
                              {"cold_iterations", a.summary.iterations},
                              {"cold_outer_iterations", a.summary.outer_iterations},
                              {"self_warm_status", OcpStatusName(b.summary.status)},
                              {"self_warm_s", b.summary.solve_time_s},
                              {"self_warm_iterations", b.summary.iterations},
                              {"self_warm_method", OcpMethodName(b.summary.method)}}
                   .dump()
            << std::endl;
}

// Ceres and Ipopt on the WEIS export SS2py.mat with the measured wind series
// 072720_183300.mat (../shared/data), no output bounds, at 3, 4 and 6 deg:
// a real OpenFAST-derived LPV model instead of the ROM. One line per pitch
// bound, best of --repeats for each backend.
void BenchSs2py(const fowtccd::StudyConfig& config) {
  using namespace fowtccd;
  const std::string shared = SharedDataDir();
  const std::string mat = shared + "/weis-lpv/SS2py.mat";
  const std::string wind_file = shared + "/wind/072720_183300.mat";
  if (!std::filesystem::exists(mat) || !std::filesystem::exists(wind_file)) {
    std::cout << nlohmann::json{{"bench", "ss2py"}, {"skipped", "no " + mat + " or " + wind_file}}
                     .dump()
              << std::endl;
    return;
  }
  // Opened, as fowtccd reads it by default (--torque-feedback=remove).
  const LpvModel lpv = LpvModel::Build(LoadModelSet(ParseLpvSource("mat:" + mat), config, {}));
  const WindSeries wind = ReadWindFile(wind_file);
  const double horizon = std::min(config.wind_cases.horizon_s, wind.Duration());
  const WindOnMesh mesh = ResampleWind(wind, config.solver.nodes, horizon, wind.t_s.front());
  for (double theta : {3.0, 4.0, 6.0}) {
    OcpOptions opt = OcpOptionsFromConfig(config, theta);
    opt.output_bounds.clear();
    const OcpProblem p(lpv, mesh, opt);
    const OcpResult a = BestOf([&] { return SolveWithCeres(p, CeresOcpOptions{}); });
    nlohmann::json line{{"bench", "ss2py"},
                        {"theta_max_deg", theta},
                        {"nodes", p.nodes()},
                        {"states", p.num_states()},
                        {"horizon_s", horizon},
                        {"torque_feedback", "remove"},
                        {"ceres_status", OcpStatusName(a.summary.status)},
                        {"ceres_avg_power_W", a.summary.avg_power_W},
                        {"ceres_s", a.summary.solve_time_s},
                        {"ceres_iterations", a.summary.iterations},
                        {"ceres_outer", a.summary.outer_iterations},
                        {"ceres_method", OcpMethodName(a.summary.method)}};
    if (FLAGS_ipopt) {
      const OcpResult b = BestOf([&] { return SolveWithIpopt(p); });
      line["ipopt_status"] = OcpStatusName(b.summary.status);
      line["ipopt_s"] = b.summary.solve_time_s;
      line["ipopt_iterations"] = b.summary.iterations;
      line["ipopt_over_ceres"] = b.summary.solve_time_s / a.summary.solve_time_s;
      line["objective_rel_diff"] = std::abs(a.summary.objective / b.summary.objective - 1);
    }
    std::cout << line.dump() << std::endl;
  }
}

// The plant suite: one plant evaluation (11 cases, --plant_threads threads)
// cold at the nominal plant, then warm-started from it at a near neighbour
// and cold there (same statuses and powers?), and a 3 x 3 sweep about the
// nominal plant, each plant warm-started from the nearest one already
// evaluated: its mean cost per plant.
DEFINE_int32(plant_threads, 2, "plant suite: threads of a plant evaluation");

nlohmann::json PlantLine(const char* what, const fowtccd::PlantEvaluation& e) {
  using namespace fowtccd;
  nlohmann::json statuses = nlohmann::json::array(), starts = nlohmann::json::array(),
                 times = nlohmann::json::array();
  for (size_t k = 0; k < e.record.solves.size(); ++k) {
    statuses.push_back(OcpStatusName(e.record.solves[k].status));
    starts.push_back(CaseStartName(e.starts[k]));
    times.push_back(e.record.solves[k].solve_time_s);
  }
  return {{"bench", "plant_evaluation"},
          {"run", what},
          {"plant", {e.record.key.cs_m, e.record.key.cd_m}},
          {"theta_max_deg", e.record.key.theta_max_deg},
          {"threads", FLAGS_plant_threads},
          {"elapsed_s", e.record.elapsed_s},
          {"setup_s", e.setup_s},
          {"lcoe_per_MWh", e.economics ? e.economics->lcoe_per_MWh : 0.0},
          {"statuses", statuses},
          {"starts", starts},
          {"case_s", times}};
}

int RunPlantSuite() {
  using namespace fowtccd;
  const StudyConfig config =
      LoadStudyConfig(FLAGS_config.empty() ? DefaultConfigPath() : FLAGS_config);
  PlantEvaluatorOptions o;
  o.theta_max_deg = FLAGS_theta_max_deg;
  o.threads = FLAGS_plant_threads;
  const PlantEvaluator ev(config, o);
  const double cs0 = config.platform.nominal_column_spacing_m;
  const double cd0 = config.platform.nominal_column_diameter_m;
  const PlantEvaluation cold = ev.Evaluate(cs0, cd0);
  std::cout << PlantLine("cold", cold).dump() << std::endl;
  const PlantEvaluation warm = ev.Evaluate(52.45, 12.8, &cold);
  std::cout << PlantLine("warm", warm).dump() << std::endl;
  const PlantEvaluation check = ev.Evaluate(52.45, 12.8);
  std::cout << PlantLine("cold_at_warm_plant", check).dump() << std::endl;
  double power_rel = 0;
  bool same_status = true;
  for (size_t k = 0; k < warm.record.solves.size(); ++k) {
    const SolveRecord &a = warm.record.solves[k], &b = check.record.solves[k];
    same_status &= a.status == b.status;
    if (a.status == OcpStatus::kOptimal && b.status == OcpStatus::kOptimal) {
      power_rel = std::max(power_rel, std::abs(a.avg_power_W / b.avg_power_W - 1));
    }
  }
  std::cout << nlohmann::json{{"bench", "plant_warm_over_cold"},
                              {"threads", FLAGS_plant_threads},
                              {"cold_s", cold.record.elapsed_s},
                              {"warm_s", warm.record.elapsed_s},
                              {"warm_over_cold", warm.record.elapsed_s / cold.record.elapsed_s},
                              {"cold_at_warm_plant_s", check.record.elapsed_s},
                              {"same_statuses", same_status},
                              {"max_power_rel_diff", power_rel}}
                   .dump()
            << std::endl;
  std::vector<PlantEvaluation> done;
  done.push_back(cold);
  double total = 0;
  int plants = 0, warm_cases = 0, recold_cases = 0, certified = 0, uncertified = 0;
  for (double dcs : {-2.0, 0.0, 2.0}) {
    for (double dcd : {-1.0, 0.0, 1.0}) {
      if (dcs == 0 && dcd == 0) continue;
      const PlantEvaluation* near =
          NearestEvaluated(done, config.plant_grid, cs0 + dcs, cd0 + dcd);
      done.push_back(ev.Evaluate(cs0 + dcs, cd0 + dcd, near));
      const PlantEvaluation& e = done.back();
      std::cout << PlantLine("sweep", e).dump() << std::endl;
      total += e.record.elapsed_s;
      ++plants;
      for (CaseStart s : e.starts) {
        warm_cases += s == CaseStart::kWarm;
        recold_cases += s == CaseStart::kWarmThenCold;
        certified += s == CaseStart::kCertified;
        uncertified += s == CaseStart::kUncertifiedThenCold;
      }
    }
  }
  std::cout << nlohmann::json{{"bench", "plant_sweep"},
                              {"plants", plants},
                              {"threads", FLAGS_plant_threads},
                              {"mean_s_per_plant", total / plants},
                              {"warm_cases", warm_cases},
                              {"warm_then_cold_cases", recold_cases},
                              {"certified_infeasible_cases", certified},
                              {"not_certified_then_cold_cases", uncertified}}
                   .dump()
            << std::endl;
  return 0;
}

// The plant suite, dispatched before the older suites' flag check.
int BenchPlant() {
  try {
    return RunPlantSuite();
  } catch (const std::exception& e) {
    std::cerr << "fowtccd_bench: " << e.what() << "\n";
    return 1;
  }
}

int DoMain() {
  const fowtccd::StudyConfig config = fowtccd::LoadStudyConfig(
      FLAGS_config.empty() ? fowtccd::DefaultConfigPath() : FLAGS_config);
  if (FLAGS_suite == "ocp") {
    BenchOcp(config);
    if (FLAGS_warm) BenchWarmStart(config);
    return 0;
  }
  if (FLAGS_suite == "probe") {
    ProbeOcp(config);
    return 0;
  }
  if (FLAGS_suite == "warm") {
    BenchWarmStart(config);
    return 0;
  }
  if (FLAGS_suite == "ss2py") {
    BenchSs2py(config);
    return 0;
  }
  if (FLAGS_suite == "replay") {
    BenchReplay(config);
    return 0;
  }
  const auto rotor = fowtccd::LoadRotorPerformance(config);
  const int hw = std::max(1u, std::thread::hardware_concurrency());
  fowtccd::ModelDatabase db;  // the last one built, for the figures below
  for (int threads : {1, hw}) {
    double best = 1e300;
    int models = 0;
    for (int r = 0; r < FLAGS_repeats; ++r) {
      const double t0 = fowtccd::SteadySeconds();
      db = fowtccd::BuildModelDatabase(config, rotor, {threads});
      best = std::min(best, Seconds(t0));
      models = db.CountModels();
    }
    std::cout << nlohmann::json{{"bench", "linearize_database"},
                                {"threads", threads},
                                {"designs", config.plant_grid.column_spacing_m.count *
                                                config.plant_grid.column_diameter_m.count},
                                {"models", models},
                                {"elapsed_s", best},
                                {"per_model_ms", 1e3 * best * threads /
                                                     std::max(models, 1)}}
                     .dump()
              << std::endl;
  }
  // Writing and reading the database file (JSON), which dominates the
  // `fowtccd linearize` command's wall time.
  double t0 = fowtccd::SteadySeconds();
  const std::string text = fowtccd::ModelDatabaseToJson(db);
  const double write_s = Seconds(t0);
  t0 = fowtccd::SteadySeconds();
  const fowtccd::ModelDatabase back =
      fowtccd::ModelDatabaseFromJson(text, "bench");
  const double read_s = Seconds(t0);
  std::cout << nlohmann::json{{"bench", "database_json"},
                              {"models", back.CountModels()},
                              {"bytes", text.size()},
                              {"serialize_s", write_s},
                              {"parse_s", read_s}}
                   .dump()
            << std::endl;

  // LPV evaluation over a 2,500-node horizon (issue #3 target <= 2 ms).
  auto bench_lpv = [&](const fowtccd::LinearModelSet& set, const char* name) {
    const fowtccd::LpvModel lpv = fowtccd::LpvModel::Build(set);
    Eigen::VectorXd w(2500);
    for (int k = 0; k < w.size(); ++k) w(k) = 14 + 3 * std::sin(0.01 * k) + 0.5 * std::sin(0.37 * k);
    fowtccd::LpvBatch batch;
    double best = 1e300;
    for (int r = 0; r < 20 * FLAGS_repeats; ++r) {
      const double t = fowtccd::SteadySeconds();
      lpv.EvaluateBatch(w, &batch);
      best = std::min(best, Seconds(t));
    }
    std::cout << nlohmann::json{{"bench", "lpv_eval_batch"},
                                {"source", name},
                                {"nodes", w.size()},
                                {"channels", lpv.num_channels()},
                                {"elapsed_s", best}}
                     .dump()
              << std::endl;
  };
  bench_lpv(*fowtccd::DesignModelSet(db.Design(2, 3), "rom"), "rom");
  const std::string shared = fowtccd::SharedDataDir();
  if (std::filesystem::exists(shared + "/weis-lpv/SS2py.mat")) {
    bench_lpv(fowtccd::ReadWeisMat(shared + "/weis-lpv/SS2py.mat"), "SS2py.mat");
  }
  const std::string lin = shared + "/openfast-lin/iea15-umainesemi";
  if (std::filesystem::exists(lin)) {
    double best = 1e300;
    int models = 0;
    for (int r = 0; r < FLAGS_repeats; ++r) {
      const double t = fowtccd::SteadySeconds();
      models = static_cast<int>(
          fowtccd::ReadLinFolder(lin, fowtccd::LinSelection::PaperDefault()).points.size());
      best = std::min(best, Seconds(t));
    }
    std::cout << nlohmann::json{{"bench", "load_lin_folder"},
                                {"files", 31},
                                {"models", models},
                                {"elapsed_s", best}}
                     .dump()
              << std::endl;
  } else {
    std::cout << nlohmann::json{{"bench", "load_lin_folder"},
                                {"skipped", "no ../shared/data"}}
                     .dump()
              << std::endl;
  }
  if (FLAGS_suite == "all") {
    BenchOcp(config);
    BenchWarmStart(config);
  }
  return 0;
}

}  // namespace

// --help: the suites and the bench's own flags (gflags' --help would list
// every flag linked in, logging's included; --helpfull still does).
void PrintUsage() {
  std::cout
      << "fowtccd_bench [--suite=S] [--config=F] [--repeats=N] [suite flags]\n"
         "  Measures fowtccd's building blocks; prints one JSON line per figure.\n"
         "  Compare ratios measured in one run: machines are noisy.\n\n"
         "suites (--suite):\n"
         "  database  the default linear-model database built on 1 and on all threads,\n"
         "            its JSON write and read, LPV evaluation over 2,500 nodes and\n"
         "            reading the OpenFAST .lin folder (../shared/data, if present)\n"
         "  lpv       the same run as database\n"
         "  ocp       cold Ceres (and Ipopt) solves of the wind cases at the nominal\n"
         "            plant or --cs/--cd, then the warm suite\n"
         "  warm      warm starts after a small plant change, wind case --case\n"
         "  probe     wind case --case cold, then re-solved from its own solution\n"
         "  ss2py     Ceres and Ipopt on the WEIS SS2py.mat (needs ../shared/data)\n"
         "  plant     plant evaluations cold and warm-started, and a 3 x 3 sweep\n"
         "  replay    the nonlinear replay of the 11 cases' optima\n"
         "  all       database, then ocp and warm (the default)\n\n"
         "flags:\n";
  for (const char* f : {"suite", "config", "repeats", "case", "cases", "theta_max_deg", "cs",
                        "cd", "ipopt", "warm", "trace", "plant_threads"}) {
    const std::string name = std::string("--") + f;
    const gflags::CommandLineFlagInfo info = gflags::GetCommandLineFlagInfoOrDie(f);
    std::cout << "  " << name << std::string(name.size() < 17 ? 17 - name.size() : 1, ' ')
              << info.description << " (default " << info.default_value << ")\n";
  }
}

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-help" || a == "-h" || a == "--h") {
      PrintUsage();
      return 0;
    }
  }
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  if (FLAGS_suite == "plant") return BenchPlant();
  const std::vector<std::string> suites = {"database", "lpv", "ocp", "warm", "probe", "ss2py", "plant", "replay", "all"};
  if (std::find(suites.begin(), suites.end(), FLAGS_suite) == suites.end()) {
    std::cerr << "fowtccd_bench: --suite: expected database, lpv, ocp, warm, probe, ss2py, plant, replay or all, got '"
              << FLAGS_suite << "'\n";
    return 2;
  }
  try {
    return DoMain();
  } catch (const std::exception& e) {
    std::cerr << "fowtccd_bench: " << e.what() << "\n";
    return 1;
  }
}
