// Residual blocks of the Ceres backend (internal; exposed for tests).
#ifndef FOWTCCD_CORE_OCP_INTERNAL_CERES_COSTS_H_
#define FOWTCCD_CORE_OCP_INTERNAL_CERES_COSTS_H_

#include <ceres/ceres.h>

#include <cmath>
#include <vector>

#include "core/ocp/ocp_problem.h"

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

// Trapezoidal defect of interval k as sqrt(mu) (c + lambda / mu), with the
// constant Jacobian blocks precomputed in scaled variables. Parameter blocks:
// the node vectors z_k = [x~_k, v~_k] and z_{k+1} (n + 2 each).
class DefectCost : public ceres::CostFunction {
 public:
  DefectCost(const OcpProblem& p, int k, AlState* al)
      : k_(k), n_(p.num_states()), nz_(p.vars_per_node()), al_(al) {
    set_num_residuals(n_);
    mutable_parameter_block_sizes()->assign({nz_, nz_});
    p.DefectBlocks(k, &M0_, &M1_, &c0_);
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
  int k_, n_, nz_;
  AlState* al_;
  RowMajorMatrix M0_, M1_;
  Eigen::VectorXd c0_;
};

// Objective terms and PHR hinges of node k (one parameter block, the node
// vector z_k = [x~_k, v~_k]).
//   residuals 0, 1: the torque penalty and the power term together,
//     a tau^2 - k eta tau omega = a (tau - kappa omega)^2 - b omega^2 with
//     kappa = k eta / (2 a), b = (k eta)^2 / (4 a):
//     r1 = sqrt(2 w a) (tau - kappa omega)   (linear: exact curvature)
//     r0 = sqrt(2 w (C - b omega^2))         (the small concave rest, shifted)
//     With a = 0: r0 = sqrt(2 w (C - k eta tau omega)), r1 = 0.
//   residuals 2, 3: sqrt(2 w a) * (beta, theta)
//   then hinges g <= 0 as sqrt(mu) max(0, g + lambda/mu):
//   omega >= 0, omega <= max, theta <= max, tau >= 0, tau <= max,
//   beta >= 0, beta <= max, outputs <= max  (state/output hinges off at k=0)
class NodeCost : public ceres::CostFunction {
 public:
  NodeCost(const OcpProblem& p, int k, AlState* al, double shift)
      : p_(p), k_(k), n_(p.num_states()), nb_(p.num_outputs_bounded()), al_(al),
        shift_(shift) {
    set_num_residuals(4 + 7 + nb_);
    mutable_parameter_block_sizes()->assign({n_ + 2});
    w_ = p.Weight(k) / p.h();
    lo_.resize(n_ + 2);
    hi_.resize(n_ + 2);
    p.VariableBounds(k, lo_.data(), hi_.data());
    for (int j = 0; j < nb_; ++j) {
      Eigen::RowVectorXd row;
      double g0;
      p.ScaledOutputBound(j, k, &row, &g0);
      cy_.push_back(row.head(n_));
      dy_.push_back(row.tail(2));
      gy_.push_back(g0);
    }
  }

  bool Evaluate(double const* const* x, double* r, double** J) const override {
    const OcpOptions& o = p_.options();
    const auto& sx = p_.state_scale();
    const auto& su = p_.control_scale();
    const int iw = p_.omega_index(), it = p_.theta_index();
    const double* xs = x[0];
    const double* us = x[0] + n_;
    const double tau = p_.uo(k_)(0) + su(0) * us[0];
    const double beta = p_.uo(k_)(1) + su(1) * us[1];
    const double om = p_.xo(k_)(iw) + sx(iw) * xs[iw];
    const double th = p_.xo(k_)(it) + sx(it) * xs[it];
    const double ke = o.power_weight * o.gen_efficiency;
    const int nz = n_ + 2;
    if (J && J[0]) std::fill(J[0], J[0] + num_residuals() * nz, 0.0);
    auto jx = [&](int row, int col, double v) {
      if (J && J[0]) J[0][row * nz + col] = v;
    };
    auto ju = [&](int row, int col, double v) {
      if (J && J[0]) J[0][row * nz + n_ + col] = v;
    };
    const double qt = std::sqrt(2 * w_ * o.torque_penalty);
    const double qb = std::sqrt(2 * w_ * o.pitch_penalty);
    const double qh = std::sqrt(2 * w_ * o.platform_pitch_penalty);
    if (o.torque_penalty > 0) {
      // a tau^2 - ke tau om = a (tau - kappa om)^2 - beta om^2: a linear
      // residual with exact curvature plus a small concave remainder, shifted.
      const double kappa = ke / (2 * o.torque_penalty);
      const double bq = ke * ke / (4 * o.torque_penalty);
      const double arg = std::max(shift_ - bq * om * om, 1e-12 * shift_);
      r[0] = std::sqrt(2 * w_ * arg);
      jx(0, iw, -2 * w_ * bq * om / r[0] * sx(iw));
      r[1] = qt * (tau - kappa * om);
      ju(1, 0, qt * su(0));
      jx(1, iw, -qt * kappa * sx(iw));
    } else {
      // Power alone, shifted so the argument stays positive.
      const double arg = std::max(shift_ - ke * tau * om, 1e-12 * shift_);
      r[0] = std::sqrt(2 * w_ * arg);
      const double dr = -w_ * ke / r[0];  // d r0 / d(tau omega)
      jx(0, iw, dr * tau * sx(iw));
      ju(0, 0, dr * om * su(0));
      r[1] = 0;
    }
    r[2] = qb * beta;
    ju(2, 1, qb * su(1));
    r[3] = qh * th;
    jx(3, it, qh * sx(it));
    // Hinges.
    const double mu = al_->mu_hinge, s = std::sqrt(mu);
    const double* lam = al_->lambda_hinge.data() + k_ * al_->hinges_per_node;
    int row = 4, h = 0;
    auto hinge = [&](double g, auto grad) {
      const double a = g + lam[h] / mu;
      if (a > 0) {
        r[row] = s * a;
        grad(row, s);
      } else {
        r[row] = 0;
      }
      ++row, ++h;
    };
    const bool states = p_.StateBoundsAt(k_);
    const int n = n_;
    hinge(states ? lo_[iw] - xs[iw] : -1e30, [&](int rw, double c) { jx(rw, iw, -c); });
    hinge(states ? xs[iw] - hi_[iw] : -1e30, [&](int rw, double c) { jx(rw, iw, c); });
    hinge(states ? xs[it] - hi_[it] : -1e30, [&](int rw, double c) { jx(rw, it, c); });
    hinge(lo_[n] - us[0], [&](int rw, double c) { ju(rw, 0, -c); });
    hinge(us[0] - hi_[n], [&](int rw, double c) { ju(rw, 0, c); });
    hinge(lo_[n + 1] - us[1], [&](int rw, double c) { ju(rw, 1, -c); });
    hinge(us[1] - hi_[n + 1], [&](int rw, double c) { ju(rw, 1, c); });
    for (int j = 0; j < nb_; ++j) {
      double g = states ? gy_[j] : -1e30;
      if (states) {
        for (int i = 0; i < n; ++i) g += cy_[j](i) * xs[i];
        g += dy_[j](0) * us[0] + dy_[j](1) * us[1];
      }
      hinge(g, [&](int rw, double c) {
        for (int i = 0; i < n; ++i) jx(rw, i, c * cy_[j](i));
        ju(rw, 0, c * dy_[j](0));
        ju(rw, 1, c * dy_[j](1));
      });
    }
    return true;
  }

  // The raw hinge values g (<= 0 when satisfied), for multiplier updates.
  void Hinges(const double* zk, double* g) const {
    const double* xs = zk;
    const double* us = zk + n_;
    const int iw = p_.omega_index(), it = p_.theta_index(), n = n_;
    const bool states = p_.StateBoundsAt(k_);
    g[0] = states ? lo_[iw] - xs[iw] : -1e30;
    g[1] = states ? xs[iw] - hi_[iw] : -1e30;
    g[2] = states ? xs[it] - hi_[it] : -1e30;
    g[3] = lo_[n] - us[0];
    g[4] = us[0] - hi_[n];
    g[5] = lo_[n + 1] - us[1];
    g[6] = us[1] - hi_[n + 1];
    for (int j = 0; j < nb_; ++j) {
      double v = states ? gy_[j] : -1e30;
      if (states) {
        for (int i = 0; i < n; ++i) v += cy_[j](i) * xs[i];
        v += dy_[j](0) * us[0] + dy_[j](1) * us[1];
      }
      g[7 + j] = v;
    }
  }

 private:
  const OcpProblem& p_;
  int k_, n_, nb_;
  AlState* al_;
  double shift_, w_;
  std::vector<double> lo_, hi_;
  std::vector<Eigen::RowVectorXd> cy_;
  std::vector<Eigen::RowVector2d> dy_;
  std::vector<double> gy_;
};


}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_CERES_COSTS_H_
