// Residual blocks of the Ceres backend (internal; exposed for tests).
#ifndef FOWTCCD_CORE_OCP_INTERNAL_CERES_COSTS_H_
#define FOWTCCD_CORE_OCP_INTERNAL_CERES_COSTS_H_

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/ocp/internal/hinge_layout.h"
#include "core/ocp/internal/node_objective.h"
#include "core/ocp/internal/scaled_transcription.h"

namespace fowtccd::internal {

// Penalty parameters and multipliers shared by all residual blocks; the
// outer augmented-Lagrangian loop updates them between inner solves.
struct AlState {
  double mu_defect = 30;
  double mu_hinge = 10;
  std::vector<double> lambda_defect;  // (N-1) * n
  std::vector<double> lambda_hinge;   // N * hinges_per_node
  int hinges_per_node = 0;
};

// Trapezoidal defect of interval k as sqrt(mu) (c + lambda / mu), from the
// constant Jacobian blocks of the scaled transcription. Parameter blocks:
// the node vectors z_k = [x~_k, v~_k] and z_{k+1} (n + 2 each).
class DefectCost : public ceres::CostFunction {
 public:
  DefectCost(const ScaledTranscription& t, int k, AlState* al)
      : M0_(t.M0[k]), M1_(t.M1[k]), c0_(t.c0[k]), k_(k), n_(t.n), nz_(t.nz), al_(al) {
    set_num_residuals(n_);
    mutable_parameter_block_sizes()->assign({nz_, nz_});
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    const double s = std::sqrt(al_->mu_defect);
    const double* lam = al_->lambda_defect.data() + k_ * n_;
    for (int i = 0; i < n_; ++i) r[i] = s * (Raw(x, i) + lam[i] / al_->mu_defect);
    if (J) {
      const int m = n_ * nz_;
      if (J[0]) for (int i = 0; i < m; ++i) J[0][i] = s * M0_.data()[i];
      if (J[1]) for (int i = 0; i < m; ++i) J[1][i] = s * M1_.data()[i];
    }
    return true;
  }
  double Raw(double const* const* x, int i) const {  // unpenalized c_i
    const double* a = M0_.data() + i * nz_;
    const double* b = M1_.data() + i * nz_;
    double c = c0_(i);
    for (int j = 0; j < nz_; ++j) c += a[j] * x[0][j] + b[j] * x[1][j];
    return c;
  }

 private:
  const RowMajorMatrix& M0_;
  const RowMajorMatrix& M1_;
  const Eigen::VectorXd& c0_;
  int k_, n_, nz_;
  AlState* al_;
};

// Objective terms and PHR hinges of node k (one parameter block, the node
// vector z_k = [x~_k, v~_k]). The objective f_k = J_k / h
// (internal/node_objective.h, r the control penalty's reference) as
// squares, 1/2 (r0^2 + r1^2 + r2^2 + r3^2) = f_k + w C (C the shift, a
// constant):
//   residuals 0, 1: the torque penalty and the power term together,
//     a (tau - r_tau)^2 - k eta tau omega
//       = a (tau - r_tau - kappa omega)^2 - b omega^2 - k eta r_tau omega
//     with kappa = k eta / (2 a), b = (k eta)^2 / (4 a):
//     r1 = sqrt(2 w a) (tau - r_tau - kappa omega)   (linear: exact curvature)
//     r0 = sqrt(2 w (C - b omega^2 - k eta r_tau omega))  (the rest, shifted)
//     With a = 0: r0 = sqrt(2 w (C - k eta tau omega)), r1 = 0.
//   residuals 2, 3: sqrt(2 w a) * (beta - r_beta, theta)
//   then the hinges g <= 0 of internal/hinge_layout.h as
//   sqrt(mu) max(0, g + lambda/mu).
class NodeCost : public ceres::CostFunction {
 public:
  static constexpr int kObjectiveResiduals = 4;
  static constexpr int kMaxOutputs = 16;
  NodeCost(const OcpProblem& p, const ScaledTranscription& t, int k, AlState* al, double shift)
      : p_(p), t_(t), f_(p, k, p.Weight(k) / p.h()), k_(k), nb_(t.nb), al_(al),
        shift_(shift) {
    if (nb_ > kMaxOutputs) throw std::invalid_argument("NodeCost: too many bounded outputs");
    set_num_residuals(kObjectiveResiduals + kNumSimpleHinges + nb_);
    mutable_parameter_block_sizes()->assign({t.nz});
  }

  // A speed bound above this multiple of the largest scheduled speed is
  // too loose to act (twice the rated rotor speed is far past any
  // trajectory of a turbine with its power and pitch limits), so the shift
  // is sized for that speed instead of the bound: sized for the bound, a
  // loose one (1e6 rad/s) made C ~ 1e12 times the objective, r0 lost the
  // power term to rounding and a feasible case was declared infeasible.
  static constexpr double kLooseSpeedBoundFactor = 2.0;

  // The shift C of p: it keeps r0's argument positive with a margin of 3x
  // its largest value at speeds up to om_ref = max(1, min(omega_max,
  // kLooseSpeedBoundFactor x the largest scheduled speed)) (r_tau up to the
  // largest scheduled torque); r0's argument stays positive up to about
  // sqrt(3) om_ref.
  static double Shift(const OcpProblem& p) {
    const OcpOptions& o = p.options();
    const double ke = o.power_weight * o.gen_efficiency;
    double om_sched = 0;
    for (int k = 0; k < p.nodes(); ++k) {
      om_sched = std::max(om_sched, std::abs(p.xo(k)(p.omega_index())));
    }
    const double om_ref =
        std::max(std::min(o.omega_max_radps, kLooseSpeedBoundFactor * om_sched), 1.0);
    if (o.torque_penalty == 0) return 3 * ke * o.torque_max_Nm * om_ref;
    double r_ref = 0;
    if (o.control_penalty.value() == ControlPenalty::kDeviation) {
      for (int k = 0; k < p.nodes(); ++k) r_ref = std::max(r_ref, std::abs(p.uo(k)(0)));
    }
    return 3 * (ke * ke / (4 * o.torque_penalty) * om_ref + ke * r_ref) * om_ref;
  }

  bool Evaluate(double const* const* x, double* r, double** J) const override {
    const NodeObjective& f = f_;
    const int iw = f.i_omega, it = f.i_theta, jt = f.i_tau, jb = f.i_beta;
    const double tau = f.Tau(x[0]), beta = f.Beta(x[0]);
    const double om = f.Omega(x[0]), th = f.Theta(x[0]);
    const double w = f.w, ke = f.ke;
    const int nz = t_.nz;
    if (J && J[0]) std::fill(J[0], J[0] + num_residuals() * nz, 0.0);
    auto jac = [&](int row, int col, double v) {
      if (J && J[0]) J[0][row * nz + col] = v;
    };
    const double qt = std::sqrt(2 * w * f.a_tau);
    const double qb = std::sqrt(2 * w * f.a_beta);
    const double qh = std::sqrt(2 * w * f.a_theta);
    if (f.a_tau > 0) {
      // a (tau - r)^2 - ke tau om = a (tau - r - kappa om)^2 - bq om^2 - ke r om:
      // a linear residual with exact curvature plus a remainder in om alone,
      // shifted.
      const double kappa = ke / (2 * f.a_tau);
      const double bq = ke * ke / (4 * f.a_tau);
      const double arg = std::max(shift_ - bq * om * om - ke * f.r_tau * om, 1e-12 * shift_);
      r[0] = std::sqrt(2 * w * arg);
      jac(0, iw, -w * (2 * bq * om + ke * f.r_tau) / r[0] * f.s_omega);
      r[1] = qt * (tau - f.r_tau - kappa * om);
      jac(1, jt, qt * f.s_tau);
      jac(1, iw, -qt * kappa * f.s_omega);
    } else {
      // Power alone, shifted so the argument stays positive.
      const double arg = std::max(shift_ - ke * tau * om, 1e-12 * shift_);
      r[0] = std::sqrt(2 * w * arg);
      const double dr = -w * ke / r[0];  // d r0 / d(tau omega)
      jac(0, iw, dr * tau * f.s_omega);
      jac(0, jt, dr * om * f.s_tau);
      r[1] = 0;
    }
    r[2] = qb * (beta - f.r_beta);
    jac(2, jb, qb * f.s_beta);
    r[3] = qh * th;
    jac(3, it, qh * f.s_theta);
    // Hinges: sqrt(mu) max(0, g + lambda/mu), each g linear in z_k with the
    // gradient dg/dz (side times a unit vector for the simple bounds).
    const double mu = al_->mu_hinge, s = std::sqrt(mu);
    const double* lam = al_->lambda_hinge.data() + k_ * al_->hinges_per_node;
    double g[kNumSimpleHinges + kMaxOutputs];
    Hinges(x[0], g);
    for (int h = 0; h < kNumSimpleHinges + nb_; ++h) {
      const int row = kObjectiveResiduals + h;
      const double a = g[h] + lam[h] / mu;
      r[row] = a > 0 ? s * a : 0;
      if (a <= 0 || !J || !J[0]) continue;
      if (h < kNumSimpleHinges) {
        J[0][row * nz + kSimpleHinges[h].Index(p_)] = s * kSimpleHinges[h].side;
      } else {
        for (int i = 0; i < nz; ++i) J[0][row * nz + i] = s * t_.G[k_](h - kNumSimpleHinges, i);
      }
    }
    return true;
  }

  // The raw hinge values g (<= 0 when satisfied; -1e30 where a bound does
  // not apply), in the order of internal/hinge_layout.h.
  void Hinges(const double* zk, double* g) const {
    const auto& lo = t_.lo[k_];
    const auto& hi = t_.hi[k_];
    const bool states = p_.StateBoundsAt(k_);
    for (int h = 0; h < kNumSimpleHinges; ++h) {
      const SimpleHinge& sh = kSimpleHinges[h];
      const int i = sh.Index(p_);
      if (sh.is_state() && !states) {
        g[h] = -1e30;
      } else {
        g[h] = sh.side < 0 ? lo(i) - zk[i] : zk[i] - hi(i);
      }
    }
    for (int j = 0; j < nb_; ++j) {
      g[HingeLayout::Output(j)] = states ? t_.OutputBound(k_, j, zk) : -1e30;
    }
  }

 private:
  const OcpProblem& p_;
  const ScaledTranscription& t_;
  NodeObjective f_;
  int k_, nb_;
  AlState* al_;
  double shift_;
};

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_CERES_COSTS_H_
