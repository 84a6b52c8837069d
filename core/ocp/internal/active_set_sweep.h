// The active-set decisions of a primal-dual active-set (PDAS) sweep
// (internal; used by the KKT residuals of internal/kkt_costs.h and the sweep
// of kkt_newton.cc).
//
// Each bound-handling KKT residual (StationarityCost, ComplementarityCost)
// decides at every iterate which of its projections are active, and with
// that decision F is linear up to the next iterate: the Newton step
// J dx = -F is one PDAS step (semismooth Newton without a line search). The
// sweep counts, per iterate, the decisions that changed from the previous
// iterate's, and records 1/2 |F|^2 and |F|_inf there for the stopping tests.
#ifndef FOWTCCD_CORE_OCP_INTERNAL_ACTIVE_SET_SWEEP_H_
#define FOWTCCD_CORE_OCP_INTERNAL_ACTIVE_SET_SWEEP_H_

#include <algorithm>
#include <cmath>

namespace fowtccd::internal {

class ActiveSetSweep {
 public:
  // Before the residuals are evaluated at a new iterate.
  void BeginIterate() {
    changes_ = 0;
    cost_ = 0;
    max_abs_ = 0;
  }

  // At the current iterate: decisions changed, 1/2 |F|^2, |F|_inf.
  int changes() const { return changes_; }
  double cost() const { return cost_; }
  double max_abs() const { return max_abs_; }

  // Called by the residuals. Decide: records the decision `now` made at the
  // iterate in `stored` (counted when it differs) and returns it. Add: the
  // residual's m values r.
  signed char Decide(signed char now, signed char* stored) {
    if (now != *stored) {
      changes_ += 1;
      *stored = now;
    }
    return *stored;
  }
  void Add(const double* r, int m) {
    for (int i = 0; i < m; ++i) {
      cost_ += 0.5 * r[i] * r[i];
      max_abs_ = std::max(max_abs_, std::abs(r[i]));
    }
  }

 private:
  int changes_ = 0;
  double cost_ = 0;
  double max_abs_ = 0;
};

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_ACTIVE_SET_SWEEP_H_
