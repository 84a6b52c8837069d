// Stationary operating points xi_o(w), u_o(w): f(xi_o, u_o, w) = 0 under a
// variable-speed, variable-pitch schedule with peak shaving.
//
// The schedule's limits at wind w (m/s):
//   beta_min(w)  = max(beta_fine, beta_ps(w))                      (rad)
//   omega_lim(w) = max(omega_min, min(omega_rated, omega_ps(w)))   (rad/s)
// with beta_ps, omega_ps the peak-shaving table the config names
// (core/config/peak_shaving_table.h, schedule.peak_shaving_table; its
// sources in docs/model.md), indexed by the rotor-effective wind w.
// Regions (the schedule's two extra equations; the other five are f = 0 for
// the five states, rates zero):
//   kMinSpeed     omega_g = omega_min,
//                 beta = max(beta_min(w), beta*(lambda))
//                 (beta* maximizes Cp at lambda, as ROSCO does at low wind)
//   kBelowRated   lambda = lambda_opt,     beta = beta_min(w)   (TSR tracking)
//   kTransition   omega_g = omega_lim(w),  beta = beta_min(w)   (torque below
//                 rated: speed held at the limit, region 2.5 and peak shaving)
//   kAboveRated   omega_g = omega_lim(w),  tau_g = P_rated / (eta omega_rated)
// (lambda = omega_r R / v_n, v_n the rotor-normal wind.) So the stationary
// point satisfies omega_min <= omega_g <= omega_lim(w), beta >= beta_min(w)
// and tau_g <= rated torque; with an empty-effect table (beta_ps <= fine,
// omega_ps >= rated) it is the standard schedule. The limits are continuous
// in w, so the operating points are.
// The region is chosen by trying them in that logical order: TSR tracking,
// clipped to the speed limits, then rated torque when the transition torque
// would exceed it, and back to the transition when the above-rated pitch
// would fall below beta_min(w). Each is solved by damped Newton on the five
// unknowns [Theta_p, q, omega_g, tau_g, beta] with an exact (Jet) Jacobian.
// Stationarity is checked on the returned point: max_i |f_i| in SI units
// (rad/s^2, m/s^2) must be <= 1e-9, or the trim fails.
#ifndef FOWTCCD_CORE_MODEL_TRIM_H_
#define FOWTCCD_CORE_MODEL_TRIM_H_

#include <array>
#include <string>
#include <vector>

#include "core/model/fowt_model.h"

namespace fowtccd {

enum class Region { kMinSpeed, kBelowRated, kTransition, kAboveRated };
const char* RegionName(Region r);

struct OperatingPoint {
  double wind_mps = 0;
  std::array<double, kNumStates> x{};
  std::array<double, kNumControls> u{};
  std::array<double, kNumOutputs> y{};
  Region region = Region::kBelowRated;
  double residual = 0;                  // max |f_i|, SI
  bool rotor_table_extrapolated = false;
};

struct TrimResult {
  bool ok = false;
  std::string message;  // why not, when !ok
  OperatingPoint point;
};

struct TrimOptions {
  double tolerance = 1e-9;  // on max |f_i|
  int max_iterations = 60;
};

// Trims one design at one wind. A statically unstable design is refused
// (ok = false, message says why); it is never trimmed.
[[nodiscard]] TrimResult Trim(const FowtModel& model, double wind_mps,
                              const TrimOptions& options = {});

// The wind at which the trim turns above rated, the transition torque
// reaching rated (bisection on trimmed points between cut-in and cut-out).
// Returns NaN when no trim exists in [cut-in, cut-out].
double RatedWindSpeed(const FowtModel& model);

// Rated generator torque implied by the schedule: P / (eta omega_rated).
double RatedGenTorque(const StudyConfig& config);

// beta_min(w), rad, and omega_lim(w), rad/s, of the schedule above.
double ScheduleMinBladePitch(const StudyConfig& config, double wind_mps);
double ScheduleSpeedLimit(const StudyConfig& config, double wind_mps);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_MODEL_TRIM_H_
