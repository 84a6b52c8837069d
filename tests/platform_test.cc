// Platform scaling with c_s and c_d: nominal calibration, a hand-checked
// hydrostatics case, the FACTS.md table, and trends.
#include "core/model/platform.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/test_util.h"

namespace fowtccd {
namespace {

const StudyConfig& C() { return testing::DefaultConfig(); }

TEST(Platform, NominalDesignHitsItsReferenceValues) {
  const PlatformProperties p = ComputePlatform(C(), 51.75, 12.5);
  EXPECT_NEAR(p.displaced_volume_m3, 20206, 1.0);           // FACTS
  EXPECT_NEAR(p.hull_steel_mass_kg, 3.914e6, 1.0);           // calibrated
  EXPECT_NEAR(p.mass_kg, 1.7838e7, 1.0);                     // ED PtfmMass
  EXPECT_NEAR(p.pitch_inertia_cg_kgm2, 1.2507e10, 1e3);      // ED PtfmPIner
  EXPECT_NEAR(p.added_pitch_inertia_kgm2, 1.25e10, 1e3);     // FACTS A55
  EXPECT_NEAR(p.buoyancy_center_z_m, -13.63, 0.01);          // FACTS
  EXPECT_NEAR(p.cg_z_m, -14.4, 0.6);                         // ED PtfmCMzt
  EXPECT_NEAR(p.seawater_ballast_mass_kg, 11.284e6, 1e3);
  // FACTS: hydrostatic 2.19e9 (WAMIT), gravity ~+3e8, mooring 2.6e8,
  // total ~2.75e9 (FACTS table 2.86e9).
  EXPECT_NEAR(p.hydrostatic_pitch_stiffness_Nmprad, 2.19e9, 0.06e9);
  EXPECT_NEAR(p.gravity_pitch_stiffness_Nmprad, 3e8, 0.5e8);
  EXPECT_DOUBLE_EQ(p.mooring_pitch_stiffness_Nmprad, 2.6e8);
  EXPECT_NEAR(p.pitch_stiffness_Nmprad, 2.8e9, 0.1e9);
  EXPECT_TRUE(p.ballast_feasible);
  // Calibration factors stay close to one: the raw model is sound.
  EXPECT_NEAR(p.steel_calibration, 1.0, 0.15);
  EXPECT_NEAR(p.inertia_calibration, 1.0, 0.3);
  EXPECT_NEAR(p.added_mass_calibration, 1.0, 0.6);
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

TEST(Platform, ImpossibleGeometryIsAnError) {
  EXPECT_TRUE(testing::ThrowsWith([] { ComputePlatform(C(), 10, 12.5); },
                                  "pontoon length"));
}

}  // namespace
}  // namespace fowtccd
