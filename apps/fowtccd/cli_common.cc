#include "apps/fowtccd/cli_common.h"

#include <cmath>
#include <cstdio>

#include "core/util/error.h"
#include "core/io/openfast_lin.h"
#include "core/util/paths.h"

DEFINE_string(config, "", "study YAML file (default: data/iea15-volturnus-s.yaml)");
DEFINE_double(cs, 0.0, "column spacing c_s, m (default: the nominal design)");
DEFINE_double(cd, 0.0, "outer column diameter c_d, m (default: nominal)");
DEFINE_string(out, "", "output folder (created if needed)");
DEFINE_int32(threads, -1, "worker threads (default: the config's setting)");
DEFINE_string(source, "rom", "linear models: rom, lin:DIR or mat:FILE");
DEFINE_string(extrapolation, "linear",
              "outside the training winds: linear, pchip, clamp or error");
DEFINE_string(plant_interp, "linear", "over the plant grid: linear or cubic");
DEFINE_string(reduction, "truncate",
              "dropped .lin states: truncate (as WEIS) or residualize");


namespace fowtccd::cli {

bool FlagGiven(const char* name) {
  return !gflags::GetCommandLineFlagInfoOrDie(name).is_default;
}

LpvOptions LpvOptionsFromFlags() {
  LpvOptions lo;
  lo.extrapolation = ParseExtrapolation(FLAGS_extrapolation);
  return lo;
}

StudyConfig LoadConfigFromFlags() {
  return LoadStudyConfig(FLAGS_config.empty() ? DefaultConfigPath()
                                              : FLAGS_config);
}

void PlantFromFlags(const StudyConfig& config, double* cs, double* cd) {
  gflags::CommandLineFlagInfo ics, icd;
  gflags::GetCommandLineFlagInfo("cs", &ics);
  gflags::GetCommandLineFlagInfo("cd", &icd);
  if (ics.is_default != icd.is_default) {
    throw InputError("--cs and --cd go together: give both or neither");
  }
  if (ics.is_default) {
    *cs = config.platform.nominal_column_spacing_m;
    *cd = config.platform.nominal_column_diameter_m;
    return;
  }
  if (!(FLAGS_cs > 0) || !std::isfinite(FLAGS_cs)) {
    throw InputError("--cs: expected a positive length in m, got " +
                     Num(FLAGS_cs));
  }
  if (!(FLAGS_cd > 0) || !std::isfinite(FLAGS_cd)) {
    throw InputError("--cd: expected a positive length in m, got " +
                     Num(FLAGS_cd));
  }
  *cs = FLAGS_cs;
  *cd = FLAGS_cd;
}

SourceOptions SourceOptionsFromFlags(const StudyConfig& config) {
  SourceOptions o;
  gflags::CommandLineFlagInfo ics, icd;
  gflags::GetCommandLineFlagInfo("cs", &ics);
  gflags::GetCommandLineFlagInfo("cd", &icd);
  if (!ics.is_default || !icd.is_default) {
    double cs, cd;
    PlantFromFlags(config, &cs, &cd);
    o.plant = std::make_pair(cs, cd);
  }
  o.plant_interpolation = ParsePlantInterpolation(FLAGS_plant_interp);
  if (FLAGS_reduction == "truncate") {
    o.reduction = StateReduction::kTruncate;
  } else if (FLAGS_reduction == "residualize") {
    o.reduction = StateReduction::kResidualize;
  } else {
    throw InputError("--reduction: expected truncate or residualize, got '" +
                     FLAGS_reduction + "'");
  }
  return o;
}

std::string OutFromFlags() {
  if (FLAGS_out.empty()) throw InputError("--out=DIR is required");
  return FLAGS_out;
}

nlohmann::json Finite(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string Csv(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

}  // namespace fowtccd::cli
