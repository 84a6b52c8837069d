// Residual blocks of the Ceres KKT backend (internal; exposed for tests).
//
// Problem (OC) after transcription is a quadratic objective (with the
// bilinear power term) under linear defects, simple bounds and linear output
// bounds. Its first-order (KKT) conditions, with the bounds written through
// the projection (natural-residual) and min complementarity functions, are a
// square, piecewise-linear system F(z, lambda, nu) = 0, solved by the
// primal-dual active-set sweep of kkt_newton.cc (Newton steps J dx = -F with
// the active sets decided at each iterate); its exact solution is a KKT
// point of (OC). Unknowns: node vectors z_k (scaled, as everywhere), defect
// multipliers lambda_k (one per defect row), output-bound multipliers nu_k.
//
// Lagrangian: L = f(z) + sum_k lambda_k' c_k(z) + sum_k nu_k' g_k(z), with
// f = J / h = sum_k f_k (internal/node_objective.h, through the Hessian H_k
// and gradient l_k of internal/scaled_transcription.h), c_k the scaled
// defects and g_k <= 0 the scaled output bounds.
#ifndef FOWTCCD_CORE_OCP_INTERNAL_KKT_COSTS_H_
#define FOWTCCD_CORE_OCP_INTERNAL_KKT_COSTS_H_

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/ocp/internal/active_set_sweep.h"
#include "core/ocp/internal/scaled_transcription.h"

namespace fowtccd::internal {

// Both bound-handling residuals below take an optional ActiveSetSweep
// (internal/active_set_sweep.h), which counts their changed decisions and
// records |F| at each iterate of a sweep.
//
// Stationarity of node k, projected on the simple bounds:
//   s = H_k z_k + l_k + M1[k-1]' lambda_{k-1} + M0[k]' lambda_k + G_k' nu_k
//   r_i = z_i - clamp(z_i - c s_i, lo_i, hi_i)     (r_i = c s_i when free)
// Rows of node 0's fixed states are zero. Parameter blocks, in order: z_k,
// then lambda_{k-1} (k > 0), lambda_k (k < N-1), nu_k (nb > 0).
class StationarityCost : public ceres::CostFunction {
 public:
  static constexpr int kMaxNodeVars = 64;
  // sweep: the sweep that records this residual's decisions, or null.
  // with_nu false: node k's output-bound multipliers are held at zero and
  // are not a parameter block.
  StationarityCost(const ScaledTranscription& d, int k, double c,
                   ActiveSetSweep* sweep = nullptr, bool with_nu = true)
      : d_(d), k_(k), c_(c), has_nu_(d.nb > 0 && with_nu), sweep_(sweep),
        mask_(sweep ? d.nz : 0, 0) {
    if (d.nz > kMaxNodeVars) throw std::invalid_argument("StationarityCost: too many node variables");
    set_num_residuals(d.nz);
    auto* sizes = mutable_parameter_block_sizes();
    sizes->push_back(d.nz);
    if (k > 0) sizes->push_back(d.n);
    if (k + 1 < d.N) sizes->push_back(d.n);
    if (has_nu_) sizes->push_back(d.nb);
  }

  // s, the gradient of the Lagrangian without the simple-bound terms. At a
  // solution, -s_i is the multiplier of an active upper bound of z_i, s_i
  // that of an active lower bound.
  void Gradient(double const* const* x, double* s) const {
    const int nz = d_.nz, n = d_.n, nb = d_.nb, k = k_;
    const double* z = x[0];
    int b = 1;
    const double* lp = k > 0 ? x[b++] : nullptr;
    const double* ln = k + 1 < d_.N ? x[b++] : nullptr;
    const double* nu = has_nu_ ? x[b++] : nullptr;
    for (int i = 0; i < nz; ++i) {
      double v = d_.l[k](i);
      for (int j = 0; j < nz; ++j) v += d_.H[k](i, j) * z[j];
      if (lp) for (int j = 0; j < n; ++j) v += d_.M1[k - 1](j, i) * lp[j];
      if (ln) for (int j = 0; j < n; ++j) v += d_.M0[k](j, i) * ln[j];
      if (nu) for (int j = 0; j < nb; ++j) v += d_.G[k](j, i) * nu[j];
      s[i] = v;
    }
  }

  bool Evaluate(double const* const* x, double* r, double** J) const override {
    const int nz = d_.nz, n = d_.n, nb = d_.nb, k = k_;
    const double* z = x[0];
    const bool lp = k > 0, ln = k + 1 < d_.N, nu = has_nu_;
    const int b = 1 + lp + ln + nu;
    double s[kMaxNodeVars];
    Gradient(x, s);
    if (J) {
      for (int q = 0; q < b; ++q) {
        if (J[q]) std::fill(J[q], J[q] + nz * parameter_block_sizes()[q], 0.0);
      }
    }
    for (int i = 0; i < nz; ++i) {
      if (k == 0 && i < n) {  // fixed initial state
        r[i] = 0;
        continue;
      }
      const double lo = d_.lo[k](i), hi = d_.hi[k](i);
      const signed char now = Side(z[i] - c_ * s[i], lo, hi);
      const int side = sweep_ ? sweep_->Decide(now, &mask_[i]) : now;
      if (side != 0) {
        const double bound = side < 0 ? lo : hi;
        r[i] = z[i] - bound;
        if (J && J[0]) J[0][i * nz + i] = 1;
        continue;
      }
      r[i] = c_ * s[i];
      if (!J) continue;
      int q = 0;
      if (J[q]) for (int j = 0; j < nz; ++j) J[q][i * nz + j] = c_ * d_.H[k](i, j);
      ++q;
      if (lp) {
        if (J[q]) for (int j = 0; j < n; ++j) J[q][i * n + j] = c_ * d_.M1[k - 1](j, i);
        ++q;
      }
      if (ln) {
        if (J[q]) for (int j = 0; j < n; ++j) J[q][i * n + j] = c_ * d_.M0[k](j, i);
        ++q;
      }
      if (nu) {
        if (J[q]) for (int j = 0; j < nb; ++j) J[q][i * nb + j] = c_ * d_.G[k](j, i);
      }
    }
    if (sweep_) sweep_->Add(r, nz);
    return true;
  }

 private:
  static signed char Side(double t, double lo, double hi) {
    return t < lo ? -1 : t > hi ? 1 : 0;
  }
  const ScaledTranscription& d_;
  int k_;
  double c_;
  bool has_nu_;
  ActiveSetSweep* sweep_;
  mutable std::vector<signed char> mask_;
};

// Defect k, weighted: r = wd (M0 z_k + M1 z_{k+1} + c0). Blocks z_k, z_{k+1}.
class KktDefectCost : public ceres::CostFunction {
 public:
  KktDefectCost(const ScaledTranscription& d, int k, double wd,
                ActiveSetSweep* sweep = nullptr)
      : d_(d), k_(k), wd_(wd), sweep_(sweep) {
    set_num_residuals(d.n);
    mutable_parameter_block_sizes()->assign({d.nz, d.nz});
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    const int n = d_.n, nz = d_.nz;
    const RowMajorMatrix& A = d_.M0[k_];
    const RowMajorMatrix& B = d_.M1[k_];
    for (int i = 0; i < n; ++i) {
      double v = d_.c0[k_](i);
      for (int j = 0; j < nz; ++j) v += A(i, j) * x[0][j] + B(i, j) * x[1][j];
      r[i] = wd_ * v;
    }
    if (J) {
      if (J[0]) for (int i = 0; i < n * nz; ++i) J[0][i] = wd_ * A.data()[i];
      if (J[1]) for (int i = 0; i < n * nz; ++i) J[1][i] = wd_ * B.data()[i];
    }
    if (sweep_) sweep_->Add(r, n);
    return true;
  }

 private:
  const ScaledTranscription& d_;
  int k_;
  double wd_;
  ActiveSetSweep* sweep_;
};

// Complementarity of the output bounds at node k: r_j = min(nu_j, -c g_j)
// where the bounds apply, r_j = nu_j elsewhere. Blocks nu_k, z_k.
class ComplementarityCost : public ceres::CostFunction {
 public:
  ComplementarityCost(const ScaledTranscription& d, int k, bool active,
                      double c, ActiveSetSweep* sweep = nullptr)
      : d_(d),
        k_(k),
        active_(active),
        c_(c),
        sweep_(sweep),
        mask_(sweep ? d.nb : 0, 0) {
    set_num_residuals(d.nb);
    mutable_parameter_block_sizes()->assign({d.nb, d.nz});
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    const int nb = d_.nb, nz = d_.nz;
    if (J) {
      if (J[0]) std::fill(J[0], J[0] + nb * nb, 0.0);
      if (J[1]) std::fill(J[1], J[1] + nb * nz, 0.0);
    }
    for (int j = 0; j < nb; ++j) {
      const double g = d_.OutputBound(k_, j, x[1]);
      const signed char now = (!active_ || x[0][j] <= -c_ * g) ? 0 : 1;
      if ((sweep_ ? sweep_->Decide(now, &mask_[j]) : now) == 0) {
        r[j] = x[0][j];
        if (J && J[0]) J[0][j * nb + j] = 1;
      } else {
        r[j] = -c_ * g;
        if (J && J[1]) for (int i = 0; i < nz; ++i) J[1][j * nz + i] = -c_ * d_.G[k_](j, i);
      }
    }
    if (sweep_) sweep_->Add(r, nb);
    return true;
  }

 private:
  const ScaledTranscription& d_;
  int k_;
  bool active_;
  double c_;
  ActiveSetSweep* sweep_;
  mutable std::vector<signed char> mask_;
};

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_KKT_COSTS_H_
