#include "apps/fowtccd/cli_common.h"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "apps/common/version.h"
#include "core/io/openfast_lin.h"
#include "core/outer/outer_loop_policy.h"
#include "core/util/paths.h"
#include "core/util/text.h"

DEFINE_string(cost_factors, "",
              "capital-cost factors FS,FD > 0 (default: the config's "
              "cost.spacing_cost_factor, cost.diameter_cost_factor)");
DEFINE_bool(warm_start, true,
            "sweep, optimize: warm-start each plant from the nearest plant this process "
            "evaluated; false: every case cold, so the results do not depend on which "
            "process evaluated what, nor in which order (default: true)");
DEFINE_bool(plot, false,
            "also draw the maps into --out (sweep: scripts/plot_sweep.py; optimize: "
            "scripts/plot_optimize.py)");
DEFINE_string(config, "", "study YAML file (default: data/iea15-volturnus-s.yaml)");
DEFINE_double(cs, 0.0, "column spacing c_s, m, with --cd (default: the nominal design)");
DEFINE_double(cd, 0.0, "outer column diameter c_d, m, with --cs (default: the nominal design)");
DEFINE_string(out, "", "output folder (created if needed), required");
DEFINE_int32(case, 0,
             "DLC 1.1 wind case, 1..11 with the shipped config (mean wind 4, 6, ..., 24 m/s)");
DEFINE_string(source, "rom", "linear models: rom, lin:DIR or mat:FILE (default: rom)");
DEFINE_string(extrapolation, "linear",
              "outside the training winds: linear, pchip, clamp or error (default: linear)");
DEFINE_string(plant_interp, "linear",
              "over the plant grid, with --cs/--cd: linear or cubic (default: linear)");
DEFINE_string(torque_feedback, "remove",
              "lin:DIR and mat:FILE: remove the generator-torque feedback ServoDyn's "
              "law left in A (the open-loop model power is booked on), or keep the "
              "model as the file holds it (closed loop: wrong for power); not for rom, "
              "which is open loop (default: remove)");
DEFINE_string(reduction, "truncate",
              "lin:DIR only, dropped states: truncate (as WEIS) or residualize "
              "(default: truncate)");

// A string flag: one value for solve and evaluate, a list for sweep and
// optimize (gflags gives a flag one type for every command).
DEFINE_string(theta_max_deg, "",
              "platform pitch bound Theta_p,max, deg, in (0, 45]; sweep, optimize: a comma "
              "list of distinct bounds (default: the config's "
              "constraints.platform_pitch_max_deg)");

// A flag whose default comes from the config is read only when given
// (FlagGiven); its gflags default is never used.
DEFINE_double(omega_max_radps, 0,
              "generator speed bound, rad/s, > 0 (default: the config's "
              "constraints.gen_speed_max_radps)");
DEFINE_int32(threads, 0,
             "worker threads, 0 = all hardware threads (default: linearize: the config's "
             "linearization.threads; evaluate: all hardware threads, for the wind cases of one "
             "plant; sweep: the same per process, under MPI the host's hardware threads "
             "divided by its ranks)");

namespace fowtccd::cli {

namespace {

double ThetaBound(const std::string& token) {
  double v = 0;
  if (!ParseDouble(token, &v)) {
    throw FlagError("theta_max_deg", "expected a bound in (0, 45] deg, got '" + token + "'");
  }
  if (!(v > 0 && v <= 45)) {
    throw FlagError("theta_max_deg", "expected a bound in (0, 45] deg, got " + Num(v));
  }
  return v;
}

}  // namespace

std::optional<double> ThetaMaxFromFlags() {
  if (!FlagGiven("theta_max_deg")) return std::nullopt;
  return ThetaBound(FLAGS_theta_max_deg);
}

std::vector<double> ThetaMaxListFromFlags(double fallback) {
  if (!FlagGiven("theta_max_deg")) return {fallback};
  std::vector<double> out;
  std::string s = FLAGS_theta_max_deg;
  size_t start = 0;
  while (true) {
    const size_t comma = s.find(',', start);
    const double v = ThetaBound(s.substr(start, comma - start));
    for (double u : out) {
      if (u == v) throw FlagError("theta_max_deg", "bound " + Num(v) + " given twice");
    }
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::optional<double> OmegaMaxFromFlags() {
  if (!FlagGiven("omega_max_radps")) return std::nullopt;
  if (!(FLAGS_omega_max_radps > 0) || !std::isfinite(FLAGS_omega_max_radps)) {
    throw FlagError("omega_max_radps",
                    "expected a positive speed in rad/s, got " + Num(FLAGS_omega_max_radps));
  }
  return FLAGS_omega_max_radps;
}

int ThreadsFromFlags(int fallback) {
  if (!FlagGiven("threads")) return fallback;
  if (!(FLAGS_threads >= 0 && FLAGS_threads <= 1024)) {
    throw FlagError("threads", "expected 0 (all hardware threads) .. 1024, got " +
                                   std::to_string(FLAGS_threads));
  }
  if (FLAGS_threads > 0) return FLAGS_threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

bool FlagGiven(const char* name) {
  return !gflags::GetCommandLineFlagInfoOrDie(name).is_default;
}

std::string FlagName(const std::string& gflags_name) {
  std::string s = "--" + gflags_name;
  for (char& c : s) {
    if (c == '_') c = '-';
  }
  return s;
}

UsageError FlagError(const char* name, const std::string& message) {
  return UsageError(FlagName(name) + ": " + message);
}

LpvOptions LpvOptionsFromFlags() {
  LpvOptions lo;
  lo.extrapolation =
      ForFlag("extrapolation", [] { return ParseExtrapolation(FLAGS_extrapolation); });
  return lo;
}

StudyConfig LoadConfigFromFlags() {
  if (FlagGiven("config") && FLAGS_config.empty()) {
    throw FlagError("config", "expected a study YAML file, got an empty path");
  }
  return LoadStudyConfig(ConfigPathFromFlags());
}

void PlantFromFlags(const StudyConfig& config, double* cs, double* cd) {
  if (FlagGiven("cs") != FlagGiven("cd")) {
    throw InputError("--cs and --cd go together: give both or neither");
  }
  if (!FlagGiven("cs")) {
    *cs = config.platform.nominal_column_spacing_m;
    *cd = config.platform.nominal_column_diameter_m;
    return;
  }
  if (!(FLAGS_cs > 0) || !std::isfinite(FLAGS_cs)) {
    throw FlagError("cs", "expected a positive length in m, got " + Num(FLAGS_cs));
  }
  if (!(FLAGS_cd > 0) || !std::isfinite(FLAGS_cd)) {
    throw FlagError("cd", "expected a positive length in m, got " + Num(FLAGS_cd));
  }
  *cs = FLAGS_cs;
  *cd = FLAGS_cd;
}

int CaseFromFlags(const StudyConfig& config) {
  const int n = static_cast<int>(config.wind_cases.mean_speeds_mps.size());
  if (FLAGS_case < 1 || FLAGS_case > n) {
    throw FlagError("case", "expected a wind case 1.." + std::to_string(n) +
                                " (the config's wind_cases), got " + std::to_string(FLAGS_case));
  }
  return FLAGS_case;
}

LpvSource SourceFromFlags() {
  return ForFlag("source", [] { return ParseLpvSource(FLAGS_source); });
}

SourceOptions SourceOptionsFromFlags(const StudyConfig& config, const LpvSource& source) {
  SourceOptions o;
  if (FlagGiven("cs") || FlagGiven("cd")) {
    double cs, cd;
    PlantFromFlags(config, &cs, &cd);
    if (source.kind != LpvSource::Kind::kRom) {
      throw InputError("--cs/--cd: source " + source.Describe() +
                       " holds one design; a plant design needs --source=rom");
    }
    o.plant = std::make_pair(cs, cd);
  } else if (FlagGiven("plant_interp")) {
    throw FlagError("plant_interp", "interpolates over the plant grid; give --cs and --cd");
  }
  o.plant_interpolation =
      ForFlag("plant_interp", [] { return ParsePlantInterpolation(FLAGS_plant_interp); });
  if (FlagGiven("torque_feedback") && source.kind == LpvSource::Kind::kRom) {
    // A flag given where it has no effect is an error (as --reduction).
    throw FlagError("torque_feedback",
                    "applies to lin:DIR and mat:FILE sources (OpenFAST linearizations); "
                    "the ROM is open loop");
  }
  o.torque_feedback = ForFlag("torque_feedback",
                              [] { return ParseTorqueFeedbackMode(FLAGS_torque_feedback); });
  if (FlagGiven("reduction") && source.kind != LpvSource::Kind::kLin) {
    throw FlagError("reduction", "applies to lin:DIR sources only, not " + source.Describe());
  }
  if (FLAGS_reduction == "truncate") {
    o.reduction = StateReduction::kTruncate;
  } else if (FLAGS_reduction == "residualize") {
    o.reduction = StateReduction::kResidualize;
  } else {
    throw FlagError("reduction", "expected truncate or residualize, got '" + FLAGS_reduction + "'");
  }
  return o;
}

std::string OutFromFlags() {
  if (FLAGS_out.empty()) throw InputError("--out=DIR is required");
  if (std::filesystem::exists(FLAGS_out) && !std::filesystem::is_directory(FLAGS_out)) {
    throw FlagError("out", FLAGS_out + " exists and is not a folder");
  }
  return FLAGS_out;
}

std::string SummaryText(nlohmann::json summary) {
  summary["fowtccd_version"] = Version();
  return summary.dump(2) + "\n";
}

nlohmann::json Finite(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string Csv(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string CsvOrEmpty(bool have, double v) {
  if (!have) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return Csv(v);
}

namespace {

std::vector<std::string> SplitComma(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

std::pair<double, double> PositivePair(const char* flag, const std::string& what) {
  const std::string value = gflags::GetCommandLineFlagInfoOrDie(flag).current_value;
  const std::vector<std::string> parts = SplitComma(value);
  double a = 0, b = 0;
  if (parts.size() != 2 || !ParseDouble(parts[0], &a) || !ParseDouble(parts[1], &b) ||
      !(a > 0) || !(b > 0) || !std::isfinite(a) || !std::isfinite(b)) {
    throw FlagError(flag, "expected " + what + ", got '" + value + "'");
  }
  return {a, b};
}

void RunPlotScript(const std::string& command, const std::string& script,
                   const std::string& written) {
  const int status = std::system(command.c_str());
  std::string how;
  if (status == -1) {
    how = "could not be started";
  } else if (WIFEXITED(status)) {
    if (WEXITSTATUS(status) == 0) return;
    how = "exit status " + std::to_string(WEXITSTATUS(status));
  } else if (WIFSIGNALED(status)) {
    how = "killed by signal " + std::to_string(WTERMSIG(status));
  } else {
    how = "wait status " + std::to_string(status);
  }
  throw FlagError("plot", script + " failed (" + how + "); " + written + " are written");
}

std::string ConfigPathFromFlags() {
  return FLAGS_config.empty() ? DefaultConfigPath() : FLAGS_config;
}

FolderLock PrepareOuterLoopFolderForFlag(const std::string& dir) {
  return ForFlag("out", [&] { return PrepareOuterLoopFolder(dir); });
}

StudyConfig CostedFromFlags(const StudyConfig& config) {
  StudyConfig costed = config;
  if (FlagGiven("cost_factors")) {
    std::tie(costed.cost.spacing_cost_factor, costed.cost.diameter_cost_factor) =
        PositivePair("cost_factors", "FS,FD, both > 0");
    for (double f : {costed.cost.spacing_cost_factor, costed.cost.diameter_cost_factor}) {
      if (!(f <= kMaxCostFactor)) {
        throw FlagError("cost_factors", "expected FS,FD in (0, " + Num(kMaxCostFactor) +
                                            "], got '" + FLAGS_cost_factors + "'");
      }
    }
  }
  return costed;
}

nlohmann::json TorqueFeedbackJson(const LpvSource& source, const SourceOptions& options,
                                  const TorqueFeedbackReport& removed) {
  if (source.kind == LpvSource::Kind::kRom) {
    return {{"mode", "not applicable (the ROM is open loop)"}};
  }
  nlohmann::json j = {{"mode", TorqueFeedbackModeName(options.torque_feedback)}};
  if (options.torque_feedback == TorqueFeedbackMode::kRemove) {
    nlohmann::json rows = nlohmann::json::array();
    for (const TorqueFeedbackPoint& p : removed.points) {
      rows.push_back({{"wind_mps", p.wind_mps},
                      {"gain_Nm_s_per_rad", p.gain_Nm_s_per_rad},
                      {"drivetrain_mismatch", p.drivetrain_mismatch}});
    }
    j["removed"] = rows;
  }
  return j;
}

nlohmann::json EvaluateSummary(const StudyConfig& config, const PlantEvaluator& evaluator,
                               const PlantEvaluation& e, double cs, double cd) {
  const PlantRecord& rec = e.record;
  const double capex =
      evaluator.capital().ScaledPerKw(cs, cd, ConfiguredCostFactors(config.cost));
  nlohmann::json j = {{"cs_m", cs},
                      {"cd_m", cd},
                      {"feasible", rec.design_feasible},
                      {"reason", rec.reason},
                      {"aep_MWh", nullptr},
                      {"capex_per_kW", capex},
                      {"opex_per_kW_yr", config.cost.opex_per_kw_yr},
                      {"lcoe_per_MWh", nullptr},
                      {"n_infeasible_cases", nullptr},
                      {"n_replays_not_consistent", nullptr},
                      {"n_cases_above_ceiling", nullptr},
                      {"elapsed_s", rec.elapsed_s}};
  if (e.economics) {
    int not_consistent = 0, above_ceiling = 0;
    for (const SolveRecord& r : rec.solves) {
      const bool optimal = r.status == OcpStatus::kOptimal;
      not_consistent += optimal && r.replay_verdict != "consistent";
      above_ceiling += optimal && r.avg_power_W > r.power_ceiling_W;
    }
    j["aep_MWh"] = e.economics->aep_MWh;
    j["lcoe_per_MWh"] = Finite(e.economics->lcoe_per_MWh);
    j["n_infeasible_cases"] = e.economics->infeasible_cases;
    j["n_replays_not_consistent"] = not_consistent;
    j["n_cases_above_ceiling"] = above_ceiling;
  }
  return j;
}

}  // namespace fowtccd::cli
