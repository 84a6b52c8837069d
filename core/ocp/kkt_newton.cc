#include "core/ocp/internal/kkt_newton.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/ocp/internal/ceres_costs.h"
#include "core/ocp/internal/kkt_costs.h"

namespace fowtccd::internal {

namespace {
// An active-set sweep stops after this many steps.
constexpr int kMaxActiveSetSteps = 15;
// A sweep that stopped unsolved after more than kCycleMinSteps steps with at
// most kCycleMaxChanges decisions still changing cycles among a few near-
// degenerate bounds (case 9 of the bench does so from every start but the
// last): the caller waits for a much better start before the next one.
constexpr int kCycleMinSteps = 6;
constexpr int kCycleMaxChanges = 10;
// Anti-cycling locks (active_set_sweep.h): after this many changes of one
// decision, from step kCycleMinSteps on, while at most kCycleMaxChanges
// decisions change a step.
constexpr int kLockAfterFlips = 2;
// Output bounds farther than this (scaled: a fraction of the bound) from
// active at the start get no multiplier unknowns (lazy_output_multipliers).
constexpr double kLiveMargin = 0.1;

// |F|_inf of the KKT residual at (z, lam, nu) with every projection decided
// there (no frozen or held decisions) and the projection constant 1: the
// test every result of a sweep has to pass.
double TrueKktResidual(const OcpProblem& p, const ScaledTranscription& d,
                       const std::vector<double>& z, const std::vector<double>& lam,
                       const std::vector<double>& nu) {
  const int N = d.N, n = d.n, nz = d.nz, nb = d.nb;
  double m = 0;
  std::vector<double> r(std::max(nz, std::max(n, nb)));
  auto take = [&](int k) {
    for (int i = 0; i < k; ++i) m = std::max(m, std::abs(r[i]));
  };
  for (int k = 0; k < N; ++k) {
    const double* b[4];
    int q = 0;
    b[q++] = z.data() + k * nz;
    if (k > 0) b[q++] = lam.data() + (k - 1) * n;
    if (k + 1 < N) b[q++] = lam.data() + k * n;
    if (nb > 0) b[q++] = nu.data() + k * nb;
    StationarityCost(d, k, 1.0).Evaluate(b, r.data(), nullptr);
    take(nz);
    if (k + 1 < N) {
      const double* bd[2] = {z.data() + k * nz, z.data() + (k + 1) * nz};
      KktDefectCost(d, k, 1.0).Evaluate(bd, r.data(), nullptr);
      take(n);
    }
    if (nb > 0) {
      const double* bc[2] = {nu.data() + k * nb, z.data() + k * nz};
      ComplementarityCost(d, k, p.StateBoundsAt(k), 1.0).Evaluate(bc, r.data(), nullptr);
      take(nb);
    }
  }
  return m;
}
}  // namespace

// Newton's method on the KKT conditions (internal/kkt_costs.h) from a
// previous result's z and multipliers, as one Ceres solve of the square
// piecewise-linear system F = 0.
OcpResult SolveKktFrom(const OcpProblem& p, const ScaledTranscription& d,
                       const CeresOcpOptions& opt, const OcpResult& start,
                       bool* cycled) {
  const auto t0 = std::chrono::steady_clock::now();
  const int N = d.N, n = d.n, nz = d.nz, nb = d.nb;
  // Hinges per node in the augmented-Lagrangian layout: the simple bounds,
  // then the output bounds.
  constexpr int S = NodeCost::kSimpleHinges;
  const int H = S + nb;
  OcpResult result;
  result.summary.backend = "ceres";
  std::vector<double>& z = result.z;
  z = start.z;
  for (int i = 0; i < n; ++i) z[i] = 0;
  std::vector<double> lam = start.lambda_defect;
  std::vector<double> nu(std::max(1, N * nb), 0.0);
  for (int k = 0; k < N; ++k) {
    for (int j = 0; j < nb; ++j) nu[k * nb + j] = start.lambda_hinge[k * H + S + j];
  }
  // Primal-dual active-set mode (internal/kkt_costs.h).
  const bool pdas = opt.newton_active_set;
  ActiveSetSweep sweep;
  // Anti-cycling: late in a nearly settled sweep, a decision that has
  // already changed kLockAfterFlips times is held at its active side.
  if (opt.newton_lock_cycles) sweep.set_lock_after(kLockAfterFlips, kCycleMinSteps, kCycleMaxChanges);
  ActiveSetSweep* sw = pdas ? &sweep : nullptr;
  ceres::Problem::Options po;
  if (pdas) po.evaluation_callback = &sweep;
  ceres::Problem problem(po);
  AddNodeBlocks(d, z.data(), &problem);
  for (int k = 0; k + 1 < N; ++k) problem.AddParameterBlock(lam.data() + k * n, n);
  // Output-bound multipliers only where an output bound can matter: at nodes
  // whose outputs are within kLiveMargin of their bounds at the start, or
  // whose multipliers are positive there (options.lazy_output_multipliers);
  // elsewhere they are held at zero, and the final check (TrueKktResidual,
  // over every node) rejects a result that violates an output bound there.
  std::vector<char> live(N, nb > 0 ? 1 : 0);
  if (nb > 0 && opt.lazy_output_multipliers) {
    for (int k = 0; k < N; ++k) {
      bool near = false;
      for (int j = 0; j < nb && p.StateBoundsAt(k); ++j) {
        near |= d.OutputBound(k, j, z.data() + k * nz) > -kLiveMargin || nu[k * nb + j] > 0;
      }
      live[k] = near;
      if (!near) std::fill(nu.begin() + k * nb, nu.begin() + (k + 1) * nb, 0.0);
    }
  }
  for (int k = 0; k < N; ++k) {
    if (live[k]) problem.AddParameterBlock(nu.data() + k * nb, nb);
  }
  if (opt.trace && nb > 0) {
    *opt.trace << "  output-bound multipliers at " << std::count(live.begin(), live.end(), 1)
               << " of " << N << " nodes\n";
  }
  std::vector<const StationarityCost*> stationarity;
  std::vector<std::vector<double*>> stationarity_blocks;
  const double c = opt.projection_constant;
  for (int k = 0; k < N; ++k) {
    std::vector<double*> blocks{z.data() + k * nz};
    if (k > 0) blocks.push_back(lam.data() + (k - 1) * n);
    if (k + 1 < N) blocks.push_back(lam.data() + k * n);
    if (live[k]) blocks.push_back(nu.data() + k * nb);
    auto* sc = new StationarityCost(d, k, c, sw, live[k] != 0);
    stationarity.push_back(sc);
    stationarity_blocks.push_back(blocks);
    problem.AddResidualBlock(sc, nullptr, blocks);
    if (k + 1 < N) {
      problem.AddResidualBlock(new KktDefectCost(d, k, 1.0, sw), nullptr,
                               z.data() + k * nz, z.data() + (k + 1) * nz);
    }
    if (live[k]) {
      problem.AddResidualBlock(
          new ComplementarityCost(d, k, p.StateBoundsAt(k), c, sw), nullptr,
          nu.data() + k * nb, z.data() + k * nz);
    }
  }
  if (pdas) {
    problem.AddResidualBlock(new AcceptanceCost(sweep, nz), nullptr, z.data());
  }
  // Stop as soon as F is solved (Ceres' own tolerances are relative and
  // would keep iterating at rounding level), and give up early when Newton
  // is not converging (|F|^2 not down by 1e4 after newton_patience
  // iterations: the active set is far from right, or, on arcs where a
  // state bound is active, the KKT matrix is singular (docs/ocp.md)).
  // A Newton step that fails at once (its first two steps both rejected)
  // means the same: the full step flips many projections at the same time.
  // In PDAS mode every step is taken and |F| may rise for a few steps while
  // the active set settles; it gives up when |F|^2 has grown by 1e4 beyond
  // 1e2 (the sweep diverges from a start too far from the solution), when
  // it nears the bookkeeping term (AcceptanceHeadroom), when it is not down
  // by 1e4 after 2 newton_patience steps, or after kMaxActiveSetSteps.
  struct StopWhenSolved : ceres::IterationCallback {
    double cost = 0, first = -1, optimality = 0;
    int patience = 0;
    bool any_success = false;
    const ActiveSetSweep* sweep = nullptr;
    std::ostream* trace = nullptr;
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
      const double f = sweep ? sweep->cost() : s.cost;
      if (trace) {
        *trace << "  Newton iteration " << s.iteration << ": |F|^2/2 " << f;
        if (sweep) *trace << ", " << sweep->changes() << " active-set changes";
        *trace << "\n";
      }
      if (first < 0) first = f;
      any_success |= s.iteration > 0 && s.step_is_successful;
      if (f <= cost) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
      if (sweep) {
        // After a step (defects then solved exactly): as optimal as the
        // augmented Lagrangian's own stopping test.
        if (s.iteration >= 1 && s.step_is_successful &&
            sweep->max_abs() <= optimality) {
          return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
        }
        const bool diverging = f > 1e4 * first && f > 1e2;
        // Beyond the headroom Ceres could reject the next step.
        const bool no_headroom = f > AcceptanceHeadroom(sweep->accepted_points());
        // A nearly settled sweep with locks on gets its remaining steps.
        const bool settling = sweep->lock_after() > 0 && sweep->changes() <= kCycleMaxChanges;
        const bool slow = s.iteration >= 2 * patience && f > 1e-4 * first && !settling;
        return diverging || no_headroom || slow ? ceres::SOLVER_ABORT
                                                : ceres::SOLVER_CONTINUE;
      }
      if (s.iteration >= 2 && !any_success) return ceres::SOLVER_ABORT;
      if (s.iteration >= patience && f > 1e-4 * first) {
        return ceres::SOLVER_ABORT;
      }
      return ceres::SOLVER_CONTINUE;
    }
  } stop;
  stop.sweep = sw;
  // The sweep's |F| has its stationarity and complementarity rows scaled by
  // c; the result is checked with c = 1 (TrueKktResidual).
  stop.optimality = opt.optimality_tolerance * std::min(1.0, c);
  stop.trace = opt.trace;
  stop.patience = opt.newton_patience;
  stop.cost = 0.5 * opt.newton_tolerance * opt.newton_tolerance;
  ceres::Solver::Options so = LevenbergMarquardtOptions();
  so.initial_trust_region_radius = 1e16;  // F is piecewise linear: Newton steps
  so.max_num_iterations = opt.newton_max_iterations;
  if (pdas) {  // the preconditions of active_set_sweep.h
    so.use_nonmonotonic_steps = false;
    so.num_threads = 1;
    so.max_num_iterations = std::min(so.max_num_iterations, kMaxActiveSetSteps);
  }
  so.function_tolerance = 1e-30;
  so.gradient_tolerance = 1e-30;
  so.parameter_tolerance = 1e-30;
  so.callbacks.push_back(&stop);
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  int steps = static_cast<int>(sum.iterations.size());
  double fmax = TrueKktResidual(p, d, z, lam, nu);
  const double f_tolerance = std::max(opt.optimality_tolerance, opt.newton_tolerance);
  if (pdas && sweep.locks_used() > 0 && sum.termination_type == ceres::USER_SUCCESS &&
      fmax > f_tolerance) {
    // Solved under locks that were wrong: the same sweep from there, unlocked.
    if (opt.trace) {
      *opt.trace << "  solved with held decisions, but |F|_inf " << fmax
                 << " with every decision afresh: again without holding\n";
    }
    sweep.set_lock_after(0);
    sweep.Restart();
    stop.first = -1;
    stop.any_success = false;
    ceres::Solve(so, &problem, &sum);
    steps += static_cast<int>(sum.iterations.size());
    fmax = TrueKktResidual(p, d, z, lam, nu);
  }
  // Stopped close to the end (few active-set changes left) but not solved:
  // the sweep cycles among a few near-degenerate bounds.
  if (cycled) {
    *cycled = pdas && sum.termination_type != ceres::USER_SUCCESS &&
              sweep.changes() <= kCycleMaxChanges &&
              static_cast<int>(sum.iterations.size()) > kCycleMinSteps;
  }
  result.summary.iterations = steps;
  result.summary.outer_iterations = 0;
  result.summary.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool solved = sum.termination_type == ceres::USER_SUCCESS && fmax <= f_tolerance;
  const double dmax = p.MaxDefect(z.data()), vmax = p.MaxViolation(z.data());
  if (opt.trace) {
    *opt.trace << "  |F|_inf with every decision afresh at the returned point " << fmax << "\n";
    // An aborted solve returns its start (Ceres keeps a failed solve's
    // parameters unchanged); a sweep's |F| is that of its last iterate.
    *opt.trace << "Newton on the KKT conditions"
               << (pdas ? " (active-set steps)" : "") << ": "
               << sum.iterations.size() << " LM iterations, last |F|^2/2 "
               << (pdas ? sweep.cost() : sum.final_cost)
               << "; at the returned point max defect " << dmax
               << ", max violation " << vmax << ", "
               << sum.total_time_in_seconds << " s\n";
  }
  if (solved && dmax <= opt.defect_tolerance && vmax <= opt.violation_tolerance) {
    result.summary.status = OcpStatus::kOptimal;
    result.summary.message = "Newton on the KKT conditions converged from the warm start";
  } else {
    result.summary.status = OcpStatus::kFailed;
    result.summary.message = "Newton on the KKT conditions did not converge: " + sum.message;
  }
  FinishSummary(p, z, &result.summary);
  // Multipliers in the augmented-Lagrangian layout, for the next warm start.
  result.lambda_defect = lam;
  result.lambda_hinge.assign(static_cast<size_t>(N) * H, 0.0);
  std::vector<double> s(nz);
  const int iw = p.omega_index(), it = p.theta_index(), jt = n, jb = n + 1;
  for (int k = 0; k < N; ++k) {
    stationarity[k]->Gradient(stationarity_blocks[k].data(), s.data());
    double* lh = result.lambda_hinge.data() + k * H;
    const double* zk = z.data() + k * nz;
    auto at = [&](int i, double bound) { return std::abs(zk[i] - bound) <= 1e-9; };
    if (p.StateBoundsAt(k)) {
      if (at(iw, d.lo[k](iw))) lh[0] = std::max(0.0, s[iw]);
      if (at(iw, d.hi[k](iw))) lh[1] = std::max(0.0, -s[iw]);
      if (at(it, d.hi[k](it))) lh[2] = std::max(0.0, -s[it]);
    }
    if (at(jt, d.lo[k](jt))) lh[3] = std::max(0.0, s[jt]);
    if (at(jt, d.hi[k](jt))) lh[4] = std::max(0.0, -s[jt]);
    if (at(jb, d.lo[k](jb))) lh[5] = std::max(0.0, s[jb]);
    if (at(jb, d.hi[k](jb))) lh[6] = std::max(0.0, -s[jb]);
    for (int j = 0; j < nb; ++j) lh[S + j] = std::max(0.0, nu[k * nb + j]);
  }
  return result;
}

}  // namespace fowtccd::internal
