#include "core/model/platform.h"

#include <cmath>

#include "core/util/error.h"

namespace fowtccd {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Accumulates mass, first and second moments (x^2 + z^2 about SWL, y axis).
struct MassSum {
  double m = 0, mz = 0, i = 0;
  void Add(double mass, double z, double inertia_swl) {
    m += mass;
    mz += mass * z;
    i += inertia_swl;
  }
};

// Mean of z^2 over [z1, z2].
double MeanSq(double z1, double z2) { return (z1 * z1 + z1 * z2 + z2 * z2) / 3; }

struct Raw {
  PlatformProperties p;
  double added_raw = 0;  // strip-theory A55 before calibration
};

// The uncalibrated model. `steel_factor` scales shell mass, `w_moor` is the
// mooring vertical load.
Raw ComputeRaw(const StudyConfig& c, double cs, double cd, double steel_factor,
               double w_moor) {
  const PlatformConfig& pc = c.platform;
  const double rho = c.environment.water_density_kgpm3;
  const double g = c.environment.gravity_mps2;
  const double T = pc.draft_m, F = pc.freeboard_m, H = T + F;
  const double Dc = pc.central_column_diameter_m;
  const double w = pc.pontoon_width_m, h = pc.pontoon_height_m;
  const double zp = -pc.pontoon_center_depth_m;
  const double a = pc.pontoon_inner_radius_m;
  const double Lp = cs - a - cd / 2;
  if (!(Lp > 0)) {
    throw InputError("plant design (c_s=" + Num(cs) + " m, c_d=" + Num(cd) +
                     " m): pontoon length c_s - " + Num(a) +
                     " - c_d/2 must be positive (outer columns overlap the "
                     "central column)");
  }
  const double b = a + Lp;
  Raw r;
  PlatformProperties& p = r.p;
  p.column_spacing_m = cs;
  p.column_diameter_m = cd;
  p.pontoon_length_m = Lp;

  // Hydrostatics.
  const double v_cc = kPi / 4 * Dc * Dc * T;
  const double v_oc = 3 * kPi / 4 * cd * cd * T;
  const double v_pt = 3 * w * h * Lp + pc.junction_volume_m3;
  p.displaced_volume_m3 = v_cc + v_oc + v_pt;
  p.buoyancy_center_z_m = ((v_cc + v_oc) * (-T / 2) + v_pt * zp) /
                          p.displaced_volume_m3;
  p.waterplane_inertia_m4 = kPi * std::pow(Dc, 4) / 64 +
                            3 * kPi * std::pow(cd, 4) / 64 +
                            1.5 * cs * cs * kPi / 4 * cd * cd;

  // Hull steel: shells as area elements with their inertia about SWL.
  const double tk = pc.shell_thickness_m * pc.steel_density_kgpm3 * steel_factor;
  MassSum steel;
  auto column = [&](double D, double x2_sum, int count) {
    const double R = D / 2;
    const double side = kPi * D * H * tk * count;
    steel.Add(side, (F - T) / 2,
              side * (x2_sum / count + R * R / 2 + MeanSq(-T, F)));
    const double end = kPi / 4 * D * D * tk * count;  // each of two ends
    steel.Add(end, -T, end * (x2_sum / count + R * R / 4 + T * T));
    steel.Add(end, F, end * (x2_sum / count + R * R / 4 + F * F));
  };
  column(Dc, 0.0, 1);
  column(cd, 1.5 * cs * cs, 3);  // sum over headings of x^2 = 1.5 c_s^2
  // Radial members: three at 60/180/300 deg, sum of cos^2 = 1.5.
  auto radial = [&](double mass_total, double z, double z_spread2) {
    steel.Add(mass_total, z,
              mass_total * (0.5 * MeanSq(a, b) + z * z + z_spread2));
  };
  radial(3 * 2 * (w + h) * Lp * tk, zp, h * h / 12);
  radial(3 * kPi * pc.strut_diameter_m * Lp * tk, pc.strut_height_m, 0.0);
  p.hull_steel_mass_kg = steel.m;

  // Fixed ballast: a layer at the bottom of the outer columns.
  const double a_oc = 3 * kPi / 4 * cd * cd;  // total outer-column area
  const double h_fb = pc.fixed_ballast_mass_kg /
                      (pc.fixed_ballast_density_kgpm3 * a_oc);
  MassSum all = steel;
  const double m_fb = pc.fixed_ballast_mass_kg;
  const double z_fb = -T + h_fb / 2;
  all.Add(m_fb, z_fb,
          m_fb * (0.5 * cs * cs + cd * cd / 16 + z_fb * z_fb + h_fb * h_fb / 12));
  p.fixed_ballast_mass_kg = m_fb;
  p.transition_piece_mass_kg = pc.transition_piece_mass_kg;
  all.Add(pc.transition_piece_mass_kg, F,
          pc.transition_piece_mass_kg * F * F);

  // Seawater ballast closes the vertical balance.
  const double m_sw = rho * p.displaced_volume_m3 -
                      (steel.m + m_fb + pc.transition_piece_mass_kg +
                       c.tower.mass_kg + c.rna.mass_kg) -
                      w_moor / g;
  p.seawater_ballast_mass_kg = m_sw;
  p.mooring_vertical_load_N = w_moor;
  if (m_sw < 0) {
    p.ballast_feasible = false;
    p.problem = "displacement too small to carry hull, turbine and mooring (" +
                Num(m_sw / 1e3) + " t of ballast needed)";
  } else {
    const double cap_pt = rho * 3 * w * h * Lp;
    const double in_pt = std::min(m_sw, cap_pt);
    const double fill = in_pt / cap_pt;  // water settles at the bottom
    const double z_pt = zp - h / 2 + fill * h / 2;
    all.Add(in_pt, z_pt,
            in_pt * (0.5 * MeanSq(a, b) + z_pt * z_pt + std::pow(fill * h, 2) / 12));
    const double rest = m_sw - in_pt;
    if (rest > 0) {
      const double hc = rest / (rho * a_oc);
      const double z0 = -T + h_fb, z1 = z0 + hc;
      if (z1 > 0) {
        p.ballast_feasible = false;
        p.problem = "seawater ballast (" + Num(m_sw / 1e3) +
                    " t) does not fit below the waterline";
      }
      const double zc = (z0 + z1) / 2;
      all.Add(rest, zc, rest * (0.5 * cs * cs + cd * cd / 16 + MeanSq(z0, z1)));
    }
  }
  p.mass_kg = all.m;
  p.cg_z_m = all.mz / all.m;
  p.pitch_inertia_swl_kgm2 = all.i;
  p.pitch_inertia_cg_kgm2 = all.i - all.m * p.cg_z_m * p.cg_z_m;

  // Strip-theory added pitch inertia about SWL.
  const double ca = pc.transverse_added_mass_coefficient;
  const double ce = pc.end_added_mass_coefficient;
  double a55 = ca * rho * kPi / 4 * (Dc * Dc + 3 * cd * cd) * T * T * T / 3;
  a55 += 3 * ce * rho * kPi / 12 * cd * cd * cd * (1.5 * cs * cs / 3);
  a55 += ca * rho * kPi / 4 * w * w * 1.5 * (b * b * b - a * a * a) / 3;
  a55 += ca * rho * kPi / 4 * h * h * 1.5 * zp * zp * Lp;
  r.added_raw = a55;
  p.added_pitch_inertia_kgm2 = a55;

  // Stiffness.
  p.hydrostatic_pitch_stiffness_Nmprad =
      pc.hydrostatics == Hydrostatics::kNominal
          ? pc.wamit_hydrostatic_pitch_stiffness_Nmprad
          : rho * g * (p.waterplane_inertia_m4 +
                       p.displaced_volume_m3 * p.buoyancy_center_z_m);
  p.gravity_pitch_stiffness_Nmprad =
      -g * (all.mz + c.tower.mass_kg * c.tower.cg_height_m +
            c.rna.mass_kg * c.rna.cg_height_m);
  const double rf = cs + cd / 2;
  const double rf0 = pc.nominal_column_spacing_m + pc.nominal_column_diameter_m / 2;
  p.mooring_pitch_stiffness_Nmprad =
      c.mooring.pitch_stiffness_nominal_Nmprad * (rf / rf0) * (rf / rf0);
  p.quadratic_pitch_drag_Nms2 = pc.quadratic_pitch_drag_Nms2;
  return r;
}

}  // namespace

PlatformProperties ComputePlatform(const StudyConfig& c, double cs,
                                   double cd) {
  const PlatformConfig& pc = c.platform;
  const double cs0 = pc.nominal_column_spacing_m;
  const double cd0 = pc.nominal_column_diameter_m;
  const double g = c.environment.gravity_mps2;
  // 1) steel factor from the nominal steel mass.
  const Raw unit = ComputeRaw(c, cs0, cd0, 1.0, 0.0);
  const double k_steel = pc.hull_steel_mass_nominal_kg / unit.p.hull_steel_mass_kg;
  // 2) mooring vertical load from the nominal platform mass.
  const double w_moor =
      g * (c.environment.water_density_kgpm3 * unit.p.displaced_volume_m3 -
           pc.platform_mass_nominal_kg - c.tower.mass_kg - c.rna.mass_kg);
  // 3) inertia and added-mass factors at nominal.
  const Raw nom = ComputeRaw(c, cs0, cd0, k_steel, w_moor);
  const double k_i = pc.pitch_inertia_cg_nominal_kgm2 / nom.p.pitch_inertia_cg_kgm2;
  const double k_a = nom.added_raw > 0
                         ? pc.added_pitch_inertia_nominal_kgm2 / nom.added_raw
                         : 0.0;
  Raw r = ComputeRaw(c, cs, cd, k_steel, w_moor);
  PlatformProperties& p = r.p;
  p.steel_calibration = k_steel;
  p.inertia_calibration = k_i;
  p.added_mass_calibration = k_a;
  p.pitch_inertia_cg_kgm2 *= k_i;
  p.pitch_inertia_swl_kgm2 = p.pitch_inertia_cg_kgm2 + p.mass_kg * p.cg_z_m * p.cg_z_m;
  p.added_pitch_inertia_kgm2 *= k_a;
  p.pitch_stiffness_Nmprad = p.hydrostatic_pitch_stiffness_Nmprad +
                             p.gravity_pitch_stiffness_Nmprad +
                             p.mooring_pitch_stiffness_Nmprad;
  return p;
}

}  // namespace fowtccd
