#include "core/ocp/internal/kkt_newton.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <unordered_map>

#include "core/ocp/internal/banded_lu.h"
#include "core/ocp/internal/ceres_costs.h"
#include "core/ocp/internal/kkt_costs.h"

namespace fowtccd::internal {

namespace {
// A sweep that stopped unsolved after more than kCycleMinSteps steps with at
// most kCycleMaxChanges decisions still changing cycles among a few near-
// degenerate bounds: the caller waits for a much better start before the
// next one.
constexpr int kCycleMinSteps = 6;
constexpr int kCycleMaxChanges = 10;
// Output bounds farther than this (scaled: a fraction of the bound) from
// active at the start get no multiplier unknowns (lazy_output_multipliers).
constexpr double kLiveMargin = 0.1;
// Banded sweeps (newton_regularization): the steps that may be regularized,
// and the fewest decision changes at an iterate for its step to be. The
// first step from an augmented-Lagrangian iterate of a rated case changes
// thousands of decisions, the second hundreds; below rated wind the first
// changes a few, and its exact step converges at once.
constexpr int kRegularizedSteps = 2;
constexpr int kRegularizeMinChanges = 50;

// |F|_inf of the KKT residual at (z, lam, nu) with every projection decided
// there (no frozen decisions) and the projection constant 1: the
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

// The stopping rules of a Newton run on F (see the comment at its use), one
// call per iterate: iteration 0 is the start.
class NewtonStop {
 public:
  enum class Verdict { kContinue, kSolved, kGiveUp };
  NewtonStop(const CeresOcpOptions& opt, const ActiveSetSweep* sweep, bool ceres_headroom)
      : sweep_(sweep), ceres_headroom_(ceres_headroom), trace_(opt.trace),
        patience_(opt.newton_patience),
        // The sweep's |F| has its stationarity and complementarity rows
        // scaled by c; the result is checked with c = 1 (TrueKktResidual).
        optimality_(opt.optimality_tolerance * std::min(1.0, opt.projection_constant)),
        cost_(0.5 * opt.newton_tolerance * opt.newton_tolerance) {}
  // f: 1/2 |F|^2 at the iterate (the sweep's own record in PDAS mode).
  Verdict Check(int iteration, double f, bool step_successful) {
    if (trace_) {
      *trace_ << "  Newton iteration " << iteration << ": |F|^2/2 " << f;
      if (sweep_) *trace_ << ", " << sweep_->changes() << " active-set changes";
      *trace_ << "\n";
    }
    if (first_ < 0) first_ = f;
    any_success_ |= iteration > 0 && step_successful;
    if (f <= cost_) return Verdict::kSolved;
    if (sweep_) {
      // After a step (defects then solved exactly): as optimal as the
      // augmented Lagrangian's own stopping test.
      if (iteration >= 1 && step_successful && sweep_->max_abs() <= optimality_) {
        return Verdict::kSolved;
      }
      // No test of slow progress: a sweep whose |F| stagnates while its
      // active set still moves often converges later (measured:
      // docs/performance.md), and steps are cheap; the step limit ends it.
      const bool diverging = f > 1e4 * first_ && f > 1e2;
      // Beyond the headroom Ceres could reject the next step.
      const bool no_headroom =
          ceres_headroom_ && f > AcceptanceHeadroom(sweep_->accepted_points());
      return diverging || no_headroom ? Verdict::kGiveUp : Verdict::kContinue;
    }
    if (iteration >= 2 && !any_success_) return Verdict::kGiveUp;
    if (iteration >= patience_ && f > 1e-4 * first_) return Verdict::kGiveUp;
    return Verdict::kContinue;
  }

 private:
  const ActiveSetSweep* sweep_;
  bool ceres_headroom_;
  std::ostream* trace_;
  int patience_;
  double optimality_, cost_;
  double first_ = -1;
  bool any_success_ = false;
};

// NewtonStop as a Ceres iteration callback.
struct CeresNewtonStop : ceres::IterationCallback {
  explicit CeresNewtonStop(NewtonStop* stop, const ActiveSetSweep* sweep)
      : stop_(stop), sweep_(sweep) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    switch (stop_->Check(s.iteration, sweep_ ? sweep_->cost() : s.cost, s.step_is_successful)) {
      case NewtonStop::Verdict::kSolved:
        return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
      case NewtonStop::Verdict::kGiveUp:
        return ceres::SOLVER_ABORT;
      default:
        return ceres::SOLVER_CONTINUE;
    }
  }
  NewtonStop* stop_;
  const ActiveSetSweep* sweep_;
};

// The active-set sweep's Newton steps without Ceres: F and its Jacobian
// assembled in node order (unknowns [z_k, nu_k, lambda_k], rows [stationarity
// k, complementarity k, defect k], so that J is banded with bandwidths of
// about two node vectors) and the step J dx = -F solved by banded LU
// (LAPACK). The same residual blocks and decisions as the Ceres run, about
// 3x cheaper a step: Ceres forms and factors J'J, whose bandwidth is twice
// J's (docs/performance.md).
class BandedNewton {
 public:
  void AddParameterBlock(double* p, int size, int column) {
    index_[p] = static_cast<int>(params_.size());
    params_.push_back({p, size, column});
  }
  void AddResidualBlock(const ceres::CostFunction* f, std::vector<double*> blocks, int row) {
    Residual r{f, std::move(blocks), row, {}};
    for (double* b : r.blocks) {
      const auto it = index_.find(b);
      if (it == index_.end()) throw std::logic_error("BandedNewton: unknown parameter block");
      r.params.push_back(it->second);
    }
    residuals_.push_back(std::move(r));
  }
  // Coordinates that the step keeps (node 0's states): their rows of F
  // must be zero, and become rows of the identity.
  void Hold(int first, int count) { held_.push_back({first, count}); }
  // Rows whose diagonal entry the regularized step lowers (the defect rows:
  // their diagonal is the defect multiplier's column).
  void Regularize(int first, int count) {
    for (int i = first; i < first + count; ++i) regularized_.push_back(i);
  }
  // Sizes the system: square, with the bandwidths its blocks need.
  void Finalize() {
    int n = 0, kl = 0, ku = 0;
    for (const Param& q : params_) n = std::max(n, q.column + q.size);
    int rows = 0;
    for (const Residual& r : residuals_) {
      const int m = r.f->num_residuals();
      rows = std::max(rows, r.row + m);
      for (int q : r.params) {
        const Param& pq = params_[q];
        kl = std::max(kl, r.row + m - 1 - pq.column);
        ku = std::max(ku, pq.column + pq.size - 1 - r.row);
      }
    }
    if (rows != n) throw std::logic_error("BandedNewton: the system is not square");
    lu_ = std::make_unique<BandedLu>(n, kl, ku);
    F_.assign(n, 0.0);
  }
  // F and J at the current parameters (the residuals decide their
  // projections as the sweep's state says). False if a residual fails.
  bool Evaluate() {
    lu_->SetZero();
    std::vector<double*>& jp = jacobian_blocks_;
    for (const Residual& r : residuals_) {
      const int m = r.f->num_residuals();
      const auto& sizes = r.f->parameter_block_sizes();
      size_t total = 0;
      for (int s : sizes) total += static_cast<size_t>(m) * s;
      if (scratch_.size() < total) scratch_.resize(total);
      jp.clear();
      size_t off = 0;
      for (int s : sizes) {
        jp.push_back(scratch_.data() + off);
        off += static_cast<size_t>(m) * s;
      }
      if (!r.f->Evaluate(r.blocks.data(), F_.data() + r.row, jp.data())) return false;
      for (size_t q = 0; q < r.params.size(); ++q) {
        const Param& pq = params_[r.params[q]];
        for (int i = 0; i < m; ++i) {
          for (int j = 0; j < pq.size; ++j) {
            const double v = jp[q][i * pq.size + j];
            if (v != 0) (*lu_)(r.row + i, pq.column + j) = v;
          }
        }
      }
    }
    for (const auto& [first, count] : held_) {
      for (int i = first; i < first + count; ++i) {
        F_[i] = 0;
        for (int c = std::max(0, i - lu_->kl()); c <= std::min(lu_->n() - 1, i + lu_->ku()); ++c) {
          (*lu_)(i, c) = 0;
        }
        (*lu_)(i, i) = 1;
      }
    }
    return true;
  }
  // The Newton step: parameters += dx with (J - delta E) dx = -F, E the
  // identity on the Regularize rows. False (parameters unchanged) when that
  // matrix is singular.
  bool Step(double delta) {
    for (int r : regularized_) (*lu_)(r, r) -= delta;
    if (!lu_->Factor()) return false;
    dx_.resize(F_.size());
    for (size_t i = 0; i < F_.size(); ++i) dx_[i] = -F_[i];
    if (!lu_->Solve(dx_.data())) return false;
    for (const Param& q : params_) {
      for (int j = 0; j < q.size; ++j) q.p[j] += dx_[q.column + j];
    }
    return true;
  }

 private:
  struct Param {
    double* p;
    int size, column;
  };
  struct Residual {
    const ceres::CostFunction* f;
    std::vector<double*> blocks;
    int row;
    std::vector<int> params;  // indices into params_
  };
  std::vector<Param> params_;
  std::unordered_map<const double*, int> index_;  // into params_
  std::vector<Residual> residuals_;
  std::vector<std::pair<int, int>> held_;
  std::vector<int> regularized_;
  std::unique_ptr<BandedLu> lu_;
  std::vector<double> F_, dx_, scratch_;
  std::vector<double*> jacobian_blocks_;  // into scratch_, per residual
};

// One PDAS run on the banded system, from the current parameters: at most
// max_steps steps. Returns whether F was solved; *evaluations counts the
// iterates (the start included), as Ceres counts iterations.
bool RunBandedSweep(BandedNewton* system, ActiveSetSweep* sweep, NewtonStop* stop,
                    int max_steps, double delta, int* evaluations, std::string* message) {
  for (int e = 0;; ++e) {
    sweep->PrepareForEvaluation(true, true);
    *evaluations += 1;
    if (!system->Evaluate()) {
      *message = "a KKT residual could not be evaluated";
      return false;
    }
    switch (stop->Check(e, sweep->cost(), true)) {
      case NewtonStop::Verdict::kSolved:
        return true;
      case NewtonStop::Verdict::kGiveUp:
        *message = "the active-set sweep stopped converging";
        return false;
      default:
        break;
    }
    if (e >= max_steps) {
      *message = "the active-set sweep reached its step limit";
      return false;
    }
    // The first kRegularizedSteps steps are regularized while they change
    // more than kRegularizeMinChanges decisions (docs/ocp.md).
    const bool regularize = e < kRegularizedSteps && sweep->changes() > kRegularizeMinChanges;
    if (!system->Step(regularize ? delta : 0.0)) {
      *message = "singular KKT matrix in the active-set sweep";
      return false;
    }
  }
}
}  // namespace

// Newton's method on the KKT conditions (internal/kkt_costs.h) from a
// previous result's z and multipliers: the square piecewise-linear system
// F = 0, by banded-LU steps (the default active-set sweep) or as one Ceres
// solve of 1/2 |F|^2.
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
  ActiveSetSweep* sw = pdas ? &sweep : nullptr;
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
  if (opt.trace && nb > 0) {
    *opt.trace << "  output-bound multipliers at " << std::count(live.begin(), live.end(), 1)
               << " of " << N << " nodes\n";
  }
  // The residual blocks of F, for either linear algebra. Node order of
  // unknowns and rows (BandedNewton): node k's block starts at base[k] with
  // z_k (stationarity rows), then nu_k (complementarity rows) where live,
  // then lambda_k (defect rows) for k < N - 1.
  std::vector<int> base(N + 1, 0);
  for (int k = 0; k < N; ++k) base[k + 1] = base[k] + nz + (live[k] ? nb : 0) + (k + 1 < N ? n : 0);
  auto nu_at = [&](int k) { return base[k] + nz; };
  auto lam_at = [&](int k) { return base[k] + nz + (live[k] ? nb : 0); };
  struct Block {
    std::unique_ptr<ceres::CostFunction> f;
    std::vector<double*> params;
    int row;
  };
  std::vector<Block> blocks;
  std::vector<int> stationarity(N);  // node k's stationarity block in blocks
  const double c = opt.projection_constant;
  for (int k = 0; k < N; ++k) {
    std::vector<double*> sb{z.data() + k * nz};
    if (k > 0) sb.push_back(lam.data() + (k - 1) * n);
    if (k + 1 < N) sb.push_back(lam.data() + k * n);
    if (live[k]) sb.push_back(nu.data() + k * nb);
    stationarity[k] = static_cast<int>(blocks.size());
    blocks.push_back({std::make_unique<StationarityCost>(d, k, c, sw, live[k] != 0), sb, base[k]});
    if (live[k]) {
      blocks.push_back({std::make_unique<ComplementarityCost>(d, k, p.StateBoundsAt(k), c, sw),
                        {nu.data() + k * nb, z.data() + k * nz}, nu_at(k)});
    }
    if (k + 1 < N) {
      blocks.push_back({std::make_unique<KktDefectCost>(d, k, 1.0, sw),
                        {z.data() + k * nz, z.data() + (k + 1) * nz}, lam_at(k)});
    }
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
  // 1e2 (the sweep diverges from a start too far from the solution), after
  // newton_max_active_set_steps, and, run by Ceres, when it nears the
  // bookkeeping term (AcceptanceHeadroom).
  const bool banded = pdas && opt.newton_banded_lu;
  NewtonStop stop(opt, sw, !banded);
  const double f_tolerance = std::max(opt.optimality_tolerance, opt.newton_tolerance);
  int steps = 0;
  std::string message;
  bool converged = false;
  if (banded) {
    BandedNewton system;
    for (int k = 0; k < N; ++k) {
      system.AddParameterBlock(z.data() + k * nz, nz, base[k]);
      if (live[k]) system.AddParameterBlock(nu.data() + k * nb, nb, nu_at(k));
      if (k + 1 < N) {
        system.AddParameterBlock(lam.data() + k * n, n, lam_at(k));
        system.Regularize(lam_at(k), n);
      }
    }
    for (const Block& b : blocks) system.AddResidualBlock(b.f.get(), b.params, b.row);
    system.Hold(0, n);  // x_0 = 0
    system.Finalize();
    converged = RunBandedSweep(&system, &sweep, &stop, opt.newton_max_active_set_steps,
                               opt.newton_regularization, &steps, &message);
  } else {
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    if (pdas) po.evaluation_callback = &sweep;
    ceres::Problem problem(po);
    AddNodeBlocks(d, z.data(), &problem);
    for (int k = 0; k + 1 < N; ++k) problem.AddParameterBlock(lam.data() + k * n, n);
    for (int k = 0; k < N; ++k) {
      if (live[k]) problem.AddParameterBlock(nu.data() + k * nb, nb);
    }
    for (const Block& b : blocks) problem.AddResidualBlock(b.f.get(), nullptr, b.params);
    AcceptanceCost acceptance(sweep, nz);
    if (pdas) problem.AddResidualBlock(&acceptance, nullptr, z.data());
    ceres::Solver::Options so = LevenbergMarquardtOptions();
    so.initial_trust_region_radius = 1e16;  // F is piecewise linear: Newton steps
    so.max_num_iterations = opt.newton_max_iterations;
    if (pdas) {  // the preconditions of active_set_sweep.h
      so.use_nonmonotonic_steps = false;
      so.num_threads = 1;
      so.max_num_iterations = std::min(so.max_num_iterations, opt.newton_max_active_set_steps);
    }
    so.function_tolerance = 1e-30;
    so.gradient_tolerance = 1e-30;
    so.parameter_tolerance = 1e-30;
    CeresNewtonStop ceres_stop(&stop, sw);
    so.callbacks.push_back(&ceres_stop);
    ceres::Solver::Summary sum;
    ceres::Solve(so, &problem, &sum);
    steps = static_cast<int>(sum.iterations.size());
    message = sum.message;
    converged = sum.termination_type == ceres::USER_SUCCESS;
  }
  // Every decision made afresh at the end point, with c = 1.
  const double fmax = TrueKktResidual(p, d, z, lam, nu);
  // Stopped close to the end (few active-set changes left) but not solved:
  // the sweep cycles among a few near-degenerate bounds.
  if (cycled) {
    *cycled = pdas && !converged && sweep.changes() <= kCycleMaxChanges &&
              steps > kCycleMinSteps;
  }
  result.summary.iterations = steps;
  result.summary.outer_iterations = 0;
  result.summary.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool solved = converged && fmax <= f_tolerance;
  const double dmax = p.MaxDefect(z.data()), vmax = p.MaxViolation(z.data());
  if (opt.trace) {
    *opt.trace << "  |F|_inf with every decision afresh at the returned point " << fmax << "\n";
    // An aborted Ceres solve returns its start (Ceres keeps a failed
    // solve's parameters unchanged); a sweep's |F| is that of its last
    // iterate.
    *opt.trace << "Newton on the KKT conditions"
               << (banded ? " (active-set steps, banded LU)" : pdas ? " (active-set steps, Ceres)" : "")
               << ": " << steps << " iterations";
    if (pdas) *opt.trace << ", last |F|^2/2 " << sweep.cost();
    *opt.trace << "; at the returned point max defect " << dmax
               << ", max violation " << vmax << ", "
               << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
               << " s\n";
  }
  if (solved && dmax <= opt.defect_tolerance && vmax <= opt.violation_tolerance) {
    result.summary.status = OcpStatus::kOptimal;
    result.summary.message = "Newton on the KKT conditions converged from the warm start";
  } else {
    result.summary.status = OcpStatus::kFailed;
    result.summary.message = "Newton on the KKT conditions did not converge: " + message;
  }
  FinishSummary(p, z, &result.summary);
  // Multipliers in the augmented-Lagrangian layout, for the next warm start.
  result.lambda_defect = lam;
  result.lambda_hinge.assign(static_cast<size_t>(N) * H, 0.0);
  std::vector<double> s(nz);
  const int iw = p.omega_index(), it = p.theta_index(), jt = n, jb = n + 1;
  for (int k = 0; k < N; ++k) {
    const Block& b = blocks[stationarity[k]];
    static_cast<const StationarityCost&>(*b.f).Gradient(b.params.data(), s.data());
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
