// Residual blocks of the Ceres backend (internal; exposed for tests).
#ifndef FOWTCCD_CORE_OCP_INTERNAL_CERES_COSTS_H_
#define FOWTCCD_CORE_OCP_INTERNAL_CERES_COSTS_H_

#include <ceres/ceres.h>

#include <cmath>
#include <stdexcept>
#include <vector>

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
//   beta >= 0, beta <= max, outputs <= max  (state/output hinges off where
//   StateBoundsAt(k) is false)
class NodeCost : public ceres::CostFunction {
 public:
  static constexpr int kSimpleHinges = 7;
  NodeCost(const OcpProblem& p, const ScaledTranscription& t, int k, AlState* al, double shift)
      : p_(p), t_(t), k_(k), n_(t.n), nb_(t.nb), al_(al), shift_(shift),
        w_(p.Weight(k) / p.h()) {
    if (nb_ > kMaxOutputs) throw std::invalid_argument("NodeCost: too many bounded outputs");
    set_num_residuals(4 + kSimpleHinges + nb_);
    mutable_parameter_block_sizes()->assign({t.nz});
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
    const int nz = t_.nz;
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
    // Hinges: sqrt(mu) max(0, g + lambda/mu), each g linear in z_k with the
    // gradient dg/dz below (a signed unit vector for the simple bounds).
    const double mu = al_->mu_hinge, s = std::sqrt(mu);
    const double* lam = al_->lambda_hinge.data() + k_ * al_->hinges_per_node;
    double g[kSimpleHinges + kMaxOutputs];
    Hinges(x[0], g);
    const int var[kSimpleHinges] = {iw, iw, it, n_, n_, n_ + 1, n_ + 1};
    const double sign[kSimpleHinges] = {-1, 1, 1, -1, 1, -1, 1};
    for (int h = 0; h < kSimpleHinges + nb_; ++h) {
      const int row = 4 + h;
      const double a = g[h] + lam[h] / mu;
      r[row] = a > 0 ? s * a : 0;
      if (a <= 0 || !J || !J[0]) continue;
      if (h < kSimpleHinges) {
        J[0][row * nz + var[h]] = s * sign[h];
      } else {
        for (int i = 0; i < nz; ++i) J[0][row * nz + i] = s * t_.G[k_](h - kSimpleHinges, i);
      }
    }
    return true;
  }

  // The raw hinge values g (<= 0 when satisfied; -1e30 where a bound does
  // not apply), in residual order.
  void Hinges(const double* zk, double* g) const {
    const int iw = p_.omega_index(), it = p_.theta_index(), n = n_;
    const auto& lo = t_.lo[k_];
    const auto& hi = t_.hi[k_];
    const bool states = p_.StateBoundsAt(k_);
    g[0] = states ? lo(iw) - zk[iw] : -1e30;
    g[1] = states ? zk[iw] - hi(iw) : -1e30;
    g[2] = states ? zk[it] - hi(it) : -1e30;
    g[3] = lo(n) - zk[n];
    g[4] = zk[n] - hi(n);
    g[5] = lo(n + 1) - zk[n + 1];
    g[6] = zk[n + 1] - hi(n + 1);
    for (int j = 0; j < nb_; ++j) {
      g[kSimpleHinges + j] = states ? t_.OutputBound(k_, j, zk) : -1e30;
    }
  }

  static constexpr int kMaxOutputs = 16;

 private:
  const OcpProblem& p_;
  const ScaledTranscription& t_;
  int k_, n_, nb_;
  AlState* al_;
  double shift_, w_;
};

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_CERES_COSTS_H_
