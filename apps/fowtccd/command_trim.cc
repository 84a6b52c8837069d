#include <algorithm>
#include <iostream>
#include <sstream>

#include "apps/fowtccd/cli_common.h"
#include "apps/fowtccd/commands.h"
#include "core/linear/linearize.h"
#include "core/util/error.h"
#include "core/util/staged_output.h"

namespace fowtccd::cli {

namespace {

double Median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(),
                         [](double x) { return !std::isfinite(x); }),
          v.end());
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json PlatformJson(const PlatformProperties& p) {
  return {{"displaced_volume_m3", p.displaced_volume_m3},
          {"hull_steel_mass_kg", p.hull_steel_mass_kg},
          {"seawater_ballast_mass_kg", p.seawater_ballast_mass_kg},
          {"platform_mass_kg", p.mass_kg},
          {"cg_z_m", p.cg_z_m},
          {"pitch_inertia_cg_kgm2", p.pitch_inertia_cg_kgm2},
          {"added_pitch_inertia_kgm2", p.added_pitch_inertia_kgm2},
          {"pitch_stiffness_Nmprad", p.pitch_stiffness_Nmprad},
          {"hydrostatic_pitch_stiffness_Nmprad",
           p.hydrostatic_pitch_stiffness_Nmprad},
          {"gravity_pitch_stiffness_Nmprad", p.gravity_pitch_stiffness_Nmprad},
          {"mooring_pitch_stiffness_Nmprad", p.mooring_pitch_stiffness_Nmprad},
          {"mooring_vertical_load_N", p.mooring_vertical_load_N},
          {"steel_calibration", p.steel_calibration},
          {"inertia_calibration", p.inertia_calibration},
          {"added_mass_calibration", p.added_mass_calibration}};
}

}  // namespace

int RunTrim() {
  const StudyConfig config = LoadConfigFromFlags();
  double cs, cd;
  PlantFromFlags(config, &cs, &cd);
  StagedOutput out(OutFromFlags());
  const FowtModel model(config, LoadRotorPerformance(config), cs, cd);
  nlohmann::json summary;
  summary["column_spacing_m"] = cs;
  summary["column_diameter_m"] = cd;
  summary["platform"] = PlatformJson(model.platform());
  std::string why;
  const bool stable = model.StaticallyStable(&why);
  summary["statically_stable"] = stable;
  if (!stable) {
    summary["reason"] = why;
    out.Add("summary.json", SummaryText(summary));
    out.Commit();
    std::cerr << "fowtccd trim: design c_s=" << cs << " m, c_d=" << cd
              << " m is statically unstable (" << why
              << "); summary.json only\n";
    return 0;
  }
  std::ostringstream csv;
  csv << "wind_mps,rotor_speed_radps,gen_torque_Nm,blade_pitch_rad,"
         "platform_pitch_rad,tower_defl_m,thrust_N,power_W,twr_bs_fxt_N,"
         "twr_bs_myt_Nm,twr_bs_mxt_Nm,tip_speed_ratio,region,"
         "platform_pitch_period_s,platform_pitch_damping_ratio,tower_fa_freq_hz,"
         "trim_residual,"
         "rotor_table_extrapolated\n";
  std::vector<double> periods, tower_freqs;
  double rated_power_sum = 0;
  int rated_count = 0;
  double max_rotor_speed = 0;
  std::vector<double> extrapolated;
  for (double w : config.linearization.wind_speeds_mps) {
    const TrimResult t = Trim(model, w);
    if (!t.ok) throw InputError(t.message);
    const OperatingPoint& op = t.point;
    const LinearModel lm = Linearize(model, op);
    const ModalSummary modes = AnalyzeModes(lm.A);
    const double rotor_speed = op.x[kGenSpeed] / config.drivetrain.gearbox_ratio;
    max_rotor_speed = std::max(max_rotor_speed, rotor_speed);
    const double period = 1.0 / modes.platform_pitch_freq_hz;
    periods.push_back(period);
    tower_freqs.push_back(modes.tower_fa_freq_hz);
    if (op.region == Region::kAboveRated) {
      rated_power_sum += op.y[kOutGenPower];
      ++rated_count;
    }
    if (op.rotor_table_extrapolated) extrapolated.push_back(w);
    csv << Csv(w) << "," << Csv(rotor_speed) << "," << Csv(op.u[kGenTorque])
        << "," << Csv(op.u[kBladePitch]) << "," << Csv(op.x[kPitch]) << ","
        << Csv(op.x[kTowerDefl]) << "," << Csv(op.y[kOutRotorThrust]) << ","
        << Csv(op.y[kOutGenPower]) << "," << Csv(op.y[kOutTwrBsFxt]) << ","
        << Csv(op.y[kOutTwrBsMyt]) << "," << Csv(op.y[kOutTwrBsMxt]) << ","
        << Csv(op.y[kOutTsr]) << "," << RegionName(op.region) << ","
        << Csv(period) << "," << Csv(modes.platform_pitch_damping_ratio) << ","
        << Csv(modes.tower_fa_freq_hz) << ","
        << Csv(op.residual) << "," << (op.rotor_table_extrapolated ? 1 : 0)
        << "\n";
  }
  summary["rated_power_W"] =
      Finite(rated_count ? rated_power_sum / rated_count : std::nan(""));
  summary["rated_wind_mps"] = Finite(RatedWindSpeed(model));
  summary["max_rotor_speed_radps"] = max_rotor_speed;
  summary["platform_pitch_period_s"] = Finite(Median(periods));
  summary["platform_pitch_period_range_s"] = {
      Finite(*std::min_element(periods.begin(), periods.end())),
      Finite(*std::max_element(periods.begin(), periods.end()))};
  summary["tower_fa_freq_hz"] = Finite(Median(tower_freqs));
  summary["rotor_table_extrapolated_winds_mps"] = extrapolated;
  summary["n_operating_points"] = config.linearization.wind_speeds_mps.size();
  out.Add("operating_points.csv", csv.str());
  out.Add("summary.json", SummaryText(summary));
  out.Commit();
  if (!extrapolated.empty()) {
    std::cerr << "fowtccd trim: warning: rotor table extrapolated (tip-speed "
                 "ratio outside the table) at "
              << extrapolated.size() << " wind speed(s), see summary.json\n";
  }
  return 0;
}

}  // namespace fowtccd::cli
