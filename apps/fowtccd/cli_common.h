// Shared pieces of the fowtccd commands: flags, config loading, JSON helpers.
#ifndef FOWTCCD_APPS_FOWTCCD_CLI_COMMON_H_
#define FOWTCCD_APPS_FOWTCCD_CLI_COMMON_H_

#include <gflags/gflags.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/config/study_config.h"
#include "core/lpv/lpv_model.h"
#include "core/lpv/lpv_source.h"

DECLARE_string(config);
DECLARE_double(cs);
DECLARE_double(cd);
DECLARE_string(out);
DECLARE_int32(threads);
DECLARE_string(source);
DECLARE_string(extrapolation);
DECLARE_string(plant_interp);
DECLARE_string(reduction);

namespace fowtccd::cli {

// Whether flag `name` (gflags spelling, e.g. "theta_max_deg") was set on the
// command line, whatever its value.
bool FlagGiven(const char* name);

// --config, or the shipped default.
StudyConfig LoadConfigFromFlags();

// The plant design from --cs/--cd (both or neither; default: nominal).
// Throws InputError for one without the other or non-positive values.
void PlantFromFlags(const StudyConfig& config, double* cs, double* cd);

// --cs/--cd (optional plant), --plant-interp and --reduction.
SourceOptions SourceOptionsFromFlags(const StudyConfig& config);

// --extrapolation.
LpvOptions LpvOptionsFromFlags();

// --out, required.
std::string OutFromFlags();

// A JSON number, or null when not finite (JSON has no NaN).
nlohmann::json Finite(double v);

// Formats a double for CSV with round-trip precision.
std::string Csv(double v);

}  // namespace fowtccd::cli

#endif  // FOWTCCD_APPS_FOWTCCD_CLI_COMMON_H_
