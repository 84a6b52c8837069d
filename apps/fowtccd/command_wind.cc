// fowtccd wind: the DLC 1.1 rotor-effective wind of one case.
#include <sstream>

#include "apps/fowtccd/cli_common.h"
#include "apps/fowtccd/commands.h"
#include "core/util/error.h"
#include "core/util/staged_output.h"
#include "core/wind/turbulence.h"

namespace fowtccd::cli {

int RunWind() {
  const StudyConfig config = LoadConfigFromFlags();
  StagedOutput out(OutFromFlags());
  if (!FlagGiven("case")) throw InputError("--case=N is required");
  const TurbulenceOptions o = WindCaseOptions(config, CaseFromFlags(config));
  const WindSeries w = GenerateRotorEffectiveWind(o);
  std::ostringstream csv;
  csv << "t_s,wind_mps\n";
  for (size_t k = 0; k < w.t_s.size(); ++k) {
    csv << Csv(w.t_s[k]) << "," << Csv(w.speed_mps[k]) << "\n";
  }
  const double sigma = IecSigma1(o.reference_intensity, o.mean_speed_mps);
  const nlohmann::json s = {
      {"case", FLAGS_case},
      {"mean_speed_mps", o.mean_speed_mps},
      {"seed", o.seed},
      {"duration_s", o.duration_s},
      {"time_step_s", o.time_step_s},
      {"iec_sigma1_mps", sigma},
      {"series_mean_mps", w.Mean()},
      {"series_std_mps", w.StandardDeviation()},
      {"rotor_averaged_turbulence_intensity", w.StandardDeviation() / w.Mean()},
      {"model", "IEC 61400-1 ed.3 NTM, Kaimal, rotor-disk admittance"}};
  out.Add("wind.csv", csv.str());
  out.Add("summary.json", SummaryText(s));
  out.Commit();
  return 0;
}

}  // namespace fowtccd::cli
