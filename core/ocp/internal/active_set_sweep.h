// Frozen active-set decisions between Ceres Jacobian evaluations, and the
// bookkeeping residual that makes Ceres take every step (internal; used by
// the KKT residuals of internal/kkt_costs.h).
//
// Primal-dual active-set (PDAS) mode. With an ActiveSetSweep the bound-
// handling KKT residuals (StationarityCost, ComplementarityCost) decide
// their projections (which bounds are active) only when Ceres evaluates
// Jacobians, i.e. at the start and at each accepted point, and keep those
// decisions for the evaluation of the next candidate. Within one
// Levenberg-Marquardt iteration F is then linear and its Gauss-Newton model
// exact: each iteration is one step of the primal-dual active-set method
// (semismooth Newton without a line search), which, unlike the monotone
// semismooth Newton, does not stall on the near-degenerate bounds of the
// rated region (docs/ocp.md). Ceres compares a candidate's cost with the
// previous candidate's, both under their own frozen decisions; so that it
// takes every step, AcceptanceCost adds a constant-Jacobian bookkeeping term
// that falls by a fixed ratio at each accepted point. The sweep records the
// true 1/2 |F|^2 and |F|_inf at the last accepted point (without that term),
// for the caller's stopping test.
//
// What this relies on in Ceres 2.1's trust-region minimizer (checked in its
// source, and by the test
// KktCosts.CeresEvaluatesJacobiansOnlyAtAcceptedPoints): Jacobians are
// evaluated at the start and at each accepted point only, candidates without
// Jacobians; the user's parameters after the solve are the point of least cost,
// which the falling bookkeeping term makes the last accepted one. Hence the
// preconditions of a PDAS solve: Levenberg-Marquardt or dogleg without
// parameter bounds (a bounded problem's line search evaluates gradients
// elsewhere), no inner iterations, no gradient checking, one thread (the
// sweep's counters and the residuals' decisions are shared state), no
// Problem::Evaluate with Jacobians during the solve, and |F|^2 well below the
// bookkeeping term (AcceptanceHeadroom).
//
// The default sweep (kkt_newton.cc, BandedNewton) runs without Ceres: it
// calls PrepareForEvaluation(true, true) itself before evaluating each
// iterate with Jacobians, and needs neither candidates nor the bookkeeping
// term.
#ifndef FOWTCCD_CORE_OCP_INTERNAL_ACTIVE_SET_SWEEP_H_
#define FOWTCCD_CORE_OCP_INTERNAL_ACTIVE_SET_SWEEP_H_

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>

namespace fowtccd::internal {

// The bookkeeping term at accepted point e is kAcceptanceScale *
// kAcceptanceRate^e: far above any |F|^2/2 of a converging sweep, falling
// 30 % a step.
constexpr double kAcceptanceScale = 1e12;
constexpr double kAcceptanceRate = 0.7;

// The largest 1/2 |F|^2 at accepted point e for which the next step is
// still certain to be taken and the solve to return its last point: Ceres
// accepts a step when the cost falls by 1e-3 of the predicted decrease
// (which is at most 1/2 |F|^2), and the term falls by 0.3 of its value.
inline double AcceptanceHeadroom(int e) {
  return 0.1 * kAcceptanceScale * std::pow(kAcceptanceRate, e + 1);
}

class ActiveSetSweep : public ceres::EvaluationCallback {
 public:
  void PrepareForEvaluation(bool evaluate_jacobians,
                            bool /*new_evaluation_point*/) override {
    at_accepted_point_ = evaluate_jacobians;
    if (at_accepted_point_) {
      ++accepted_points_;
      changes_ = 0;
      cost_ = 0;
      max_abs_ = 0;
    }
  }

  // True while Ceres evaluates at the start or at an accepted point (with
  // Jacobians): the residuals then re-decide their active sets.
  bool at_accepted_point() const { return at_accepted_point_; }
  // The number of such evaluations so far (1 at the start).
  int accepted_points() const { return accepted_points_; }
  // At the last accepted point: decisions changed, 1/2 |F|^2, |F|_inf.
  int changes() const { return changes_; }
  double cost() const { return cost_; }
  double max_abs() const { return max_abs_; }

  // Called by the residuals. Decide: the decision to use, given the one
  // `now` made at the evaluation point and the one `stored` with the
  // residual: at an accepted point `now` (stored, and counted if it
  // changed), at a candidate the stored one. Add: their m residuals r.
  signed char Decide(signed char now, signed char* stored) {
    if (at_accepted_point_ && now != *stored) {
      changes_ += 1;
      *stored = now;
    }
    return *stored;
  }
  void Add(const double* r, int m) {
    if (!at_accepted_point_) return;
    for (int i = 0; i < m; ++i) {
      cost_ += 0.5 * r[i] * r[i];
      max_abs_ = std::max(max_abs_, std::abs(r[i]));
    }
  }

 private:
  bool at_accepted_point_ = false;
  int accepted_points_ = 0;
  int changes_ = 0;
  double cost_ = 0;
  double max_abs_ = 0;
};

// The bookkeeping residual of PDAS mode: sqrt(2 kAcceptanceScale
// kAcceptanceRate^e), e the number of the current accepted point, or for a
// candidate the next one; its Jacobian is zero. Parameter block: any (of the
// given size).
class AcceptanceCost : public ceres::CostFunction {
 public:
  AcceptanceCost(const ActiveSetSweep& sweep, int block_size) : sweep_(sweep) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->assign({block_size});
  }
  bool Evaluate(double const* const*, double* r, double** J) const override {
    const int e =
        sweep_.accepted_points() + (sweep_.at_accepted_point() ? 0 : 1);
    r[0] = std::sqrt(2 * kAcceptanceScale * std::pow(kAcceptanceRate, e));
    if (J && J[0]) std::fill(J[0], J[0] + parameter_block_sizes()[0], 0.0);
    return true;
  }

 private:
  const ActiveSetSweep& sweep_;
};

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_ACTIVE_SET_SWEEP_H_
