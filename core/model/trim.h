// Stationary operating points xi_o(w), u_o(w): f(xi_o, u_o, w) = 0 under the
// standard variable-speed, variable-pitch schedule.
//
// Regions (the schedule's two extra equations; the other five are f = 0 for
// the five states, rates zero):
//   kMinSpeed     omega_g = omega_min,    beta = max(beta_fine, beta*(lambda))
//                 (beta* maximizes Cp at lambda, as ROSCO does at low wind)
//   kBelowRated   lambda = lambda_opt,    beta = beta_fine   (TSR tracking)
//   kTransition   omega_g = omega_rated,  beta = beta_fine   (torque rising)
//   kAboveRated   omega_g = omega_rated,  tau_g = P_rated / (eta omega_rated)
// The region is chosen by trying them in that logical order: TSR tracking,
// clipped to the speed limits, then rated torque when the transition torque
// would exceed it. Each is solved by damped Newton on the five unknowns
// [Theta_p, q, omega_g, tau_g, beta] with an exact (Jet) Jacobian.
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

// The wind at which the transition torque reaches rated torque (bisection on
// trimmed points). Returns NaN when no trim exists in [cut-in, cut-out].
double RatedWindSpeed(const FowtModel& model);

// Rated generator torque implied by the schedule: P / (eta omega_rated).
double RatedGenTorque(const StudyConfig& config);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_MODEL_TRIM_H_
