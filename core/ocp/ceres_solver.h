// The fast backend: Problem (OC) as bounded nonlinear least squares in Ceres,
// constraints by an augmented Lagrangian (docs/ocp.md).
#ifndef FOWTCCD_CORE_OCP_CERES_SOLVER_H_
#define FOWTCCD_CORE_OCP_CERES_SOLVER_H_

#include <ostream>
#include <string>
#include <vector>

#include "core/ocp/ocp_solution.h"

namespace fowtccd {

// What a user of the Ceres backend chooses: when a point counts as a
// solution, how long to try, and which of the two methods run. The
// algorithm's internal constants (penalty schedule, inner tolerances, polish
// schedule, the active-set sweep's constants) are fixed in ceres_solver.cc
// and kkt_newton.cc.
struct CeresOcpOptions {
  // A point is a solution when its largest scaled defect is at most
  // defect_tolerance, its largest scaled bound violation at most
  // violation_tolerance, and it is stationary to optimality_tolerance: the
  // augmented Lagrangian's last inner solve converged to a gradient max-norm
  // at or below it, or the KKT residual |F|_inf (internal/kkt_costs.h) of
  // Newton's end point is at or below it.
  double defect_tolerance = 5e-9;
  double violation_tolerance = 1e-7;
  double optimality_tolerance = 1e-7;
  // Augmented-Lagrangian updates (outer) and Levenberg-Marquardt iterations
  // per inner solve; a solve that reaches the outer limit is `failed`.
  int max_outer_iterations = 100;
  int max_inner_iterations = 200;
  // Newton's method on the KKT conditions (the primal-dual active-set
  // sweep, docs/ocp.md) finishes cold solves from augmented-Lagrangian
  // iterates (newton_polish) and starts warm ones from a previous result
  // (warm_newton). Off: the augmented Lagrangian alone, whose solutions meet
  // the same tolerances but are not exact KKT points.
  bool newton_polish = true;
  bool warm_newton = true;
  // Progress of every outer iteration and Newton attempt, or null for none.
  std::ostream* trace = nullptr;

  // False, with *error naming the offending field and what it must be, when
  // a tolerance is not positive and finite or a limit is below 1.
  bool IsValid(std::string* error) const;
};

// warm: a scaled start z (e.g. a previous solution), or null for z = 0.
// Throws std::invalid_argument when !options.IsValid().
[[nodiscard]] OcpResult SolveWithCeres(const OcpProblem& problem,
                                       const CeresOcpOptions& options = {},
                                       const std::vector<double>* warm = nullptr);

// Warm start from a previous Ceres result on a problem of the same shape
// (mesh, states, constraints): its z and multipliers. Newton's method on the
// KKT conditions first (options.warm_newton), then, if that does not
// converge, the augmented Lagrangian from the same start. A result of another
// shape falls back to a cold start.
[[nodiscard]] OcpResult SolveWithCeres(const OcpProblem& problem,
                                       const CeresOcpOptions& options,
                                       const OcpResult& previous);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OCP_CERES_SOLVER_H_
