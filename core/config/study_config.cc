#include "core/config/study_config.h"

#include <cmath>
#include <iterator>
#include <vector>

#include "core/config/yaml_section.h"
#include "core/util/error.h"

namespace fowtccd {

std::vector<double> AxisGrid::Values() const {
  std::vector<double> v(count);
  for (int i = 0; i < count; ++i) {
    v[i] = count == 1 ? min : min + (max - min) * i / (count - 1);
  }
  if (count > 1) v.back() = max;  // exactly max (the formula can miss it by an ulp)
  return v;
}

namespace {

const Range kPos = Range::Positive();
const Range kNonNeg = Range::NonNegative();

AxisGrid ReadAxis(const YamlSection& s, const std::string& key,
                  const Range& range) {
  const YamlSection a = s.Section(key);
  AxisGrid g{a.Number("min", range), a.Number("max", range),
             a.Integer("count", 1, 1000)};
  if (g.count > 1 && !(g.max > g.min)) {
    throw InputError(a.Where("max", "must be greater than min (" +
                                        Num(g.min) + ")"));
  }
  a.Finish();
  return g;
}

void RequireIncreasing(const YamlSection& s, const std::string& key,
                       const std::vector<double>& v) {
  for (size_t i = 1; i < v.size(); ++i) {
    if (!(v[i] > v[i - 1])) {
      throw InputError(s.Where(key, "must be strictly increasing (entry " +
                                        std::to_string(i) + ")"));
    }
  }
}

// cost.capital_model and the keys of that model alone: the other model's
// keys are refused (a value that would be ignored).
void ReadCapitalModel(const YamlSection& s, CostConfig* k) {
  const bool table = s.Choice("capital_model", {"paper_table", "steel_mass"}) == "paper_table";
  k->capital_model = table ? CapitalModel::kPaperTable : CapitalModel::kSteelMass;
  const char* mine[] = {"capital_table"};
  const char* steel[] = {"capital_at_min_plant_per_kw", "capital_at_max_plant_per_kw"};
  for (const char* key : table ? std::vector<const char*>(std::begin(steel), std::end(steel))
                               : std::vector<const char*>(std::begin(mine), std::end(mine))) {
    if (s.Has(key)) {
      throw InputError(s.Where(key, std::string("only with capital_model: ") +
                                        (table ? "steel_mass" : "paper_table") +
                                        " (this file has capital_model: " +
                                        (table ? "paper_table" : "steel_mass") + ")"));
    }
  }
  if (table) {
    try {
      k->capital_table = ReadCapitalCostTable(s.PathValue("capital_table"));
    } catch (const InputError& e) {
      throw InputError(s.Where("capital_table", e.what()));
    }
    return;
  }
  const Range positive = Range::Positive();
  k->capital_at_min_plant_per_kw = s.Number("capital_at_min_plant_per_kw", positive);
  k->capital_at_max_plant_per_kw = s.Number("capital_at_max_plant_per_kw", positive);
  if (!(k->capital_at_max_plant_per_kw > k->capital_at_min_plant_per_kw)) {
    throw InputError(s.Where("capital_at_max_plant_per_kw",
                             "must be greater than capital_at_min_plant_per_kw (" +
                                 Num(k->capital_at_min_plant_per_kw) + ")"));
  }
}

}  // namespace

StudyConfig LoadStudyConfig(const std::string& path) {
  const YamlSection root = YamlSection::LoadFile(path);
  StudyConfig c;
  c.source_file = path;
  if (root.Integer("schema_version", 1, 1000) != 1) {
    throw InputError(root.Where("schema_version",
                                "this fowtccd reads schema_version 1"));
  }
  c.name = root.String("name");

  {
    const YamlSection s = root.Section("environment");
    c.environment = {s.Number("gravity_mps2", Range::Closed(9, 10.5)),
                     s.Number("air_density_kgpm3", Range::Closed(0.5, 2)),
                     s.Number("water_density_kgpm3", Range::Closed(900, 1100))};
    s.Finish();
  }
  const YamlSection turbine = root.Section("turbine");
  {
    const YamlSection s = turbine.Section("rotor");
    c.rotor.performance_table = s.PathValue("performance_table");
    c.rotor.tip_radius_m = s.Number("tip_radius_m", Range::Closed(1, 500));
    c.rotor.hub_height_m = s.Number("hub_height_m", Range::Closed(1, 1000));
    c.rotor.shaft_tilt_deg = s.Number("shaft_tilt_deg", Range::Closed(0, 20));
    c.rotor.rotor_inertia_kgm2 = s.Number("rotor_inertia_kgm2", kPos);
    s.Finish();
  }
  {
    const YamlSection s = turbine.Section("drivetrain");
    c.drivetrain = {s.Number("gearbox_ratio", Range::Closed(1, 1000)),
                    s.Number("generator_efficiency", {0, 1, true, false}),
                    s.Number("generator_inertia_kgm2", kNonNeg)};
    s.Finish();
  }
  {
    const YamlSection s = turbine.Section("schedule");
    auto& d = c.schedule;
    d.rated_power_W = s.Number("rated_power_W", kPos);
    d.rated_gen_speed_radps = s.Number("rated_gen_speed_radps", kPos);
    d.min_gen_speed_radps = s.Number("min_gen_speed_radps", kNonNeg);
    d.optimal_tsr = s.Number("optimal_tsr", Range::Closed(1, 20));
    d.fine_pitch_rad = s.Number("fine_pitch_rad", Range::Closed(-0.2, 0.5));
    d.max_pitch_rad = s.Number("max_pitch_rad", Range::Closed(0, 1.6));
    d.cut_in_wind_mps = s.Number("cut_in_wind_mps", kPos);
    d.cut_out_wind_mps = s.Number("cut_out_wind_mps", kPos);
    try {
      d.peak_shaving = ReadPeakShavingTable(s.PathValue("peak_shaving_table"));
    } catch (const InputError& e) {
      throw InputError(s.Where("peak_shaving_table", e.what()));
    }
    if (!(d.min_gen_speed_radps < d.rated_gen_speed_radps)) {
      throw InputError(s.Where("min_gen_speed_radps",
                               "must be below rated_gen_speed_radps (" +
                                   Num(d.rated_gen_speed_radps) + ")"));
    }
    if (!(d.cut_in_wind_mps < d.cut_out_wind_mps)) {
      throw InputError(s.Where("cut_out_wind_mps",
                               "must be above cut_in_wind_mps"));
    }
    if (!(d.max_pitch_rad > d.fine_pitch_rad)) {
      throw InputError(s.Where("max_pitch_rad", "must exceed fine_pitch_rad"));
    }
    s.Finish();
  }
  {
    const YamlSection s = turbine.Section("rna");
    c.rna = {s.Number("mass_kg", kPos), s.Number("cg_height_m", kPos),
             s.Number("cg_upwind_m", Range::Closed(-50, 50))};
    s.Finish();
  }
  turbine.Finish();
  {
    const YamlSection s = root.Section("tower");
    auto& t = c.tower;
    t.base_height_m = s.Number("base_height_m", Range::Closed(-50, 500));
    t.top_height_m = s.Number("top_height_m", kPos);
    t.mass_kg = s.Number("mass_kg", kPos);
    t.cg_height_m = s.Number("cg_height_m", kPos);
    t.damping_ratio = s.Number("damping_ratio", Range::Closed(0, 0.5));
    t.modal_mass_kg = s.Number("modal_mass_kg", kPos);
    t.modal_stiffness_Npm = s.Number("modal_stiffness_Npm", kPos);
    t.coupling_mass_kgm = s.Number("coupling_mass_kgm", kNonNeg);
    t.coupling_stiffness_Nprad =
        s.Number("coupling_stiffness_Nprad", Range::Closed(-1e12, 1e12));
    t.mode_slope_top_1pm = s.Number("mode_slope_top_1pm", kNonNeg);
    t.pitch_inertia_swl_kgm2 = s.Number("pitch_inertia_swl_kgm2", kPos);
    t.modal_first_moment_kg = s.Number("modal_first_moment_kg", kNonNeg);
    t.moment_arm_base_kgm = s.Number("moment_arm_base_kgm", kNonNeg);
    t.modal_moment_arm_base_kgm =
        s.Number("modal_moment_arm_base_kgm", kNonNeg);
    t.drag_coefficient = s.Number("drag_coefficient", Range::Closed(0, 3));
    t.drag_area_m2 = s.Number("drag_area_m2", kNonNeg);
    t.drag_center_height_m = s.Number("drag_center_height_m", kPos);
    t.drag_center_mode_value =
        s.Number("drag_center_mode_value", Range::Closed(0, 1));
    if (!(t.top_height_m > t.base_height_m)) {
      throw InputError(s.Where("top_height_m", "must exceed base_height_m"));
    }
    s.Finish();
  }
  {
    const YamlSection s = root.Section("platform");
    auto& p = c.platform;
    p.nominal_column_spacing_m = s.Number("nominal_column_spacing_m", kPos);
    p.nominal_column_diameter_m = s.Number("nominal_column_diameter_m", kPos);
    p.central_column_diameter_m = s.Number("central_column_diameter_m", kPos);
    p.draft_m = s.Number("draft_m", kPos);
    p.freeboard_m = s.Number("freeboard_m", kPos);
    p.pontoon_width_m = s.Number("pontoon_width_m", kPos);
    p.pontoon_height_m = s.Number("pontoon_height_m", kPos);
    p.pontoon_center_depth_m = s.Number("pontoon_center_depth_m", kPos);
    p.pontoon_inner_radius_m = s.Number("pontoon_inner_radius_m", kNonNeg);
    p.strut_diameter_m = s.Number("strut_diameter_m", kNonNeg);
    p.strut_height_m = s.Number("strut_height_m", Range::Closed(-100, 100));
    p.shell_thickness_m = s.Number("shell_thickness_m", Range::Closed(1e-3, 1));
    p.steel_density_kgpm3 = s.Number("steel_density_kgpm3", kPos);
    p.junction_volume_m3 = s.Number("junction_volume_m3", kNonNeg);
    p.hull_steel_mass_nominal_kg = s.Number("hull_steel_mass_nominal_kg", kPos);
    p.fixed_ballast_mass_kg = s.Number("fixed_ballast_mass_kg", kNonNeg);
    p.fixed_ballast_density_kgpm3 =
        s.Number("fixed_ballast_density_kgpm3", kPos);
    p.transition_piece_mass_kg = s.Number("transition_piece_mass_kg", kNonNeg);
    p.platform_mass_nominal_kg = s.Number("platform_mass_nominal_kg", kPos);
    p.pitch_inertia_cg_nominal_kgm2 =
        s.Number("pitch_inertia_cg_nominal_kgm2", kPos);
    p.added_pitch_inertia_nominal_kgm2 =
        s.Number("added_pitch_inertia_nominal_kgm2", kNonNeg);
    p.transverse_added_mass_coefficient =
        s.Number("transverse_added_mass_coefficient", Range::Closed(0, 5));
    p.end_added_mass_coefficient =
        s.Number("end_added_mass_coefficient", Range::Closed(0, 5));
    p.quadratic_pitch_drag_Nms2 = s.Number("quadratic_pitch_drag_Nms2", kNonNeg);
    p.max_static_pitch_deg =
        s.Number("max_static_pitch_deg", Range::Positive(45));
    p.hydrostatics = s.Choice("hydrostatics", {"geometric", "nominal"}) == "nominal"
                         ? Hydrostatics::kNominal
                         : Hydrostatics::kGeometric;
    p.wamit_hydrostatic_pitch_stiffness_Nmprad =
        s.Number("wamit_hydrostatic_pitch_stiffness_Nmprad", kPos);
    if (!(p.pontoon_center_depth_m < p.draft_m)) {
      throw InputError(
          s.Where("pontoon_center_depth_m", "must be shallower than draft_m"));
    }
    s.Finish();
  }
  {
    const YamlSection s = root.Section("mooring");
    c.mooring = {s.Number("pitch_stiffness_nominal_Nmprad", kNonNeg)};
    s.Finish();
  }
  {
    const YamlSection s = root.Section("plant_grid");
    c.plant_grid.column_spacing_m = ReadAxis(s, "column_spacing_m", kPos);
    c.plant_grid.column_diameter_m = ReadAxis(s, "column_diameter_m", kPos);
    s.Finish();
  }
  {
    const YamlSection s = root.Section("linearization");
    c.linearization.wind_speeds_mps =
        s.NumberList("wind_speeds_mps", Range::Closed(0.5, 80), 1);
    RequireIncreasing(s, "wind_speeds_mps", c.linearization.wind_speeds_mps);
    c.linearization.threads = s.Integer("threads", 0, 1024);
    s.Finish();
  }
  {
    const YamlSection s = root.Section("wind_cases");
    auto& w = c.wind_cases;
    w.mean_speeds_mps = s.NumberList("mean_speeds_mps", Range::Closed(0.5, 80), 1);
    w.seeds = s.IntegerList("seeds", 0, 2147483647, 1);
    if (w.seeds.size() != w.mean_speeds_mps.size()) {
      throw InputError(s.Where("seeds", "needs one seed per mean speed (" +
                                            std::to_string(
                                                w.mean_speeds_mps.size()) +
                                            "), got " +
                                            std::to_string(w.seeds.size())));
    }
    w.horizon_s = s.Number("horizon_s", Range::Closed(1, 1e5));
    w.time_step_s = s.Number("time_step_s", Range::Closed(1e-3, 10));
    if (w.horizon_s / w.time_step_s > kMaxWindSamples) {
      throw InputError(s.Where("time_step_s", "horizon_s / time_step_s = " +
                                                  Num(w.horizon_s / w.time_step_s) +
                                                  " samples, more than the " +
                                                  Num(kMaxWindSamples) + " a wind series may hold"));
    }
    w.turbulence_reference_intensity =
        s.Number("turbulence_reference_intensity", Range::Closed(0, 1));
    w.turbulence_scale_parameter_m =
        s.Number("turbulence_scale_parameter_m", kPos);
    s.Finish();
  }
  {
    const YamlSection s = root.Section("constraints");
    c.constraints = {s.Number("gen_speed_max_radps", kPos),
                     s.Number("platform_pitch_max_deg", Range::Positive(45)),
                     s.Number("gen_torque_max_Nm", kPos),
                     s.Number("blade_pitch_max_rad", Range::Closed(0, 1.6)),
                     s.Number("tower_base_shear_max_N", kPos),
                     s.Number("tower_base_ss_moment_max_Nm", kPos),
                     s.Number("bounds_start_s", Range::Closed(0, 1e5)),
                     s.Bool("output_bounds")};
    if (!(c.constraints.bounds_start_s < c.wind_cases.horizon_s)) {
      throw InputError(s.Where("bounds_start_s",
                               "must be below wind_cases.horizon_s (" +
                                   Num(c.wind_cases.horizon_s) +
                                   " s): no state or output bound would ever be enforced"));
    }
    s.Finish();
  }
  {
    const YamlSection s = root.Section("objective");
    c.objective = {s.Number("power_weight", kPos),
                   s.Number("torque_penalty", kNonNeg),
                   s.Number("pitch_penalty", kNonNeg),
                   s.Number("platform_pitch_penalty", kNonNeg),
                   s.Choice("control_penalty", {"deviation", "absolute"}) == "absolute"
                       ? ControlPenalty::kAbsolute
                       : ControlPenalty::kDeviation};
    s.Finish();
  }
  {
    const YamlSection s = root.Section("cost");
    CostConfig& k = c.cost;
    k.fixed_charge_rate = s.Number("fixed_charge_rate", Range::Closed(0, 1));
    k.wake_loss_factor = s.Number("wake_loss_factor", {0, 1, false, true});
    k.opex_per_kw_yr = s.Number("opex_per_kw_yr", kNonNeg);
    ReadCapitalModel(s, &k);
    k.spacing_cost_factor = s.Number("spacing_cost_factor", Range::Positive(kMaxCostFactor));
    k.diameter_cost_factor = s.Number("diameter_cost_factor", Range::Positive(kMaxCostFactor));
    k.weibull_shape = s.Number("weibull_shape", kPos);
    k.weibull_scale_mps = s.Number("weibull_scale_mps", kPos);
    const std::string w = s.Choice(
        "aep_weighting",
        {"trapezoid", "trapezoid_normalized", "pdf_normalized"});
    k.aep_weighting = w == "trapezoid" ? AepWeighting::kTrapezoid
                      : w == "trapezoid_normalized"
                          ? AepWeighting::kTrapezoidNormalized
                          : AepWeighting::kPdfNormalized;
    s.Finish();
  }
  {
    const YamlSection s = root.Section("solver");
    c.solver = {s.Integer("nodes", 3, kMaxSolverNodes),
                s.Choice("backend", {"ceres", "ipopt"})};
    s.Finish();
  }
  root.Finish();
  return c;
}

}  // namespace fowtccd
