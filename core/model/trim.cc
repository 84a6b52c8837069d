#include "core/model/trim.h"

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "core/model/jet_scalar.h"
#include "core/util/error.h"

namespace fowtccd {

const char* RegionName(Region r) {
  switch (r) {
    case Region::kMinSpeed:
      return "min_speed";
    case Region::kBelowRated:
      return "below_rated";
    case Region::kTransition:
      return "transition";
    case Region::kAboveRated:
      return "above_rated";
  }
  return "?";
}

double RatedGenTorque(const StudyConfig& c) {
  return c.schedule.rated_power_W /
         (c.drivetrain.generator_efficiency * c.schedule.rated_gen_speed_radps);
}

double ScheduleMinBladePitch(const StudyConfig& c, double wind_mps) {
  return std::max(c.schedule.fine_pitch_rad,
                  c.schedule.peak_shaving.MinBladePitch(wind_mps));
}

double ScheduleSpeedLimit(const StudyConfig& c, double wind_mps) {
  return std::max(c.schedule.min_gen_speed_radps,
                  std::min(c.schedule.rated_gen_speed_radps,
                           c.schedule.peak_shaving.MaxGenSpeed(wind_mps)));
}

namespace {

// Unknowns z = [pitch, tower_defl, gen_speed, torque / rated torque, beta].
constexpr int kNz = 5;
using Jet5 = ceres::Jet<double, kNz>;

struct Problem {
  const FowtModel* model;
  double wind;
  Region region;
  double rated_torque;  // also the scale of the torque unknown
  double min_pitch;     // beta_min(w), rad
  double speed_limit;   // omega_lim(w), rad/s

  template <class T>
  void Residual(const T* z, T* r) const {
    const StudyConfig& c = model->config();
    const T x[kNumStates] = {T(0.0), z[0], T(0.0), z[1], z[2]};
    const T u[kNumControls] = {z[3] * rated_torque, z[4]};
    T xdot[kNumStates];
    T y[kNumOutputs];
    model->Evaluate(x, u, T(wind), xdot, y);
    r[0] = xdot[kPitchRate];
    r[1] = xdot[kTowerVel];
    r[2] = xdot[kGenSpeed];
    const double w_rated = c.schedule.rated_gen_speed_radps;
    r[3] = r[4] = T(0.0);
    switch (region) {
      case Region::kMinSpeed: {
        r[3] = (z[2] - c.schedule.min_gen_speed_radps) / w_rated;
        // Cp-maximizing pitch, never below fine pitch.
        const T best = model->rotor().CpMaxPitch(y[kOutTsr]);
        const T floor(min_pitch);
        r[4] = z[4] - (best > floor ? best : floor);
        break;
      }
      case Region::kBelowRated:
        r[3] = (y[kOutTsr] - c.schedule.optimal_tsr) / c.schedule.optimal_tsr;
        r[4] = z[4] - min_pitch;
        break;
      case Region::kTransition:
        r[3] = (z[2] - speed_limit) / w_rated;
        r[4] = z[4] - min_pitch;
        break;
      case Region::kAboveRated:
        r[3] = (z[2] - speed_limit) / w_rated;
        r[4] = z[3] - 1.0;  // tau_g = rated torque
        break;
    }
  }
};

double MaxAbs(const double* r, int n) {
  double m = 0;
  for (int i = 0; i < n; ++i) m = std::max(m, std::abs(r[i]));
  return m;
}

// Steady aerodynamic torque balance at the hub with the platform level:
// used only for the initial guess of beta above rated.
double GuessAbovePitch(const FowtModel& m, double wind, double rated_torque) {
  const FowtParameters& p = m.params();
  const StudyConfig& c = m.config();
  const double omega_r = c.schedule.rated_gen_speed_radps / p.gearbox_ratio;
  const double vn = wind * std::cos(p.shaft_tilt_rad + 0.05);
  auto excess = [&](double beta) {
    const double tsr = omega_r * p.rotor_radius / vn;
    const double q = 0.5 * p.air_density * p.rotor_area * vn * vn * vn *
                     m.rotor().Cp(tsr, beta) / omega_r;
    return q - p.gearbox_ratio * rated_torque;
  };
  double lo = c.schedule.fine_pitch_rad, hi = c.schedule.max_pitch_rad;
  if (excess(lo) <= 0) return lo;
  if (excess(hi) > 0) return hi;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Newton solve of one region from the initial guess z. Returns the final
// max |r| and leaves the solution in z.
bool SolveRegion(const Problem& prob, double* z, const TrimOptions& opt,
                 double* residual) {
  double r[kNz];
  prob.Residual(z, r);
  double norm = MaxAbs(r, kNz);
  for (int it = 0; it < opt.max_iterations && norm > 1e-15; ++it) {
    Jet5 zj[kNz], rj[kNz];
    for (int i = 0; i < kNz; ++i) zj[i] = Jet5(z[i], i);
    prob.Residual(zj, rj);
    Eigen::Matrix<double, kNz, kNz> J;
    Eigen::Matrix<double, kNz, 1> rv;
    for (int i = 0; i < kNz; ++i) {
      rv(i) = rj[i].a;
      J.row(i) = rj[i].v.transpose();
    }
    const Eigen::Matrix<double, kNz, 1> step = J.fullPivLu().solve(-rv);
    if (!step.allFinite()) break;
    double alpha = 1.0;
    bool improved = false;
    for (int ls = 0; ls < 30; ++ls, alpha *= 0.5) {
      double zt[kNz], rt[kNz];
      for (int i = 0; i < kNz; ++i) zt[i] = z[i] + alpha * step(i);
      if (!(zt[2] > 0)) continue;  // keep the rotor turning
      prob.Residual(zt, rt);
      const double nt = MaxAbs(rt, kNz);
      if (std::isfinite(nt) && nt < norm) {
        std::copy(zt, zt + kNz, z);
        norm = nt;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  *residual = norm;
  return std::isfinite(norm) && norm <= opt.tolerance;
}

}  // namespace

TrimResult Trim(const FowtModel& model, double wind, const TrimOptions& opt) {
  TrimResult result;
  std::string why;
  if (!model.StaticallyStable(&why)) {
    result.message = "design c_s=" + Num(model.column_spacing_m()) +
                     " m, c_d=" + Num(model.column_diameter_m()) +
                     " m is statically unstable: " + why;
    return result;
  }
  if (!(wind > 0) || !std::isfinite(wind)) {
    result.message = "wind speed must be positive, got " + Num(wind);
    return result;
  }
  const StudyConfig& c = model.config();
  const FowtParameters& p = model.params();
  const double rated_torque = RatedGenTorque(c);
  const double min_pitch = ScheduleMinBladePitch(c, wind);
  const double speed_limit = ScheduleSpeedLimit(c, wind);
  Problem prob{&model,       wind,      Region::kBelowRated,
               rated_torque, min_pitch, speed_limit};

  // Initial guess: level platform, TSR tracking speed, power-balance torque.
  const double omega_opt =
      p.gearbox_ratio * c.schedule.optimal_tsr * wind * std::cos(p.shaft_tilt_rad) /
      p.rotor_radius;
  auto guess = [&](double omega, double beta, double torque, double* z) {
    const double tsr = omega / p.gearbox_ratio * p.rotor_radius / wind;
    const double thrust = 0.5 * p.air_density * p.rotor_area * wind * wind *
                          model.rotor().Ct(tsr, beta);
    z[0] = (thrust * p.hub_height + p.overhang_moment) / p.c55;
    z[1] = thrust / p.k22;
    z[2] = omega;
    z[3] = torque / rated_torque;
    z[4] = beta;
  };
  auto aero_torque_guess = [&](double omega, double beta) {
    const double tsr = omega / p.gearbox_ratio * p.rotor_radius / wind;
    return 0.5 * p.air_density * p.rotor_area * std::pow(wind, 3) *
           model.rotor().Cp(tsr, beta) / (omega / p.gearbox_ratio) /
           p.gearbox_ratio;
  };

  const double w_min = c.schedule.min_gen_speed_radps;
  const double beta0 = min_pitch;
  // Initial guess for a region, from a level-platform estimate.
  auto start = [&](Region region, double* z) {
    switch (region) {
      case Region::kMinSpeed:
        guess(w_min, beta0, aero_torque_guess(w_min, beta0), z);
        break;
      case Region::kBelowRated:
        guess(omega_opt, beta0, aero_torque_guess(omega_opt, beta0), z);
        break;
      case Region::kTransition:
        guess(speed_limit, beta0,
              std::min(aero_torque_guess(speed_limit, beta0), rated_torque), z);
        break;
      case Region::kAboveRated:
        guess(speed_limit,
              std::max(beta0, GuessAbovePitch(model, wind, rated_torque)),
              rated_torque, z);
        break;
    }
    z[0] = std::max(-0.2, std::min(0.2, z[0]));  // the guess, not a limit
  };
  // First region from the estimate, then move to a neighbour while the
  // solution contradicts its region (at most three moves).
  Region region = omega_opt < w_min         ? Region::kMinSpeed
                  : omega_opt > speed_limit ? Region::kTransition
                                            : Region::kBelowRated;
  double z[kNz];
  double res = 0;
  bool ok = false;
  for (int move = 0; move < 4; ++move) {
    prob.region = region;
    start(region, z);
    ok = SolveRegion(prob, z, opt, &res);
    if (!ok) break;
    Region next = region;
    double xdot[kNumStates], y[kNumOutputs];
    const double xs[kNumStates] = {0, z[0], 0, z[1], z[2]};
    const double us[kNumControls] = {z[3] * rated_torque, z[4]};
    model.Evaluate(xs, us, wind, xdot, y);
    switch (region) {
      case Region::kMinSpeed:  // TSR tracking would run faster
        if (y[kOutTsr] < c.schedule.optimal_tsr) next = Region::kBelowRated;
        break;
      case Region::kBelowRated:
        if (z[2] < w_min) next = Region::kMinSpeed;
        if (z[2] > speed_limit) next = Region::kTransition;
        break;
      case Region::kTransition:
        if (z[3] > 1.0) next = Region::kAboveRated;
        if (y[kOutTsr] > c.schedule.optimal_tsr) next = Region::kBelowRated;
        break;
      case Region::kAboveRated:  // pitch would go below its minimum
        if (z[4] < min_pitch) next = Region::kTransition;
        break;
    }
    if (next == region) break;
    region = next;
  }
  OperatingPoint& op = result.point;
  op.wind_mps = wind;
  op.region = prob.region;
  op.x = {0.0, z[0], 0.0, z[1], z[2]};
  op.u = {z[3] * rated_torque, z[4]};
  double xdot[kNumStates];
  model.Evaluate(op.x.data(), op.u.data(), wind, xdot, op.y.data());
  op.residual = MaxAbs(xdot, kNumStates);
  op.rotor_table_extrapolated =
      !model.rotor().InTable(op.y[kOutTsr], op.u[kBladePitch]);
  const std::string at = "trim at " + Num(wind) + " m/s (" +
                         RegionName(prob.region) + ")";
  if (!ok || !(op.residual <= opt.tolerance)) {
    result.message = at + " did not converge: max |f| = " + Num(res);
    return result;
  }
  const double max_pitch = c.platform.max_static_pitch_deg * M_PI / 180;
  if (std::abs(op.x[kPitch]) > max_pitch) {
    result.message = at + ": static platform pitch " +
                     Num(op.x[kPitch] * 180 / M_PI) +
                     " deg exceeds the model's validity limit (" +
                     Num(c.platform.max_static_pitch_deg) +
                     " deg, platform.max_static_pitch_deg)";
    return result;
  }
  if (op.u[kGenTorque] < 0) {
    result.message = at + ": aerodynamic torque is negative (" +
                     Num(op.u[kGenTorque]) + " N m); no power-producing trim";
    return result;
  }
  if (op.u[kBladePitch] > c.schedule.max_pitch_rad + 1e-12 ||
      op.u[kBladePitch] < min_pitch - 1e-12) {
    result.message = at + ": blade pitch " + Num(op.u[kBladePitch]) +
                     " rad outside [" + Num(min_pitch) +
                     " (schedule minimum), max_pitch_rad]";
    return result;
  }
  result.ok = true;
  return result;
}

double RatedWindSpeed(const FowtModel& model) {
  const StudyConfig& c = model.config();
  double lo = c.schedule.cut_in_wind_mps, hi = c.schedule.cut_out_wind_mps;
  auto above = [&](double w) {
    const TrimResult t = Trim(model, w);
    return t.ok && t.point.region == Region::kAboveRated;
  };
  if (!above(hi) || above(lo)) return std::numeric_limits<double>::quiet_NaN();
  // Refine with the transition-torque equation near the switch.
  for (int k = 0; k < 50 && hi - lo > 1e-10; ++k) {
    const double mid = 0.5 * (lo + hi);
    (above(mid) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace fowtccd
