// The generator-torque feedback an OpenFAST/WEIS linearization leaves in A,
// and its removal: open-loop linear models from closed-loop linearizations.
//
// OpenFAST linearizes the coupled system with ServoDyn's torque law on (WEIS:
// the simple variable-speed law below rated, VSContrl 1; the ROSCO decks:
// ROSCO's torque law). That law feeds the speed back onto the torque,
//   delta_tau = delta_tau_in + k delta_s,
// so the model in a `.lin` file or in SS2py.mat is the closed loop
//   A_cl = A_ol + b k e_s^T,   C_cl = C_ol + d k e_s^T,   B, D unchanged,
// with b = B[:, tau] and d = D[:, tau] the torque input's columns and e_s the
// unit vector of the speed state s. fowtccd books power as eta tau_in omega,
// the torque *input* times speed: on the closed loop an optimizer drives
// tau_in to its bound while the hidden law cancels most of it. The open loop
//   A_ol = A_cl - b k e_s^T,   C_ol = C_cl - d k e_s^T
// is the model fowtccd's objective assumes (the output rows that carry
// generator torque or power are corrected by the same formula).
//
// k comes from the model itself. A rigid drivetrain with gearbox ratio N,
// aerodynamic rotor torque Q and generator torque tau gives for the speed
// state (generator speed N omega_r as in fowtccd's ROM, or rotor speed as
// OpenFAST's generator DOF; both IEA-15MW, direct drive, N = 1)
//   s' = c (Q(x, u) - N tau)      (c = N/J or 1/J, J rotor-side inertia).
// With the law closed, the speed row of A is
//   A[s, :] = c C_Q + b_s k e_s^T,    b_s = B[s, tau] = -c N,
// where C_Q, D_Q are the aerodynamic-torque output's rows (OpenFAST's
// `AD RtAeroMxh`, N m, named rotor_torque_Nm). Hence c = -b_s / N and
//   k = (A[s, s] - c C_Q[s]) / b_s = A[s, s] / b_s + C_Q[s] / N,
// in N m per unit of s (N m s/rad). The law does not act on the other inputs
// (wind, blade pitch), so B[s, j] = c D_Q[j] there: their least-squares ratio
//   c_B = sum_j B[s, j] D_Q[j] / sum_j D_Q[j]^2   (j != tau)
// must equal c. |c_B - c| / |c| (the drivetrain mismatch) tells a wrong
// gearbox ratio (off by N) or a wrong torque unit (kN m read as N m: off by
// 1000) from a model the drivetrain equation explains; it is checked.
//
// Measured (tests/torque_feedback_test.cc): SS2py.mat k = 2 tau_o/omega_o
// (ServoDyn's simple law) within 3e-4 at 3..11.3 m/s and |k| < 3e-4 of that
// above rated; the ROSCO `.lin` set 2 tau/omega at 5-6 m/s, 330-430 MN m s
// at 7-10 m/s, ~0 above rated; fowtccd's own ROM (open loop) k = 0 to
// rounding. Drivetrain mismatch <= 1.5e-3 on both files.
#ifndef FOWTCCD_CORE_LINEAR_TORQUE_FEEDBACK_H_
#define FOWTCCD_CORE_LINEAR_TORQUE_FEEDBACK_H_

#include <string>
#include <vector>

#include "core/linear/linear_model_set.h"

namespace fowtccd {

// The names the estimate reads in a LinearModelSet.
inline constexpr char kSpeedStateName[] = "gen_speed_radps";
inline constexpr char kTorqueInputName[] = "gen_torque_Nm";
// The aerodynamic rotor torque, N m (OpenFAST `AD RtAeroMxh`).
inline constexpr char kAeroTorqueOutputName[] = "rotor_torque_Nm";

struct TorqueFeedbackOptions {
  // N of the drivetrain equation above (IEA-15MW: 1, direct drive).
  double gearbox_ratio = 1.0;
  // Largest drivetrain mismatch |c_B - c| / |c| accepted. The `.lin` files
  // are single precision and azimuth-averaged: measured <= 1.5e-3 on them
  // and on SS2py.mat. A wrong gearbox ratio or torque unit is off by a
  // factor (N, 1000), so 2 % separates the two with room on both sides.
  double max_drivetrain_mismatch = 0.02;
  bool IsValid(std::string* error) const;
};

struct TorqueFeedbackPoint {
  double wind_mps = 0;
  double gain_Nm_s_per_rad = 0;   // k
  double drivetrain_mismatch = 0;  // |c_B - c| / |c|
};

struct TorqueFeedbackReport {
  std::vector<TorqueFeedbackPoint> points;  // one per model, wind order
  // The largest |k| and its wind, and the mismatch, on one line.
  std::string BriefReport() const;
  std::vector<double> gains_Nm_s_per_rad() const;
};

// k at every point of `set`. Throws InputError naming set.source when the
// speed state, the torque input or the aerodynamic-torque output is
// missing, when b_s or the aerodynamic derivatives with respect to the
// inputs vanish (nothing to estimate from), or when the drivetrain mismatch
// exceeds options.max_drivetrain_mismatch (the message names the wind).
// Throws std::invalid_argument for options that are not IsValid.
[[nodiscard]] TorqueFeedbackReport EstimateTorqueFeedback(
    const LinearModelSet& set, const TorqueFeedbackOptions& options);

// Closes a torque loop with gain gains[i] at point i:
//   A += b k e_s^T,  C += d k e_s^T.
// A negative gain opens one. Throws std::invalid_argument unless
// gains.size() equals the number of points, InputError naming set->source
// when the speed state or the torque input is absent.
void AddTorqueFeedback(const std::vector<double>& gains_Nm_s_per_rad,
                       LinearModelSet* set);

// EstimateTorqueFeedback, then AddTorqueFeedback with -k: the open-loop
// model. Returns the k removed per wind.
TorqueFeedbackReport RemoveTorqueFeedback(const TorqueFeedbackOptions& options,
                                          LinearModelSet* set);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_LINEAR_TORQUE_FEEDBACK_H_
