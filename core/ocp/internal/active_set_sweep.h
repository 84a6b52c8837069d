// Frozen active-set decisions between Ceres Jacobian evaluations, and the
// bookkeeping residual that makes Ceres take every step (internal; used by
// the KKT residuals of internal/kkt_costs.h).
#ifndef FOWTCCD_CORE_OCP_INTERNAL_ACTIVE_SET_SWEEP_H_
#define FOWTCCD_CORE_OCP_INTERNAL_ACTIVE_SET_SWEEP_H_

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>

namespace fowtccd::internal {

// Primal-dual active-set (PDAS) mode. With an ActiveSetSweep the bound-
// handling KKT residuals (StationarityCost, ComplementarityCost) decide
// their projections (which bounds are active) only when Ceres evaluates
// Jacobians, i.e. at the start and at each
// accepted point, and keep those decisions for the evaluation of the next
// candidate. Within one Levenberg-Marquardt iteration F is then linear and
// its Gauss-Newton model exact: each iteration is one step of the primal-dual
// active-set method (semismooth Newton without a line search), which, unlike
// the monotone semismooth Newton, does not stall on the near-degenerate
// bounds of the rated region (docs/ocp.md). Ceres compares a candidate's cost
// with the previous candidate's, both under their own frozen decisions; so
// that it takes every step, AcceptanceCost adds a constant-Jacobian
// bookkeeping term that falls by a fixed ratio at each accepted point. The
// sweep records the true 1/2 |F|^2 at the last accepted point (without that
// term), for the caller's stopping test.
struct ActiveSetSweep : public ceres::EvaluationCallback {
  bool jacobians = false;  // this evaluation is at an accepted point
  int evaluations = 0;     // Jacobian evaluations so far
  int changes = 0;         // decisions changed at the last accepted point
  double cost = 0;         // 1/2 |F|^2 there
  double max_abs = 0;      // |F|_inf there
  void PrepareForEvaluation(bool evaluate_jacobians, bool /*new_point*/) override {
    jacobians = evaluate_jacobians;
    if (jacobians) ++evaluations, changes = 0, cost = 0, max_abs = 0;
  }
  void Add(const double* r, int m) {
    if (!jacobians) return;
    for (int i = 0; i < m; ++i) {
      cost += 0.5 * r[i] * r[i];
      max_abs = std::max(max_abs, std::abs(r[i]));
    }
  }
  void Changed(int n) {
    if (jacobians) changes += n;
  }
};

// The bookkeeping residual of PDAS mode: sqrt(2 a rate^e) with e the number
// of the current (or, for a candidate, the next) accepted point; its
// Jacobian is zero. Parameter block: any (its size given).
class AcceptanceCost : public ceres::CostFunction {
 public:
  AcceptanceCost(const ActiveSetSweep& sweep, int block_size, double a, double rate)
      : sweep_(sweep), a_(a), rate_(rate) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->assign({block_size});
  }
  bool Evaluate(double const* const*, double* r, double** J) const override {
    const int e = sweep_.evaluations + (sweep_.jacobians ? 0 : 1);
    r[0] = std::sqrt(2 * a_ * std::pow(rate_, e));
    if (J && J[0]) std::fill(J[0], J[0] + parameter_block_sizes()[0], 0.0);
    return true;
  }

 private:
  const ActiveSetSweep& sweep_;
  double a_, rate_;
};

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_ACTIVE_SET_SWEEP_H_
