// The study configuration: everything a fowtccd study needs, read from one
// YAML file (data/iea15-volturnus-s.yaml is the shipped default).
//
// All quantities are SI unless the field name says otherwise (`_deg`,
// `_per_kw`). Parsing is strict: unknown keys, missing keys, wrong types and
// out-of-range values are InputErrors naming the file, line and dotted key.
// A study file may name a `base:` file it overrides key by key
// (core/config/yaml_section.h: deep merge, chains, errors naming the file a
// value was written in). Paths inside a file are relative to that file's
// own folder.
#ifndef FOWTCCD_CORE_CONFIG_STUDY_CONFIG_H_
#define FOWTCCD_CORE_CONFIG_STUDY_CONFIG_H_

#include <string>
#include <vector>

#include "core/config/capital_cost_table.h"
#include "core/config/peak_shaving_table.h"

namespace fowtccd {

struct EnvironmentConfig {
  double gravity_mps2;
  double air_density_kgpm3;
  double water_density_kgpm3;
};

struct RotorConfig {
  std::string performance_table;  // resolved path, ROSCO Cp_Ct_Cq format
  double tip_radius_m;
  double hub_height_m;        // above still water level
  double shaft_tilt_deg;
  double rotor_inertia_kgm2;  // blades + hub about the shaft
};

struct DrivetrainConfig {
  double gearbox_ratio;
  double generator_efficiency;
  double generator_inertia_kgm2;  // about the high-speed shaft
};

// The stationary control schedule used to trim the model.
struct ScheduleConfig {
  double rated_power_W;           // electrical
  double rated_gen_speed_radps;
  double min_gen_speed_radps;
  double optimal_tsr;
  double fine_pitch_rad;
  double max_pitch_rad;           // trim fails above this
  double cut_in_wind_mps;
  double cut_out_wind_mps;
  PeakShavingTable peak_shaving;  // key peak_shaving_table: the file
};

struct RnaConfig {
  double mass_kg;
  double cg_height_m;  // above SWL
  double cg_upwind_m;  // horizontal offset of the CG upwind of the tower axis
};

struct TowerConfig {
  double base_height_m;
  double top_height_m;
  double mass_kg;
  double cg_height_m;
  double damping_ratio;
  double modal_mass_kg;               // includes the RNA at phi = 1
  double modal_stiffness_Npm;         // includes gravity softening
  double coupling_mass_kgm;           // M12 with platform pitch about SWL
  double coupling_stiffness_Nprad;    // K12 (gravity)
  double mode_slope_top_1pm;          // phi'(top), for tower-top moments
  double pitch_inertia_swl_kgm2;      // tower only, rigid, about SWL
  double modal_first_moment_kg;       // int mu phi dh (tower only)
  double moment_arm_base_kgm;         // int mu (z - z_base) z dh
  double modal_moment_arm_base_kgm;   // int mu phi (z - z_base) dh
  double drag_coefficient;            // AeroDyn TwrCd
  double drag_area_m2;                // int D dz over the tower
  double drag_center_height_m;        // area centroid above SWL
  double drag_center_mode_value;      // phi at the centroid
};

// Where the hydrostatic pitch stiffness rho g (I_wp + V z_B) comes from
// (core/model/platform.h): the geometry of each design (kGeometric), or the
// nominal hull's WAMIT value at every design (kNominal, what the paper's WEIS
// pipeline did).
enum class Hydrostatics { kGeometric, kNominal };

struct PlatformConfig {
  double nominal_column_spacing_m;
  double nominal_column_diameter_m;
  double central_column_diameter_m;
  double draft_m;
  double freeboard_m;
  double pontoon_width_m;
  double pontoon_height_m;
  double pontoon_center_depth_m;   // positive down
  double pontoon_inner_radius_m;
  double strut_diameter_m;
  double strut_height_m;           // above SWL
  double shell_thickness_m;
  double steel_density_kgpm3;
  double junction_volume_m3;
  double hull_steel_mass_nominal_kg;     // calibrates the shell-area model
  double fixed_ballast_mass_kg;
  double fixed_ballast_density_kgpm3;
  double transition_piece_mass_kg;
  double platform_mass_nominal_kg;       // incl. ballast; fixes mooring load
  double pitch_inertia_cg_nominal_kgm2;  // calibrates the inertia model
  double added_pitch_inertia_nominal_kgm2;  // calibrates strip theory
  double transverse_added_mass_coefficient;
  double end_added_mass_coefficient;
  double quadratic_pitch_drag_Nms2;
  // Trims with a larger static platform pitch are rejected: the linear
  // hydrostatics and small-angle kinematics are not valid there.
  double max_static_pitch_deg;
  Hydrostatics hydrostatics;  // "geometric" or "nominal"
  // rho g (I_wp + V z_B) of the nominal hull from its WAMIT model; the
  // hydrostatic term of every design under kNominal, unused otherwise.
  double wamit_hydrostatic_pitch_stiffness_Nmprad;
};

struct MooringConfig {
  double pitch_stiffness_nominal_Nmprad;
};

struct AxisGrid {
  double min;
  double max;
  int count;
  // min + (max - min) i / (count - 1), i = 0..count-1, the last exactly max
  // (count 1: min alone).
  std::vector<double> Values() const;
};

struct PlantGridConfig {
  AxisGrid column_spacing_m;
  AxisGrid column_diameter_m;
};

struct LinearizationConfig {
  std::vector<double> wind_speeds_mps;
  int threads;  // 0: all hardware threads
};

struct WindCasesConfig {
  std::vector<double> mean_speeds_mps;
  std::vector<int> seeds;
  double horizon_s;
  double time_step_s;
  double turbulence_reference_intensity;  // IEC I_ref
  double turbulence_scale_parameter_m;    // IEC Lambda_1
};

struct ConstraintsConfig {
  double gen_speed_max_radps;
  double platform_pitch_max_deg;
  double gen_torque_max_Nm;
  double blade_pitch_max_rad;
  double tower_base_shear_max_N;
  double tower_base_ss_moment_max_Nm;
  double bounds_start_s;  // state/output bounds hold from this time on
  // Whether Problem (OC) bounds the two tower-base outputs above (true: the
  // paper's Table 1) or none (false: the authors' code, OutputCon_flag False).
  bool output_bounds;
};

// What the control penalty Pi_c weighs: the deviation from the operating
// schedule, u - u_o(w) (kDeviation), or the absolute control u (kAbsolute).
enum class ControlPenalty { kDeviation, kAbsolute };

struct ObjectiveConfig {
  double power_weight;           // k in -k P
  double torque_penalty;         // Pi_c (1,1), per N^2 m^2
  double pitch_penalty;          // Pi_c (2,2), per rad^2
  double platform_pitch_penalty; // Pi_p, per rad^2
  ControlPenalty control_penalty;  // "deviation" or "absolute"
};

// How the wind cases' average powers are weighted into the AEP
// (core/economics/aep.h gives the maths).
enum class AepWeighting {
  kTrapezoid,            // trapezoid of P f over the case means (unnormalized)
  kTrapezoidNormalized,  // the same weights divided by their sum
  kPdfNormalized,        // f(W_i) / sum_j f(W_j)
};

// Where a plant's capital cost comes from (core/economics/capital_cost.h).
enum class CapitalModel {
  kPaperTable,  // the paper's cost table, bilinear between its nodes
  kSteelMass,   // linear in the hull steel mass through two corner values
};

struct CostConfig {
  double fixed_charge_rate;          // per year
  double wake_loss_factor;           // f_wl in [0, 1)
  double opex_per_kw_yr;
  CapitalModel capital_model;        // key capital_model
  // kPaperTable: the table (key capital_table: the file); empty otherwise.
  CapitalCostTable capital_table;
  // kSteelMass: capital cost at the plant grid's lower (min, min) and upper
  // (max, max) corners, linear in the hull steel mass between them; 0
  // otherwise.
  double capital_at_min_plant_per_kw = 0;
  double capital_at_max_plant_per_kw = 0;
  // F_s, F_d: scale the part of the capital cost that column spacing and
  // column diameter add over the lower corner (cost-sensitivity study).
  double spacing_cost_factor;
  double diameter_cost_factor;
  double weibull_shape;
  double weibull_scale_mps;
  AepWeighting aep_weighting;
};

// Problem (OC)'s mesh and backend. Each backend keeps its own stopping
// rules (CeresOcpOptions, IpoptOptions): one tolerance would not mean the
// same for both.
// Sizes bounded before any work, from what one 2-core, 24 GB machine holds
// (issue 20: 1,000,000 nodes ended in bad_alloc after a minute).
// A solve takes ~10 KB per mesh node (measured: 46 MB at 2,500 nodes,
// 218 MB at 20,000), and evaluate runs one solve per thread: 100,000 nodes
// is ~1 GB a solve and a 6 ms step on the 600 s horizon, 8x finer than the
// 0.05 s wind series, so more would add memory and no information.
inline constexpr int kMaxSolverNodes = 100000;
// Samples of one generated wind series (horizon_s / time_step_s): 10^6 is
// 14 h at 0.05 s (the study uses 12,000).
inline constexpr double kMaxWindSamples = 1e6;
// Capital-cost factors F_s, F_d: the paper studies 0.8-1.2; beyond 100 the
// plant part of the cost dwarfs every other term and 1e308 overflowed the
// LCOE only after every plant was solved.
inline constexpr double kMaxCostFactor = 100;

struct SolverConfig {
  int nodes;  // 3..kMaxSolverNodes
  std::string backend;  // "ceres" or "ipopt"
};

struct StudyConfig {
  std::string source_file;
  std::string name;
  EnvironmentConfig environment;
  RotorConfig rotor;
  DrivetrainConfig drivetrain;
  ScheduleConfig schedule;
  RnaConfig rna;
  TowerConfig tower;
  PlatformConfig platform;
  MooringConfig mooring;
  PlantGridConfig plant_grid;
  LinearizationConfig linearization;
  WindCasesConfig wind_cases;
  ConstraintsConfig constraints;
  ObjectiveConfig objective;
  CostConfig cost;
  SolverConfig solver;
};

// Reads and validates a study file. Throws InputError.
StudyConfig LoadStudyConfig(const std::string& path);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_CONFIG_STUDY_CONFIG_H_
