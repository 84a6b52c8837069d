// Platform scaling with c_s and c_d: nominal calibration (by construction),
// hand-checked hydrostatics at the nominal design and at (36, 24), external
// references, the FACTS.md table, trends, and the hydrostatics switch
// (geometric | nominal).
#include "core/model/platform.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/model/fowt_model.h"
#include "core/util/paths.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

const StudyConfig& C() { return testing::DefaultConfig(); }

// Calibration check only: these are YAML inputs (hull_steel_mass_nominal_kg,
// platform_mass_nominal_kg, pitch_inertia_cg_nominal_kgm2,
// added_pitch_inertia_nominal_kgm2; the junction volume is chosen so V is
// FACTS' 20,206 m^3) that ComputePlatform fits at the nominal design, so
// they hold by construction and guard only the wiring of the calibration.
TEST(Platform, NominalCalibrationReproducesItsInputs) {
  const PlatformConfig& pc = C().platform;
  const PlatformProperties p = ComputePlatform(C(), 51.75, 12.5);
  EXPECT_NEAR(p.hull_steel_mass_kg, pc.hull_steel_mass_nominal_kg, 1.0);
  EXPECT_NEAR(p.mass_kg, pc.platform_mass_nominal_kg, 1.0);
  EXPECT_NEAR(p.pitch_inertia_cg_kgm2, pc.pitch_inertia_cg_nominal_kgm2, 1e3);
  EXPECT_NEAR(p.added_pitch_inertia_kgm2, pc.added_pitch_inertia_nominal_kgm2, 1e3);
  EXPECT_NEAR(p.displaced_volume_m3, 20206, 1.0);
  // Mass bookkeeping: platform = steel + fixed ballast + transition piece +
  // seawater ballast.
  EXPECT_NEAR(p.seawater_ballast_mass_kg,
              pc.platform_mass_nominal_kg - pc.hull_steel_mass_nominal_kg -
                  pc.fixed_ballast_mass_kg - pc.transition_piece_mass_kg,
              1.0);
  EXPECT_DOUBLE_EQ(p.mooring_pitch_stiffness_Nmprad, 2.6e8);
  EXPECT_TRUE(p.ballast_feasible);
  // Calibration factors stay close to one: the raw model is sound.
  EXPECT_NEAR(p.steel_calibration, 1.0, 0.15);
  EXPECT_NEAR(p.inertia_calibration, 1.0, 0.3);
  EXPECT_NEAR(p.added_mass_calibration, 1.0, 0.6);
}

// Hydrostatics of the nominal hull from the YAML geometry and first
// principles, written independently of platform.cc (each body summed at its
// own position instead of the closed forms): V = sum of submerged volumes,
// z_B = sum V_i z_i / V, I_wp = sum (pi D^4/64 + A x^2) over the waterplane
// areas (x = distance from the pitch axis, outer columns at c_s cos(heading)),
// and the hydrostatic pitch stiffness C55_hs = rho g (I_wp + V z_B)
// (e.g. Faltinsen, Sea Loads on Ships and Offshore Structures, eq. 2.97,
// without the weight term, which fowtccd keeps separately).
TEST(Platform, NominalHydrostaticsByHand) {
  const PlatformConfig& pc = C().platform;
  const double rho = C().environment.water_density_kgpm3;
  const double g = C().environment.gravity_mps2;
  const double cs = 51.75, cd = 12.5, pi = M_PI;
  const double T = pc.draft_m;
  double v = 0, vz = 0, iwp = 0;
  auto column = [&](double d, double x) {
    const double area = pi * d * d / 4;
    v += area * T;
    vz += area * T * (-T / 2);
    iwp += pi * std::pow(d, 4) / 64 + area * x * x;
  };
  column(pc.central_column_diameter_m, 0.0);
  for (double heading_deg : {60.0, 180.0, 300.0}) {
    column(cd, cs * std::cos(heading_deg * pi / 180));
  }
  const double lp = cs - pc.pontoon_inner_radius_m - cd / 2;  // 40.5 m
  for (int k = 0; k < 3; ++k) {
    const double vp = pc.pontoon_width_m * pc.pontoon_height_m * lp;
    v += vp;
    vz += vp * -pc.pontoon_center_depth_m;
  }
  v += pc.junction_volume_m3;  // the pontoon/column junctions, at pontoon depth
  vz += pc.junction_volume_m3 * -pc.pontoon_center_depth_m;
  const double zb = vz / v;
  const double c_hs = rho * g * (iwp + v * zb);
  const PlatformProperties p = ComputePlatform(C(), cs, cd);
  EXPECT_NEAR(p.displaced_volume_m3, v, 1e-6);
  EXPECT_NEAR(p.buoyancy_center_z_m, zb, 1e-9);
  EXPECT_NEAR(p.waterplane_inertia_m4, iwp, 1e-4);
  EXPECT_NEAR(p.hydrostatic_pitch_stiffness_Nmprad, c_hs, 1.0);
  // The same by the numbers, for the reader: V = 1570.80 + 7363.11 +
  // 10631.25 + 641 m^3, I_wp = 490.87 + 3595.27 + 492971.57 m^4.
  EXPECT_NEAR(v, 20206.15, 0.01);
  EXPECT_NEAR(iwp, 497057.71, 0.01);
}

// Numbers the model does not take as input: FACTS' centre of buoyancy, the
// WAMIT hydrostatic pitch stiffness 2.19e9, ElastoDyn's platform CG
// (PtfmCMzt -14.4 m), FACTS' gravity term ~+3e8 and total ~2.75e9-2.86e9.
TEST(Platform, NominalAgreesWithExternalReferences) {
  const PlatformProperties p = ComputePlatform(C(), 51.75, 12.5);
  EXPECT_NEAR(p.buoyancy_center_z_m, -13.63, 0.01);
  EXPECT_NEAR(p.hydrostatic_pitch_stiffness_Nmprad, 2.19e9, 0.06e9);
  EXPECT_NEAR(p.cg_z_m, -14.4, 0.6);
  EXPECT_NEAR(p.gravity_pitch_stiffness_Nmprad, 3e8, 0.5e8);
  EXPECT_NEAR(p.pitch_stiffness_Nmprad, 2.8e9, 0.1e9);
}

// Hand check at (c_s, c_d) = (36, 24): every term from the formulas in
// FACTS.md, computed here independently of the implementation.
TEST(Platform, HandCheckedHydrostaticsAt36x24) {
  const double cs = 36, cd = 24, pi = M_PI;
  const double lp = cs - 5 - cd / 2;  // 19 m
  const double v_col = pi / 4 * 100 * 20 + 3 * pi / 4 * cd * cd * 20;
  const double v_pon = 3 * 12.5 * 7 * lp + 641;
  const double v = v_col + v_pon;  // 1570.80 + 27143.36 + 4987.5 + 641
  const double zb = (v_col * -10 + v_pon * -16.5) / v;
  const double iwp = 1.5 * cs * cs * pi / 4 * cd * cd + 3 * pi * std::pow(cd, 4) / 64 +
                     pi * 1e4 / 64;
  const double c_hs = 1025 * 9.80665 * (iwp + v * zb);
  EXPECT_NEAR(v, 34342.66, 0.1);  // FACTS table: 34,343 m^3
  const PlatformProperties p = ComputePlatform(C(), cs, cd);
  EXPECT_NEAR(p.displaced_volume_m3, v, 1e-8);
  EXPECT_NEAR(p.buoyancy_center_z_m, zb, 1e-12);
  EXPECT_NEAR(p.waterplane_inertia_m4, iwp, 1e-6);
  EXPECT_NEAR(p.hydrostatic_pitch_stiffness_Nmprad, c_hs, 1e-3);
  EXPECT_NEAR(p.mooring_pitch_stiffness_Nmprad,
              2.6e8 * std::pow((cs + cd / 2) / (51.75 + 6.25), 2), 1e-3);
}

TEST(Platform, FactsTableVolumesSteelAndStability) {
  struct Row {
    double cs, cd, volume, steel_t;
    bool stable;
  };
  // FACTS.md "Resulting (derived) table". Steel within 5 % (FACTS counts the
  // struts differently); the stability verdict must agree.
  const Row rows[] = {
      {36, 6, 11258, 2413, false},      {36, 12.5, 16072, 3239, true},
      {36, 24, 34343, 5047, true},      {51.75, 6, 15393, 3088, false},
      {51.75, 12.5, 20206, 3914, true}, {51.75, 24, 38477, 5722, true},
      {78, 6, 22283, 4214, true},       {78, 12.5, 27097, 5039, true},
      {78, 24, 45368, 6848, true}};
  for (const Row& r : rows) {
    const PlatformProperties p = ComputePlatform(C(), r.cs, r.cd);
    EXPECT_NEAR(p.displaced_volume_m3, r.volume, 1.0) << r.cs << "," << r.cd;
    EXPECT_NEAR(p.hull_steel_mass_kg / 1e3, r.steel_t, 0.05 * r.steel_t)
        << r.cs << "," << r.cd;
    EXPECT_EQ(p.pitch_stiffness_Nmprad > 0, r.stable) << r.cs << "," << r.cd;
  }
}

TEST(Platform, TrendsWithPlantVariables) {
  double prev_c55 = -1e300, prev_steel = 0;
  for (double cd : {8.0, 12.0, 16.0, 20.0, 24.0}) {
    const PlatformProperties p = ComputePlatform(C(), 51.75, cd);
    EXPECT_GT(p.pitch_stiffness_Nmprad, prev_c55);
    EXPECT_GT(p.hull_steel_mass_kg, prev_steel);
    prev_c55 = p.pitch_stiffness_Nmprad;
    prev_steel = p.hull_steel_mass_kg;
  }
  EXPECT_GT(ComputePlatform(C(), 70, 12.5).added_pitch_inertia_kgm2,
            ComputePlatform(C(), 40, 12.5).added_pitch_inertia_kgm2);
}

// platform.hydrostatics: nominal puts the WAMIT value in place of
// rho g (I_wp + V z_B) at every design and changes nothing else; geometric
// keeps each design's own term.
TEST(Platform, NominalHydrostaticsIsTheWamitValueAtEveryDesign) {
  StudyConfig nominal = C();
  nominal.platform.hydrostatics = Hydrostatics::kNominal;
  const double wamit = C().platform.wamit_hydrostatic_pitch_stiffness_Nmprad;
  const double rho_g = C().environment.water_density_kgpm3 * C().environment.gravity_mps2;
  const double designs[][2] = {{36, 6}, {36, 24}, {51.75, 12.5}, {60, 9}, {78, 6}, {78, 24}};
  for (const auto& d : designs) {
    const PlatformProperties g = ComputePlatform(C(), d[0], d[1]);
    const PlatformProperties n = ComputePlatform(nominal, d[0], d[1]);
    EXPECT_EQ(n.hydrostatic_pitch_stiffness_Nmprad, wamit) << d[0] << "," << d[1];
    EXPECT_NEAR(g.hydrostatic_pitch_stiffness_Nmprad,
                rho_g * (g.waterplane_inertia_m4 + g.displaced_volume_m3 * g.buoyancy_center_z_m),
                1e-6 * wamit);
    EXPECT_GT(std::abs(g.hydrostatic_pitch_stiffness_Nmprad - wamit), 0.01 * wamit);
    // The geometry's: volume, masses, CG, inertias, gravity and mooring.
    EXPECT_EQ(n.displaced_volume_m3, g.displaced_volume_m3);
    EXPECT_EQ(n.mass_kg, g.mass_kg);
    EXPECT_EQ(n.seawater_ballast_mass_kg, g.seawater_ballast_mass_kg);
    EXPECT_EQ(n.cg_z_m, g.cg_z_m);
    EXPECT_EQ(n.pitch_inertia_swl_kgm2, g.pitch_inertia_swl_kgm2);
    EXPECT_EQ(n.added_pitch_inertia_kgm2, g.added_pitch_inertia_kgm2);
    EXPECT_EQ(n.gravity_pitch_stiffness_Nmprad, g.gravity_pitch_stiffness_Nmprad);
    EXPECT_EQ(n.mooring_pitch_stiffness_Nmprad, g.mooring_pitch_stiffness_Nmprad);
    EXPECT_EQ(n.pitch_stiffness_Nmprad,
              wamit + n.gravity_pitch_stiffness_Nmprad + n.mooring_pitch_stiffness_Nmprad);
  }
  // At the nominal design the two are close: the geometric model's
  // 2.2288 GN m/rad is 1.6 % (35 MN m/rad) above WAMIT's 2.1935.
  const double at_nominal = ComputePlatform(C(), 51.75, 12.5).hydrostatic_pitch_stiffness_Nmprad;
  EXPECT_NEAR(at_nominal - wamit, 3.527e7, 0.001e7);
  EXPECT_NEAR(at_nominal / wamit - 1, 0.0161, 0.0001);
  EXPECT_NEAR(ComputePlatform(nominal, 51.75, 12.5).pitch_stiffness_Nmprad, 2.770e9, 0.001e9);
  EXPECT_NEAR(ComputePlatform(C(), 51.75, 12.5).pitch_stiffness_Nmprad, 2.805e9, 0.001e9);
}

// The (36, 6) m design: no static pitch stability with its own waterplane
// (C55 = -1.094 hydrostatic - 1.025 gravity + 0.118 mooring = -2.00 GN m/rad),
// a design with the nominal WAMIT term (2.193 - 1.025 + 0.118 = 1.286 GN
// m/rad; FACTS: C55 ~1.1-1.3 GN m/rad with gravity in the authors' pipeline).
// The verdict is FowtModel's, which every stage of a study asks.
TEST(Platform, SmallCornerStabilityFollowsTheHydrostaticsSwitch) {
  StudyConfig nominal = C();
  nominal.platform.hydrostatics = Hydrostatics::kNominal;
  const auto rotor = LoadRotorPerformance(C());
  std::string why;
  const FowtModel geometric_model(C(), rotor, 36, 6);
  EXPECT_FALSE(geometric_model.StaticallyStable(&why));
  EXPECT_NE(why.find("no static pitch stability"), std::string::npos) << why;
  EXPECT_NEAR(geometric_model.platform().pitch_stiffness_Nmprad, -2.002e9, 0.001e9);
  const FowtModel nominal_model(nominal, rotor, 36, 6);
  EXPECT_TRUE(nominal_model.StaticallyStable(&why)) << why;
  const double c55 = nominal_model.platform().pitch_stiffness_Nmprad;
  EXPECT_NEAR(c55, 1.286e9, 0.001e9);
  EXPECT_GT(c55, 1.1e9);
  EXPECT_LT(c55, 1.3e9);
  // The shipped variant says nominal.
  const StudyConfig paper = LoadStudyConfig(DataDir() + "/paper-pipeline.yaml");
  EXPECT_TRUE(FowtModel(paper, rotor, 36, 6).StaticallyStable(&why)) << why;
}

TEST(Platform, ImpossibleGeometryIsAnError) {
  EXPECT_TRUE(testing::ThrowsWith([] { ComputePlatform(C(), 10, 12.5); },
                                  "pontoon length"));
}

}  // namespace
}  // namespace fowtccd
