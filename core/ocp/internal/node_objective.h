// The objective of Problem (OC) at one node, in the solvers' scaled
// variables (internal): the one definition of its value, gradient and
// Hessian, used by OcpProblem::Objective, by the Ceres backend (the KKT
// conditions through internal/scaled_transcription.h, the least-squares
// residuals of internal/ceres_costs.h) and by Ipopt.
//
// With z_k the scaled node vector and the absolute quantities
//   tau = tau_o + s_tau z_tau,        beta = beta_o + s_beta z_beta,
//   omega = omega_o + s_omega z_omega, theta = theta_o + s_theta z_theta
// (generator torque, blade pitch, generator speed, platform pitch; s the
// scales of OcpProblem), node k contributes
//   f_k = w (a_tau (tau - r_tau)^2 + a_beta (beta - r_beta)^2
//            + a_theta theta^2 - ke tau omega),
// ke = k eta, w a weight the caller chooses (the trapezoid weight of the
// node, divided by h or by the horizon), and the control penalty's
// reference r = (tau_o, beta_o) for ControlPenalty::kDeviation (then
// tau - r_tau = s_tau z_tau: the penalty weighs the deviation variables),
// r = 0 for kAbsolute. Gradient:
//   df/dz_tau   = w (2 a_tau (tau - r_tau) - ke omega) s_tau
//   df/dz_beta  = w 2 a_beta (beta - r_beta) s_beta
//   df/dz_theta = w 2 a_theta theta s_theta
//   df/dz_omega = -w ke tau s_omega
// Hessian (constant, the same for both forms): 2 w a s^2 on the diagonal
// entries of tau, beta and theta, -w ke s_tau s_omega at (tau, omega) and
// (omega, tau).
#ifndef FOWTCCD_CORE_OCP_INTERNAL_NODE_OBJECTIVE_H_
#define FOWTCCD_CORE_OCP_INTERNAL_NODE_OBJECTIVE_H_

#include "core/ocp/ocp_problem.h"

namespace fowtccd::internal {

struct NodeObjective {
  NodeObjective(const OcpProblem& p, int k, double weight)
      : i_tau(p.num_states()), i_beta(p.num_states() + 1), i_omega(p.omega_index()),
        i_theta(p.theta_index()),
        s_tau(p.control_scale()(0)), s_beta(p.control_scale()(1)),
        s_omega(p.state_scale()(i_omega)), s_theta(p.state_scale()(i_theta)),
        tau0(p.uo(k)(0)), beta0(p.uo(k)(1)), omega0(p.xo(k)(i_omega)),
        theta0(p.xo(k)(i_theta)),
        r_tau(p.options().control_penalty.value() == ControlPenalty::kDeviation ? tau0 : 0),
        r_beta(p.options().control_penalty.value() == ControlPenalty::kDeviation ? beta0 : 0),
        a_tau(p.options().torque_penalty), a_beta(p.options().pitch_penalty),
        a_theta(p.options().platform_pitch_penalty),
        ke(p.options().power_weight * p.options().gen_efficiency), w(weight) {}

  double Tau(const double* zk) const { return tau0 + s_tau * zk[i_tau]; }
  double Beta(const double* zk) const { return beta0 + s_beta * zk[i_beta]; }
  double Omega(const double* zk) const { return omega0 + s_omega * zk[i_omega]; }
  double Theta(const double* zk) const { return theta0 + s_theta * zk[i_theta]; }

  double Value(const double* zk) const {
    const double tau = Tau(zk), beta = Beta(zk), omega = Omega(zk), theta = Theta(zk);
    return w * (-ke * tau * omega + a_tau * (tau - r_tau) * (tau - r_tau) +
                a_beta * (beta - r_beta) * (beta - r_beta) + a_theta * theta * theta);
  }
  // g[i] += df/dz_i.
  void AddGradient(const double* zk, double* g) const {
    const double tau = Tau(zk), omega = Omega(zk);
    g[i_tau] += w * (2 * a_tau * (tau - r_tau) - ke * omega) * s_tau;
    g[i_beta] += w * 2 * a_beta * (Beta(zk) - r_beta) * s_beta;
    g[i_theta] += w * 2 * a_theta * Theta(zk) * s_theta;
    g[i_omega] += -w * ke * tau * s_omega;
  }
  double HessianTauTau() const { return 2 * w * a_tau * s_tau * s_tau; }
  double HessianBetaBeta() const { return 2 * w * a_beta * s_beta * s_beta; }
  double HessianThetaTheta() const { return 2 * w * a_theta * s_theta * s_theta; }
  double HessianTauOmega() const { return -w * ke * s_tau * s_omega; }

  int i_tau, i_beta, i_omega, i_theta;  // indices in z_k
  double s_tau, s_beta, s_omega, s_theta;
  double tau0, beta0, omega0, theta0;  // the operating point
  double r_tau, r_beta;                // the control penalty's reference
  double a_tau, a_beta, a_theta, ke, w;
};

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_NODE_OBJECTIVE_H_
