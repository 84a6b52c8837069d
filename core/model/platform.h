// How the semisubmersible's mass, inertia, hydrostatics and mooring follow the
// plant variables x_p = [c_s, c_d] (column spacing, outer column diameter).
//
// Geometry (docs/model.md, FACTS.md): a central column and three outer
// columns (headings 60/180/300 deg) of the same draft and freeboard, joined
// by rectangular pontoons from radius r_in to the outer column surface
// (length L_p = c_s - r_in - c_d/2) and thin struts at the top.
//   V    = pi/4 D_c^2 T + 3 pi/4 c_d^2 T + 3 w h L_p + V_junction
//   I_wp = pi D_c^4/64 + 3 pi c_d^4/64 + 1.5 c_s^2 pi/4 c_d^2
//   C55  = C55_hs - g sum_i m_i z_i + K55_moor
// with the hydrostatic term C55_hs set by platform.hydrostatics:
//   geometric  C55_hs = rho g (I_wp + V z_B) of the design's own hull;
//   nominal    C55_hs = platform.wamit_hydrostatic_pitch_stiffness_Nmprad at
//              every design: the nominal hull's WAMIT value (2.182173e5 m^4
//              x rho g = 2.193 GN m/rad), which is what the paper's WEIS
//              pipeline used (HydroDyn read the nominal platform's WAMIT
//              files for every design; FACTS.md).
// Only C55_hs changes: V, z_B, I_wp, masses, CG, inertias, added inertia,
// the gravity term and the mooring stay those of the geometry, and so does
// the ballast that V fixes. Static stability (C55 > 0, FowtModel::
// StaticallyStable) follows from whichever C55_hs is in use: under nominal
// the small-diameter corner, unstable with its own waterplane, is a design.
// At the nominal design the two differ by the geometric model's error
// against WAMIT (docs/model.md).
// Hull steel is the shell area times thickness and density, scaled by one
// factor so the nominal design has the reference steel mass. Seawater
// ballast closes the vertical force balance
//   m_sw = rho V - (m_steel + m_fixed + m_tp + m_tower + m_rna) - W_moor / g
// and fills the pontoons first, then the outer columns above the fixed
// ballast. The mooring vertical load W_moor follows from the nominal
// platform mass. Pitch inertia about the CG and the added pitch inertia
// (strip theory) are each scaled by one factor fitted at the nominal design.
// Mooring pitch stiffness scales with the square of the fairlead radius.
#ifndef FOWTCCD_CORE_MODEL_PLATFORM_H_
#define FOWTCCD_CORE_MODEL_PLATFORM_H_

#include <string>

#include "core/config/study_config.h"

namespace fowtccd {

struct PlatformProperties {
  double column_spacing_m = 0;
  double column_diameter_m = 0;
  double pontoon_length_m = 0;
  double displaced_volume_m3 = 0;
  double buoyancy_center_z_m = 0;  // negative below SWL
  double waterplane_inertia_m4 = 0;
  double hull_steel_mass_kg = 0;
  double fixed_ballast_mass_kg = 0;
  double seawater_ballast_mass_kg = 0;
  double transition_piece_mass_kg = 0;
  double mass_kg = 0;  // platform incl. ballast
  double cg_z_m = 0;
  double pitch_inertia_cg_kgm2 = 0;
  double pitch_inertia_swl_kgm2 = 0;   // platform alone about SWL
  double added_pitch_inertia_kgm2 = 0;
  double hydrostatic_pitch_stiffness_Nmprad = 0;  // C55_hs (above)
  double gravity_pitch_stiffness_Nmprad = 0;      // platform + tower + RNA
  double mooring_pitch_stiffness_Nmprad = 0;
  double pitch_stiffness_Nmprad = 0;               // sum of the three
  double quadratic_pitch_drag_Nms2 = 0;
  double mooring_vertical_load_N = 0;
  // Calibration factors fitted at the nominal design (1 = raw model exact).
  double steel_calibration = 1;
  double inertia_calibration = 1;
  double added_mass_calibration = 1;
  // False when the ballast does not close (too little buoyancy, or more
  // ballast than fits below the waterline); `problem` says why.
  bool ballast_feasible = true;
  std::string problem;
};

// Throws InputError if the geometry is impossible (pontoon length <= 0).
PlatformProperties ComputePlatform(const StudyConfig& config,
                                   double column_spacing_m,
                                   double column_diameter_m);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_MODEL_PLATFORM_H_
