// Nonlinear replay of an optimal control trajectory, and the rotor's power
// ceiling.
//
// Problem (OC) (core/ocp) optimizes a linear (LPV) model. Its optimum is
// physically achievable only if the nonlinear plant, driven by the same
// controls in the same wind, does what the linear model said. The replay
// integrates the reduced-order nonlinear model (core/model/fowt_model.h)
//   xi' = f(xi, u(t), w(t); x_p),   xi(0) = xi_o(w(0))   (trim at w(0))
// with the optimum's absolute controls u(t) = u_o(w_k) + v_k and the mesh
// wind w_k, both piecewise linear between the mesh nodes t_k = k h (the
// transcription's trapezoid sees them at the nodes only). For a `rom` source
// this is the plant the LPV model linearizes; for `lin:`/`mat:` sources it is
// the nominal plant's ROM (ReplayResult::plant_is_source says which).
//
// Integrator: classical fourth-order Runge-Kutta on the mesh, each interval
// [t_k, t_k+1] split into s = ceil(h / max_step_s) equal steps (controls and
// wind evaluated at the stage times by the linear interpolation). The step
// bound 0.25 s is one step per interval of the study's mesh (600 s, 2,500
// nodes: h = 0.240 s). The fastest mode is the tower's fore-aft one (0.515
// Hz): h omega = 0.81, well inside RK4's stability interval (2.78). Halving
// the step changes the replayed power of a near-rated optimum by ~3e-7
// relative, its peak speed by ~3e-5 rad/s, peak pitch by ~3e-5 deg and the
// tower-base shear and moment peaks by 0.07 % and 0.12 % (replay_test.cc,
// Replay.StepHalvingOnAnOptimum; Integrator.FourthOrderByStepHalving checks
// the order).
//
// Reported, from the replayed states (SI unless the name says):
//   avg_power_W   (1/t_f) sum_k w_k eta tau_g,k omega_g,k, w_k the OCP's
//                 trapezoid weights (OcpProblem::Weight): the OCP's own
//                 quadrature of its average power, on the replayed speed;
//   max_platform_pitch_deg, max_gen_speed_radps: over every RK4 step from
//                 the OCP's bounds_start_s on (the bounds' own window; the
//                 initial rated speed 0.7917 rad/s is above omega_max);
//   min_gen_speed_radps: over the whole horizon;
//   time_above_speed_s / time_above_pitch_s: time, per RK4 step from
//                 bounds_start_s on, with omega_g > 1.001 omega_max or
//                 Theta_p > Theta_max + 0.05 deg (a replay riding its bound,
//                 as the optima do above rated, is not counted);
//   max_twr_bs_fxt_N, max_twr_bs_myt_Nm: largest tower-base fore-aft shear
//                 and bending moment (model outputs kOutTwrBsFxt/Myt) at the
//                 nodes.
//
// Verdict (thresholds in ReplayOptions, first match wins):
//   diverged    a non-finite state;
//   stalled     the rotor stopped: omega_g <= 0 at a node (past it the model
//               would run the rotor backwards, outside its rotor table, so
//               a divergence after it is not the turbine's);
//   diverged    |Theta_p| > 20 deg (the model's linear
//               hydrostatics C55 Theta and the small-angle rotor geometry are
//               not valid there; the 6 deg optima stay below 6.1 deg), or
//               omega_g > 1.5 omega_max (runaway: 25 % above the ROSCO
//               overspeed fault limit of 1.2 rated);
//   stalled     at some node omega_g below half of the optimum's own speed
//               there, or omega_g <= 0 (the rotor collapsed; the optima
//               themselves may slow the rotor far below its 5 rpm schedule,
//               to 0.14 rad/s at the end of case 1, so the reference is the
//               plan, not the schedule);
//   drifted     |P_replay - P_opt| > 2 % P_opt, or omega_g > 1.02 omega_max,
//               or Theta_p > Theta_max + 0.5 deg;
//   consistent  otherwise.
// The margins are measured: the open-loop replays of the ROM's own 6 deg
// optima at the nominal plant exceed omega_max by at most 1.4 % (case 5;
// 1.7 % before the schedule's peak shaving) and stay below Theta_max, with
// power within 0.9 % for cases 2-11; case 1 (4 m/s) replays 4.4 % above its optimum (model error:
// the optimum runs the rotor ~30 % below the operating point its linear
// models are taken at). Nothing feeds back in an open-loop replay; a
// tracking replay (torque and blade pitch proportional to the speed error
// against the optimum's speed) was measured and rejected: it did not reduce
// the drift (case 4: 0.804 rad/s instead of 0.794) nor case 1's error
// (+5.5 %), and blade-pitch gains of 2-4 s destabilize the platform (the
// floating turbine's negative damping: 16-17 deg in case 6), docs/ocp.md.
//
// Power ceiling of a wind case (PowerCeiling):
//   P_max = eta 1/2 rho A Cp_max <w^3>
//           + eta 1/2 J (omega_r,0^2 - omega_r,lo^2) / t_f
// with <w^3> the trapezoid mean of the mesh wind cubed, Cp_max the largest
// value of the rotor table's interpolant (CpMax), J the rotor-side drivetrain
// inertia, omega_r,0 the optimum's initial rotor speed (the OCP's operating
// point at w(0)) and omega_r,lo = 0 the OCP's
// lower speed bound (a true bound: the rotor may give up all its kinetic
// energy). Generator power is eta (P_aero - dE_kin/dt) and
// P_aero <= 1/2 rho A Cp_max v_n^3 with v_n <= w for a still platform;
// platform motion can lift <v_n^3> above <w^3> by about 3 sigma_v^2 / w^2
// (0.3 % for 0.3 m/s of rotor motion at 10 m/s), so an optimum above the
// ceiling is not physical.
#ifndef FOWTCCD_CORE_REPLAY_REPLAY_H_
#define FOWTCCD_CORE_REPLAY_REPLAY_H_

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/model/fowt_model.h"
#include "core/ocp/ocp_problem.h"
#include "core/wind/wind_series.h"

namespace fowtccd {

struct ReplayOptions {
  // RK4 step bound (see above).
  double max_step_s = 0.25;
  // consistent: relative power error and the bound margins.
  double power_tolerance = 0.02;
  double speed_margin = 0.02;  // relative to omega_max
  double pitch_margin_deg = 0.5;
  // stalled: omega_g below this fraction of the optimum's speed at a node.
  double stall_fraction = 0.5;
  // diverged: |Theta_p| above this, or omega_g above overspeed x omega_max.
  double divergence_pitch_deg = 20.0;
  double overspeed_factor = 1.5;
  bool IsValid(std::string* error) const;
};

enum class ReplayVerdict { kConsistent, kDrifted, kStalled, kDiverged };
// "consistent", "drifted", "stalled", "diverged".
const char* ReplayVerdictName(ReplayVerdict v);

// Controls and wind on an equidistant mesh, absolute (N m, rad, m/s), and
// the initial state.
struct ReplayInput {
  double h_s = 0;             // mesh step
  Eigen::VectorXd wind_mps;   // at the nodes
  Eigen::VectorXd torque_Nm;  // tau_g at the nodes
  Eigen::VectorXd pitch_rad;  // beta at the nodes
  std::array<double, kNumStates> x0{};
};

// The replayed trajectory at the mesh nodes and the extremes over every step.
struct ReplayTrajectory {
  Eigen::MatrixXd x;               // kNumStates x N, the states at the nodes
  Eigen::MatrixXd y;               // kNumOutputs x N, the outputs at the nodes
  bool finite = true;              // false: integration stopped at a non-finite state
  int steps = 0;                   // RK4 steps taken
  double max_abs_pitch_rad = 0;    // over the whole horizon
  double min_gen_speed_radps = 0;  // over the whole horizon
  // From `bounds_start_s` on (IntegrateReplay's argument), the bounds' window:
  double max_pitch_rad = 0, max_gen_speed_radps = 0;
  double time_above_speed_s = 0, time_above_pitch_s = 0;
};

// Integrates f from x0 with the controls and wind piecewise linear on the
// mesh, RK4 with ceil(h / max_step_s) steps per interval. omega_max,
// Theta_max and bounds_start_s only define the reported extremes and times
// above the bounds. Stops at the first non-finite state (finite = false; the
// columns from there on are NaN). Throws InputError for a mesh of fewer than
// 2 nodes, vectors of unequal length, h <= 0 or max_step_s <= 0.
ReplayTrajectory IntegrateReplay(const FowtModel& model, const ReplayInput& in, double max_step_s,
                                 double omega_max_radps = 1e300, double theta_max_rad = 1e300,
                                 double bounds_start_s = 0);

struct ReplayResult {
  ReplayVerdict verdict = ReplayVerdict::kDrifted;
  std::string reason;                 // which threshold decided the verdict
  bool plant_is_source = true;        // false: the nominal ROM replays another model
  double optimum_power_W = 0;         // the OCP's average power
  double avg_power_W = 0;             // replayed, the OCP's quadrature
  double power_error = 0;             // (replayed - optimum) / optimum
  double max_platform_pitch_deg = 0;  // from bounds_start_s on
  double max_gen_speed_radps = 0;     // from bounds_start_s on
  double min_gen_speed_radps = 0;     // whole horizon
  double time_above_speed_s = 0, time_above_pitch_s = 0;
  double max_twr_bs_fxt_N = 0, max_twr_bs_myt_Nm = 0;
  double replay_time_s = 0;  // wall clock, with the trim
  ReplayInput input;         // what was replayed
  // The plan at the nodes: the optimum's generator speed and platform pitch.
  Eigen::VectorXd optimum_speed_radps, optimum_pitch_rad;
  ReplayTrajectory trajectory;

  // One line: verdict, replayed vs optimal power, extremes, reason.
  std::string BriefReport() const;
};

// Replays the OCP solution z of `problem` on `model` (see above). The initial
// state is Trim(model, w(0)). Throws InputError when the trim at w(0) fails
// (callers that may meet such a wind check Trim first: below ~3 m/s the ROM
// makes no power), z does not fit the problem, or the options are invalid.
ReplayResult ReplaySolution(const FowtModel& model, const OcpProblem& problem,
                            const std::vector<double>& z, bool plant_is_source,
                            const ReplayOptions& options = {});

// The replayed trajectory as CSV: t_s, wind, the optimum's generator speed
// and platform pitch, the five replayed states, the controls, the replayed
// power and tower-base loads (SI, names as StateNames/OutputNames).
std::string ReplayCsv(const ReplayResult& r);

// The largest value of the rotor table's Cp interpolant over its rectangle:
// a scan at 4 points per cell, then a 101 x 101 scan over the two cells
// about the best point (the Catmull-Rom interpolant can exceed its nodes).
struct CpMaxPoint {
  double cp = 0, tsr = 0, pitch_rad = 0;
};
CpMaxPoint CpMax(const RotorPerformance& rotor);

struct PowerCeiling {
  double aero_W = 0;     // eta 1/2 rho A Cp_max <w^3>
  double kinetic_W = 0;  // eta 1/2 J (omega_r,0^2 - omega_r,lo^2) / t_f
  double total_W() const { return aero_W + kinetic_W; }
};
// The ceiling above for the mesh wind (trapezoid mean over the mesh of step
// h_s), initial generator speed omega_g,0 and lower speed bound omega_g,lo.
PowerCeiling ComputePowerCeiling(const FowtParameters& p, double cp_max,
                                 const Eigen::VectorXd& wind_mps, double h_s,
                                 double initial_gen_speed_radps, double min_gen_speed_radps = 0);

// The ceiling of `problem`'s wind case for the rotor and drivetrain of `p`:
// its mesh wind, omega_g,0 the problem's own initial speed (its operating
// point at w(0), where the optimum starts), omega_g,lo = 0. Needs no trim,
// so it holds for every source and wind.
PowerCeiling ComputeCaseCeiling(const FowtParameters& p, double cp_max, const OcpProblem& problem);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_REPLAY_REPLAY_H_
