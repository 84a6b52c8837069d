#include "core/model/fowt_model.h"

#include "core/util/error.h"

namespace fowtccd {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

const std::array<std::string, kNumStates>& StateNames() {
  static const std::array<std::string, kNumStates> names = {
      "platform_pitch_rate_radps", "platform_pitch_rad", "tower_vel_mps",
      "tower_defl_m", "gen_speed_radps"};
  return names;
}

const std::array<std::string, kNumControls + 1>& InputNames() {
  static const std::array<std::string, kNumControls + 1> names = {
      "wind_mps", "gen_torque_Nm", "blade_pitch_rad"};
  return names;
}

const std::array<std::string, kNumOutputs>& OutputNames() {
  static const std::array<std::string, kNumOutputs> names = {
      "gen_power_W",   "gen_speed_radps", "platform_pitch_rad",
      "rotor_thrust_N", "twr_bs_fxt_N",   "twr_bs_myt_Nm",
      "twr_bs_mxt_Nm", "rotor_torque_Nm", "tip_speed_ratio",
      "rotor_wind_mps"};
  return names;
}

FowtParameters MakeFowtParameters(const StudyConfig& c,
                                  const PlatformProperties& pf) {
  FowtParameters p;
  const TowerConfig& t = c.tower;
  const RnaConfig& rna = c.rna;
  p.gravity = c.environment.gravity_mps2;
  p.air_density = c.environment.air_density_kgpm3;
  p.rotor_radius = c.rotor.tip_radius_m;
  p.rotor_area = kPi * p.rotor_radius * p.rotor_radius;
  p.hub_height = c.rotor.hub_height_m;
  p.shaft_tilt_rad = c.rotor.shaft_tilt_deg * kPi / 180;
  p.gearbox_ratio = c.drivetrain.gearbox_ratio;
  p.gen_efficiency = c.drivetrain.generator_efficiency;
  p.drivetrain_inertia = c.rotor.rotor_inertia_kgm2 +
                         p.gearbox_ratio * p.gearbox_ratio *
                             c.drivetrain.generator_inertia_kgm2;
  // Rigid pitch inertia about SWL: platform + added + tower + RNA (point).
  p.m11 = pf.pitch_inertia_swl_kgm2 + pf.added_pitch_inertia_kgm2 +
          t.pitch_inertia_swl_kgm2 +
          rna.mass_kg * (rna.cg_height_m * rna.cg_height_m +
                         rna.cg_upwind_m * rna.cg_upwind_m);
  p.m12 = t.coupling_mass_kgm;
  p.m22 = t.modal_mass_kg;
  p.c55 = pf.pitch_stiffness_Nmprad;
  p.k12 = t.coupling_stiffness_Nprad;
  p.k22 = t.modal_stiffness_Npm;
  p.c22 = 2 * t.damping_ratio * std::sqrt(t.modal_stiffness_Npm * t.modal_mass_kg);
  p.bq = pf.quadratic_pitch_drag_Nms2;
  p.overhang_moment = -p.gravity * rna.mass_kg * rna.cg_upwind_m;
  p.tower_base_height = t.base_height_m;
  p.tower_top_height = t.top_height_m;
  p.mode_slope_top = t.mode_slope_top_1pm;
  p.top_mass = t.mass_kg + rna.mass_kg;
  p.first_moment_swl = t.mass_kg * t.cg_height_m + rna.mass_kg * rna.cg_height_m;
  p.modal_first_moment = t.modal_first_moment_kg + rna.mass_kg;
  const double arm_rna = rna.cg_height_m - t.base_height_m;
  p.base_arm_moment = t.mass_kg * (t.cg_height_m - t.base_height_m) +
                      rna.mass_kg * arm_rna;
  p.base_arm_z_moment = t.moment_arm_base_kgm +
                        rna.mass_kg * rna.cg_height_m * arm_rna;
  p.base_arm_modal_moment = t.modal_moment_arm_base_kgm + rna.mass_kg * arm_rna;
  p.rna_mass = rna.mass_kg;
  p.rna_upwind = rna.cg_upwind_m;
  p.tower_drag_factor =
      0.5 * p.air_density * t.drag_coefficient * t.drag_area_m2;
  p.tower_drag_height = t.drag_center_height_m;
  p.tower_drag_mode = t.drag_center_mode_value;
  return p;
}

std::shared_ptr<const RotorPerformance> LoadRotorPerformance(
    const StudyConfig& config) {
  return std::make_shared<const RotorPerformance>(
      RotorPerformance::ReadRosco(config.rotor.performance_table));
}

FowtModel::FowtModel(const StudyConfig& config,
                     std::shared_ptr<const RotorPerformance> rotor,
                     double column_spacing_m, double column_diameter_m)
    : config_(config),
      rotor_(std::move(rotor)),
      platform_(ComputePlatform(config, column_spacing_m, column_diameter_m)),
      params_(MakeFowtParameters(config, platform_)) {}

bool FowtModel::StaticallyStable(std::string* reason) const {
  std::string why;
  if (!platform_.ballast_feasible) {
    why = platform_.problem;
  } else if (!(params_.c55 > 0)) {
    why = "no static pitch stability: C55 = " + Num(params_.c55 / 1e9) +
          " GN m/rad (hydrostatic " +
          Num(platform_.hydrostatic_pitch_stiffness_Nmprad / 1e9) +
          ", gravity " + Num(platform_.gravity_pitch_stiffness_Nmprad / 1e9) +
          ", mooring " + Num(platform_.mooring_pitch_stiffness_Nmprad / 1e9) +
          ")";
  } else if (!(params_.c55 * params_.k22 - params_.k12 * params_.k12 > 0)) {
    why = "pitch-tower stiffness matrix not positive definite";
  }
  if (reason) *reason = why;
  return why.empty();
}

}  // namespace fowtccd
