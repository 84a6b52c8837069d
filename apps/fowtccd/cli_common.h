// Shared pieces of the fowtccd commands: flags, config loading, JSON helpers.
//
// gflags are process-global: every command sees every flag. main.cc rejects
// a flag a command does not take; the helpers here read and range-check the
// ones it does, before any expensive work. "Given or not" is gflags'
// is_default (FlagGiven), never a magic value.
#ifndef FOWTCCD_APPS_FOWTCCD_CLI_COMMON_H_
#define FOWTCCD_APPS_FOWTCCD_CLI_COMMON_H_

#include <gflags/gflags.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "apps/common/lpv_source.h"
#include "core/config/study_config.h"
#include "core/economics/aep.h"
#include "core/lpv/lpv_model.h"
#include "core/outer/plant_evaluation.h"
#include "core/outer/plant_record.h"
#include "core/util/folder_lock.h"
#include "core/util/error.h"

DECLARE_string(config);
DECLARE_double(cs);
DECLARE_double(cd);
DECLARE_string(out);
DECLARE_int32(case);
DECLARE_string(source);
DECLARE_string(extrapolation);
DECLARE_string(plant_interp);
DECLARE_string(reduction);
DECLARE_string(theta_max_deg);
DECLARE_double(omega_max_radps);
DECLARE_int32(threads);
DECLARE_string(cost_factors);
DECLARE_bool(plot);
DECLARE_bool(warm_start);

namespace fowtccd::cli {

// Whether flag `name` (gflags spelling, e.g. "theta_max_deg") was set on the
// command line, whatever its value.
bool FlagGiven(const char* name);

// "--theta-max-deg" for "theta_max_deg".
std::string FlagName(const std::string& gflags_name);

// An InputError "--flag: message".
UsageError FlagError(const char* name, const std::string& message);

// Runs f; an InputError from it is rethrown as FlagError(name, its message).
template <class F>
auto ForFlag(const char* name, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw FlagError(name, e.what());
  }
}

// --config, or the shipped default.
StudyConfig LoadConfigFromFlags();

// The plant design from --cs/--cd (both or neither; default: nominal).
// Throws InputError for one without the other or non-positive values.
void PlantFromFlags(const StudyConfig& config, double* cs, double* cd);

// --case, checked against the config's wind_cases (1..N).
int CaseFromFlags(const StudyConfig& config);

// --source.
LpvSource SourceFromFlags();

// --cs/--cd (optional plant; rom only), --plant-interp (only with a plant),
// --reduction (lin:DIR only) and --torque-feedback for `source`.
SourceOptions SourceOptionsFromFlags(const StudyConfig& config, const LpvSource& source);

// {"mode": "remove"|"keep"|"not applicable (...)", "removed": [{wind_mps,
// gain_Nm_s_per_rad, drivetrain_mismatch}, ...] (remove only)}.
nlohmann::json TorqueFeedbackJson(const LpvSource& source, const SourceOptions& options,
                                  const TorqueFeedbackReport& removed);

// --theta-max-deg, one platform-pitch bound in (0, 45] deg (solve,
// evaluate); nullopt when not given.
std::optional<double> ThetaMaxFromFlags();

// --theta-max-deg as a comma list of distinct bounds in (0, 45] deg (sweep,
// optimize), in the order given; {fallback} when not given.
std::vector<double> ThetaMaxListFromFlags(double fallback);

// --omega-max-radps, a positive, finite generator-speed bound in rad/s
// (solve, evaluate, sweep); nullopt when not given.
std::optional<double> OmegaMaxFromFlags();

// --threads of evaluate and sweep: N in 1..1024 as given, 0 every hardware
// thread, `fallback` when not given; anything else is a FlagError.
int ThreadsFromFlags(int fallback);

// --extrapolation.
LpvOptions LpvOptionsFromFlags();

// --out, required; an existing path must be a folder.
std::string OutFromFlags();

// summary.json's text: `summary` with "fowtccd_version" (fowtccd --version's
// version) added, indented by 2. Every command writes its summary.json so.
std::string SummaryText(nlohmann::json summary);

// A JSON number, or null when not finite (JSON has no NaN).
nlohmann::json Finite(double v);

// Formats a double for CSV with round-trip precision.
std::string Csv(double v);
// "" when !have, "inf"/"-inf" for infinities, else Csv(v).
std::string CsvOrEmpty(bool have, double v);

// "A,B" in `flag` with A, B finite and > 0; else FlagError naming `what`.
std::pair<double, double> PositivePair(const char* flag, const std::string& what);

// --plot's script: runs `command` (a shell command line); unless it exits
// with status 0, FlagError("plot") naming `script`, how it ended (exit
// status or signal) and that `written` are written.
void RunPlotScript(const std::string& command, const std::string& script,
                   const std::string& written);

// The config file --config names, or the shipped default's path.
std::string ConfigPathFromFlags();
// The outer loop's commands (sweep, optimize) share a folder and its store
// (core/outer/outer_loop_policy.h). PrepareOuterLoopFolder(dir) with its
// error as FlagError("out"); the caller keeps the returned lock while it
// writes the folder.
[[nodiscard]] FolderLock PrepareOuterLoopFolderForFlag(const std::string& dir);
// `config` with --cost-factors=FS,FD applied (when given).
StudyConfig CostedFromFlags(const StudyConfig& config);

// The summary.json object of `fowtccd evaluate` for one plant (without the
// version SummaryText adds): design check, AEP, capex at the config's cost
// factors, LCOE, infeasible cases, replays not consistent, cases above the
// power ceiling (null for an infeasible design).
nlohmann::json EvaluateSummary(const StudyConfig& config, const PlantEvaluator& evaluator,
                               const PlantEvaluation& e, double cs, double cd);

}  // namespace fowtccd::cli

#endif  // FOWTCCD_APPS_FOWTCCD_CLI_COMMON_H_
