// The fast backend: Problem (OC) as bounded nonlinear least squares in Ceres,
// constraints by an augmented Lagrangian (docs/ocp.md).
#ifndef FOWTCCD_CORE_OCP_CERES_SOLVER_H_
#define FOWTCCD_CORE_OCP_CERES_SOLVER_H_

#include <ostream>
#include <vector>

#include "core/ocp/ocp_solution.h"

namespace fowtccd {

struct CeresOcpOptions {
  double defect_tolerance = 5e-9;     // scaled
  double violation_tolerance = 1e-7;  // scaled
  int max_outer_iterations = 100;
  int max_inner_iterations = 200;
  double initial_defect_penalty = 300;
  double initial_hinge_penalty = 100;
  // The penalties rise tenfold after an outer iteration whose (converged)
  // inner solve left more than this fraction of the previous violation.
  double penalty_raise_ratio = 0.25;
  // The penalties' cap. A violation above 1e3 violation_tolerance that
  // persists at the cap (no 4x fall over two outer iterations) is reported
  // `infeasible`. 1e5: at it the feasible cases of the bench (11 winds, 3-7
  // deg) are below 2e-7, and cases 10 and 11 are decided 1.5-2.5 s sooner
  // than at 1e6, with the same verdicts (docs/performance.md).
  double max_penalty = 1e5;
  // Also `infeasible`: a violation above 1e3 violation_tolerance that fell
  // by less than persist_factor over each of the last persistent_raises
  // tenfold penalty raises (0: only the cap rule above).
  int persistent_raises = 2;
  double persist_factor = 0.5;
  // Mesh continuation: solve on every coarse_factor-th node first (1: off),
  // when that leaves at least min_coarse_intervals intervals. Off by
  // default: measured on the 11 cases it made the full-mesh augmented-
  // Lagrangian phase slower, not faster (docs/performance.md).
  int coarse_factor = 1;
  // Penalty for both constraint kinds when warm-starting from a previous
  // result's multipliers (the augmented-Lagrangian warm start).
  double warm_penalty = 1e3;
  // Warm starts from a previous result first try Newton's method on the KKT
  // conditions (internal/kkt_costs.h); if it does not converge, the
  // augmented-Lagrangian warm start takes over from the same previous result.
  // Newton converges when |F| <= newton_tolerance, or, in active-set mode
  // after a step, when |F|_inf <= optimality_tolerance (and the defects and
  // violations meet their tolerances); it runs at most newton_max_iterations
  // (in active-set mode at most newton_max_active_set_steps steps).
  bool warm_newton = true;
  int newton_max_iterations = 40;
  // 30: with the banded steps (~6 ms each) a sweep whose |F| stagnates while
  // its active set still moves may go on; measured on the bench at the
  // nominal and three other plants (6 deg), the rated cases that took
  // 80-170 iterations at other plants take 31-50 (docs/performance.md).
  int newton_max_active_set_steps = 30;
  // Banded active-set sweeps: the first two steps, where they change more
  // than 50 decisions, solve (J - delta E) dx = -F, E the identity on the
  // defect rows' multiplier diagonal (a primal-dual regularization: near-
  // singular systems of a wrong first active set no longer throw the sweep
  // 1e4-1e12 away in |F|^2); all later steps are exact. 2e-4: over the rated
  // cases (4-9) at 18 plants (6 deg) 5,950 instead of 7,415 iterations, 42 s
  // instead of 53 s; 4 deg nominal 407 instead of 648 (docs/performance.md).
  // 0: plain PDAS, the same steps as the Ceres sweep.
  double newton_regularization = 2e-4;
  double newton_tolerance = 1e-10;
  // The monotone mode gives up when |F|^2 has not fallen by 1e4 after this
  // many iterations; an active-set sweep when |F|^2 has grown by 1e4 beyond
  // 1e2 (it diverges).
  int newton_patience = 5;
  // Newton as the primal-dual active-set method (every step taken, the
  // active set re-decided at each iterate; internal/active_set_sweep.h)
  // instead of the monotone semismooth Newton (steps that raise |F|
  // rejected by the trust region).
  bool newton_active_set = true;
  // Active-set mode: the Newton steps by banded LU of the KKT matrix in node
  // order (LAPACK dgbtrf) instead of a Ceres solve of 1/2 |F|^2 (sparse
  // Cholesky of J'J, twice J's bandwidth): the same steps, ~3x cheaper each.
  bool newton_banded_lu = true;
  // The constant c of the projections z - clamp(z - c s) and min(nu, -c g)
  // (scaled units): it changes the path of the active-set sweep (the
  // decisions), not its solution. 0.1 trusts an iterate's position relative
  // to its bounds more than its multiplier estimates; on the bench it lets
  // the sweep converge from earlier augmented-Lagrangian iterates in cases 8
  // and 9 at 6 deg (34 and 33 instead of 159 and 164 iterations) and case 3
  // at 4 deg, and changes no verdict (docs/performance.md).
  double projection_constant = 0.1;
  // Newton on the KKT conditions: output-bound multipliers only at nodes
  // where an output is near its bound (or its multiplier positive) at the
  // start; a result that then violates an output bound elsewhere fails.
  bool lazy_output_multipliers = true;
  // Newton polish of cold solves: once the augmented-Lagrangian violation is
  // below polish_start_violation, and again each time it has fallen by
  // polish_violation_factor since the last attempt (by 1e-2 after an
  // active-set sweep that cycled), Newton on the KKT conditions is tried
  // from the current point and multipliers. Factor 1 (try after every outer
  // iteration that lowered the violation), up to 10 attempts: with the
  // banded sweep a failed attempt costs 10-30 ms, an outer iteration 50-600
  // ms; measured on the bench (totals over the 11 cases, Ceres only) 7 deg
  // 4.9 s instead of 6.3 s, 4 deg 7.0 instead of 8.3 s, 3 deg 11.9 instead
  // of 13.0 s, 6 deg the same (factor 0.1 and 4 attempts before).
  bool newton_polish = true;
  double polish_start_violation = 1e-2;
  double polish_violation_factor = 1.0;
  int max_polish_attempts = 10;
  int min_coarse_intervals = 50;
  // Inexact inner solves: the first inner problem is solved to this gradient
  // max-norm, each following one to `inner_tolerance_factor` times the
  // previous (down to 1e-14). A solution is reported optimal only once the
  // inner tolerance is at or below `optimality_tolerance`.
  double initial_inner_tolerance = 1e-2;
  double inner_tolerance_factor = 0.1;
  double optimality_tolerance = 1e-7;
  // Progress of every outer iteration (penalties, violation, LM iterations,
  // Ceres' time split), or null for none.
  std::ostream* trace = nullptr;
};

// warm: a scaled start z (e.g. a previous solution), or null for z = 0.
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
