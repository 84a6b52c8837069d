// Problem (OC) of the paper transcribed on an equidistant mesh.
//
// Unknowns (deviation variables, the paper's Eq. (operatingpoint)): at every
// node t_k = k h, k = 0..N-1, the state deviation x_k = xi_D(t_k) (n) and
// the control deviation v_k = u_D(t_k) = [tau_g, beta] - u_o(w_k) (2). The
// solvers see them scaled to order one: x = S_x x~, v = S_u v~.
//
// Dynamics, LPV with the operating-point term (Eq. (dynamics)):
//   x' = A(w) x + B_u(w) v - d,   d = (d xi_o / d w)(w) dw/dt,
// trapezoidal defects for k = 0..N-2:
//   c_k = x_{k+1} - x_k - h/2 (f_k + f_{k+1}) = 0,   f_k = A_k x_k + B_k v_k - d_k,
// initial condition x_0 = 0 (xi(0) = xi_o(w(0))).
//
// Objective, composite trapezoid:
//   J = int_0^tf ( -k eta tau_g omega_g + a_tau (tau_g - r_tau)^2
//                  + a_beta (beta - r_beta)^2 + a_theta Theta_p^2 ) dt
// with tau_g = tau_o + v_0, omega_g = omega_o + x_iw, etc. (the bilinear
// power term expanded exactly about the operating point). The control
// penalty's reference r = (r_tau, r_beta) is the operating schedule u_o(w)
// for ControlPenalty::kDeviation, i.e. a_tau v_0^2 + a_beta v_1^2 in the
// deviation variables, and 0 for kAbsolute (a_tau tau_g^2 + a_beta beta^2).
// The solvers minimize J / tf.
//
// Bounds (absolute): 0 <= omega_g <= omega_max, Theta_p <= Theta_max,
// 0 <= tau_g <= tau_max, 0 <= beta <= beta_max, and upper bounds on the
// chosen outputs y_j = y_o,j + C_j x + D_j [0; v]. State and output bounds
// hold at nodes 1..N-1: node 0 is the fixed operating point, which may sit
// on the wrong side of a bound (rated speed 0.7917 rad/s > omega_max 0.785
// rad/s); control bounds hold at every node.
#ifndef FOWTCCD_CORE_OCP_OCP_PROBLEM_H_
#define FOWTCCD_CORE_OCP_OCP_PROBLEM_H_

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/config/study_config.h"
#include "core/lpv/lpv_model.h"
#include "core/wind/wind_series.h"

namespace fowtccd {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct OutputBound {
  std::string name;  // an output of the LPV model
  double max = 0;    // SI
};

// The bounds and weights of Problem (OC). The study config is their one
// source: every member starts unset (NaN) and IsValid rejects an unset one,
// so build them with OcpOptionsFromConfig and change what a study varies.
struct OcpOptions {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  double omega_max_radps = kUnset;
  double theta_max_rad = kUnset;
  double torque_max_Nm = kUnset;
  double pitch_max_rad = kUnset;
  std::vector<OutputBound> output_bounds;
  double power_weight = kUnset;            // k
  double torque_penalty = kUnset;          // a_tau
  double pitch_penalty = kUnset;           // a_beta
  double platform_pitch_penalty = kUnset;  // a_theta
  // What a_tau and a_beta weigh: the deviation from the schedule u_o(w) or
  // the absolute controls (unset: invalid).
  std::optional<ControlPenalty> control_penalty;
  double gen_efficiency = kUnset;          // eta
  // State and output bounds hold from this time on (and never at node 0).
  // The initial operating point can violate the speed bound (rated speed
  // 0.7917 rad/s > 0.7850 rad/s); a few seconds let the controls bring the
  // turbine within it, so an infeasible verdict is about the case, not the
  // start.
  double bounds_start_s = kUnset;
  bool IsValid(std::string* error) const;
};

// Table 1 of the paper from the config (constraints, objective, drivetrain
// efficiency; output bounds on tower-base fore-aft shear and side-to-side
// moment when constraints.output_bounds is true, none when it is false, as
// in the authors' code). theta_max_deg and omega_max_radps replace the config's
// constraints.platform_pitch_max_deg and gen_speed_max_radps when given.
OcpOptions OcpOptionsFromConfig(const StudyConfig& config,
                                std::optional<double> theta_max_deg = std::nullopt,
                                std::optional<double> omega_max_radps = std::nullopt);

class OcpProblem {
 public:
  // Evaluates the LPV model at every node (one batch). Throws InputError if
  // the model lacks the generator-speed or platform-pitch state, the torque
  // or pitch input, or a bounded output.
  OcpProblem(const LpvModel& lpv, const WindOnMesh& wind,
             const OcpOptions& options);

  int nodes() const { return N_; }
  int num_states() const { return n_; }
  int vars_per_node() const { return n_ + 2; }
  int num_vars() const { return N_ * (n_ + 2); }
  int num_outputs_bounded() const { return static_cast<int>(bounds_.size()); }
  double h() const { return h_; }
  double horizon() const { return h_ * (N_ - 1); }
  const OcpOptions& options() const { return options_; }
  int omega_index() const { return iw_; }
  int theta_index() const { return it_; }

  // Scales: x = sx .* x~, v = su .* v~.
  const Eigen::VectorXd& state_scale() const { return sx_; }
  const Eigen::Vector2d& control_scale() const { return su_; }

  // Per-node data.
  const Eigen::MatrixXd& A(int k) const { return A_[k]; }
  const Eigen::MatrixXd& Bu(int k) const { return B_[k]; }
  // Views into the per-node arrays (no copies: the solvers call these in
  // their residual and Jacobian loops).
  Eigen::MatrixXd::ConstColXpr d(int k) const { return d_.col(k); }
  Eigen::MatrixXd::ConstColXpr xo(int k) const { return xo_.col(k); }
  Eigen::MatrixXd::ConstColXpr uo(int k) const { return uo_.col(k); }
  double wind(int k) const { return wind_(k); }
  const std::vector<OutputBound>& output_bounds() const { return bounds_; }
  // Bounded output j at node k (SI) for the unscaled deviations x, v.
  double Output(int j, int k, const Eigen::VectorXd& x, const Eigen::Vector2d& v) const {
    return yo_(j, k) + C_[k].row(j).dot(x) + D_[k].row(j).dot(v);
  }
  // The scale of output bound j (|max|, at least 1e-9): violations and the
  // solvers' constraint rows are in these units.
  double bound_scale(int j) const { return bound_scale_[j]; }

  // Trapezoid weight of node k (h/2 at the ends, h inside).
  double Weight(int k) const { return (k == 0 || k == N_ - 1) ? 0.5 * h_ : h_; }

  // Unscaled deviations from a scaled solver vector z.
  void Unscale(const double* z, int k, Eigen::VectorXd* x, Eigen::Vector2d* v) const;

  // Scaled defect of interval k (n values; S_x^-1 c_k).
  void Defect(const double* z, int k, double* c) const;
  // The same defect as an affine map of the scaled node vectors:
  // S_x^-1 c_k = M0 z_k + M1 z_{k+1} + c0, M0 and M1 of size n x (n+2).
  void DefectBlocks(int k, RowMajorMatrix* M0, RowMajorMatrix* M1, Eigen::VectorXd* c0) const;
  // Bounded output j at node k, scaled by its bound: (y - max) / |max| =
  // g0 + row . z_k (row of size n+2). <= 0 when satisfied.
  void ScaledOutputBound(int j, int k, Eigen::RowVectorXd* row, double* g0) const;
  // The objective J (paper's integral, not divided by tf).
  double Objective(const double* z) const;
  // Mean generator power over the horizon (trapezoid), W.
  double AveragePower(const double* z) const;
  // Largest |scaled defect| and largest bound violation (scaled by the
  // bounded quantity's scale).
  double MaxDefect(const double* z) const;
  double MaxViolation(const double* z) const;
  // Names of the constraints active (within tol, scaled) somewhere.
  std::vector<std::string> ActiveConstraints(const double* z, double tol) const;

  // Whether state and output bounds apply at node k.
  bool StateBoundsAt(int k) const {
    return k > 0 && k * h_ >= options_.bounds_start_s - 1e-9 * h_;
  }
  // Simple bounds of the scaled node variables at node k (lo, hi of size n+2;
  // +-inf where unbounded). Node 0 states are fixed at 0.
  void VariableBounds(int k, double* lo, double* hi) const;

 private:
  OcpOptions options_;
  int N_ = 0, n_ = 0, iw_ = -1, it_ = -1;
  double h_ = 0;
  Eigen::VectorXd wind_, sx_;
  Eigen::Vector2d su_;
  std::vector<Eigen::MatrixXd> A_, B_, C_, D_;
  Eigen::MatrixXd d_, xo_, uo_, yo_;
  std::vector<OutputBound> bounds_;
  std::vector<double> bound_scale_;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OCP_OCP_PROBLEM_H_
