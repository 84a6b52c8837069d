#include "core/ocp/ceres_solver.h"

#include <ceres/ceres.h>

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include "core/ocp/internal/ceres_costs.h"
#include "core/ocp/internal/hinge_layout.h"
#include "core/ocp/internal/kkt_newton.h"
#include "core/util/clock.h"

namespace fowtccd {

using internal::AlState;
using internal::DefectCost;
using internal::NodeCost;

namespace {

// Penalties of a cold start (defects, hinges), of a warm start from a
// previous result's multipliers (both), and their cap. A warm start
// restarts moderate: the previous solve ended at the cap, and a large
// penalty from the first inner solve makes Levenberg-Marquardt crawl.
constexpr double kInitialDefectPenalty = 300;
constexpr double kInitialHingePenalty = 100;
constexpr double kWarmPenalty = 1e3;
constexpr double kMaxPenalty = 1e5;
// The penalties rise by kPenaltyRaise after an outer iteration whose
// (converged) inner solve left more than kPenaltyRaiseRatio of the previous
// violation.
constexpr double kPenaltyRaise = 10;
constexpr double kPenaltyRaiseRatio = 0.25;
// Infeasible: a violation above kInfeasibleViolation times the violation
// tolerance that fell by less than kPersistFactor over each of the last
// kPersistentRaises penalty raises, or that persists at the cap (no
// 1/kPenaltyRaiseRatio fall over two outer iterations there).
constexpr double kInfeasibleViolation = 1e3;
constexpr int kPersistentRaises = 2;
constexpr double kPersistFactor = 0.5;
// Inexact inner solves: the first to this gradient max-norm, each following
// one to kInnerToleranceFactor times the previous, down to kMinInnerTolerance.
constexpr double kInitialInnerTolerance = 1e-2;
constexpr double kInnerToleranceFactor = 0.1;
constexpr double kMinInnerTolerance = 1e-14;
// Newton polish of cold solves: first once the violation is below
// kPolishStartViolation, then each time it fell below kPolishViolationFactor
// times the violation of the last attempt (kPolishAfterCycleFactor after a
// sweep that cycled), at most kMaxPolishAttempts times.
constexpr double kPolishStartViolation = 1e-2;
constexpr double kPolishViolationFactor = 1.0;
constexpr double kPolishAfterCycleFactor = 1e-2;
constexpr int kMaxPolishAttempts = 10;

// The augmented-Lagrangian subproblem on z as a Ceres problem: a DefectCost
// per interval and a NodeCost per node, all reading the penalties and
// multipliers of al. z and al must outlive it.
class AlSubproblem {
 public:
  AlSubproblem(const OcpProblem& p, const internal::ScaledTranscription& t, double* z,
               AlState* al)
      : N_(p.nodes()), n_(p.num_states()), nz_(p.vars_per_node()), H_(al->hinges_per_node),
        z_(z), problem_(ProblemOptions()), c_((N_ - 1) * n_), g_(N_ * H_) {
    internal::AddNodeBlocks(t, z, &problem_);
    for (int k = 0; k + 1 < N_; ++k) {
      defects_.push_back(std::make_unique<DefectCost>(t, k, al));
      problem_.AddResidualBlock(defects_.back().get(), nullptr, Z(k), Z(k + 1));
    }
    const double shift = NodeCost::Shift(p);
    for (int k = 0; k < N_; ++k) {
      nodes_.push_back(std::make_unique<NodeCost>(p, t, k, al, shift));
      problem_.AddResidualBlock(nodes_.back().get(), nullptr, Z(k));
    }
  }
  ceres::Problem* problem() { return &problem_; }

  // The defects c and hinge values g at the current z, and their maxima.
  void Measure(double* dmax, double* vmax) {
    *dmax = 0, *vmax = 0;
    for (int k = 0; k + 1 < N_; ++k) {
      const double* blocks[2] = {Z(k), Z(k + 1)};
      for (int i = 0; i < n_; ++i) {
        c_[k * n_ + i] = defects_[k]->Raw(blocks, i);
        *dmax = std::max(*dmax, std::abs(c_[k * n_ + i]));
      }
    }
    for (int k = 0; k < N_; ++k) nodes_[k]->Hinges(Z(k), g_.data() + k * H_);
    for (double v : g_) *vmax = std::max(*vmax, v);
  }
  // The first-order multiplier update from the last Measure.
  void UpdateMultipliers(AlState* al) const {
    for (size_t i = 0; i < c_.size(); ++i) al->lambda_defect[i] += al->mu_defect * c_[i];
    for (size_t i = 0; i < g_.size(); ++i) {
      al->lambda_hinge[i] = std::max(0.0, al->lambda_hinge[i] + al->mu_hinge * g_[i]);
    }
  }

 private:
  static ceres::Problem::Options ProblemOptions() {
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return po;
  }
  double* Z(int k) { return z_ + k * nz_; }
  int N_, n_, nz_, H_;
  double* z_;
  ceres::Problem problem_;
  std::vector<std::unique_ptr<DefectCost>> defects_;
  std::vector<std::unique_ptr<NodeCost>> nodes_;
  std::vector<double> c_, g_;
};

// The penalty schedule and the infeasibility rules, one call per outer
// iteration that did not converge.
class PenaltySchedule {
 public:
  explicit PenaltySchedule(const CeresOcpOptions& opt) : opt_(opt) {}
  // After an outer iteration with largest defect dmax and violation vmax
  // (viol their maximum): raises al's penalties when the violation stopped
  // falling fast and the inner solve converged; returns the rule that
  // declares the problem infeasible, or kNone.
  InfeasibilityRule Update(double dmax, double vmax, bool inner_converged, AlState* al) {
    const double viol = std::max(dmax, vmax);
    const bool at_cap = al->mu_defect >= kMaxPenalty && al->mu_hinge >= kMaxPenalty;
    const bool feasible = dmax <= opt_.defect_tolerance && vmax <= opt_.violation_tolerance;
    const bool large = vmax > kInfeasibleViolation * opt_.violation_tolerance;
    InfeasibilityRule rule = InfeasibilityRule::kNone;
    // Raise the penalties only when the inner solve converged, the violation
    // stopped falling fast, and it is already small; large penalties early
    // make the inner problems ill-conditioned (LM then suppresses exactly the
    // dynamically feasible directions).
    if (!feasible && viol > kPenaltyRaiseRatio * prev_viol_) {
      if (at_cap) {
        if (stalled_at_cap_ && large) rule = InfeasibilityRule::kPersistsAtCap;
        stalled_at_cap_ = true;
      } else if (inner_converged) {
        raise_violations_.push_back(vmax);
        const int r = static_cast<int>(raise_violations_.size());
        bool persists = r > kPersistentRaises && large;
        for (int i = r - kPersistentRaises; persists && i < r; ++i) {
          persists = raise_violations_[i] > kPersistFactor * raise_violations_[i - 1];
        }
        if (persists) {
          rule = InfeasibilityRule::kPersistsOverRaises;
        } else {
          al->mu_defect = std::min(kMaxPenalty, al->mu_defect * kPenaltyRaise);
          al->mu_hinge = std::min(kMaxPenalty, al->mu_hinge * kPenaltyRaise);
        }
      }
    }
    prev_viol_ = viol;
    return rule;
  }

 private:
  const CeresOcpOptions& opt_;
  double prev_viol_ = 1e300;
  std::vector<double> raise_violations_;  // max violation at each raise
  bool stalled_at_cap_ = false;
};

// The Newton polish schedule of a cold solve.
class PolishSchedule {
 public:
  explicit PolishSchedule(const CeresOcpOptions& opt) : enabled_(opt.newton_polish) {}
  bool Due(double viol) const {
    return enabled_ && viol < polish_at_ && attempts_ < kMaxPolishAttempts;
  }
  // After an attempt from an iterate of violation viol.
  void Attempted(double viol, bool cycled) {
    ++attempts_;
    polish_at_ = viol * (cycled ? kPolishAfterCycleFactor : kPolishViolationFactor);
  }

 private:
  bool enabled_;
  double polish_at_ = kPolishStartViolation;
  int attempts_ = 0;
};

void TraceOuter(std::ostream& o, int outer, const AlState& al, const ceres::Solver::Options& so,
                const ceres::Solver::Summary& sum, double dmax, double vmax) {
  o << "outer " << outer << ": penalties " << al.mu_defect << "/" << al.mu_hinge
    << ", inner tolerance " << so.gradient_tolerance << ", " << sum.iterations.size()
    << " LM iterations, max defect " << dmax << ", max violation " << vmax << ", "
    << sum.total_time_in_seconds << " s (linear solver " << sum.linear_solver_time_in_seconds
    << " s, Jacobians " << sum.jacobian_evaluation_time_in_seconds << " s), "
    << ceres::TerminationTypeToString(sum.termination_type) << "\n";
}

// Newton on the KKT conditions from the current iterate and multipliers;
// the polished result when it converged, nullopt otherwise (its iterations
// added to *inner_total).
std::optional<OcpResult> Polish(const OcpProblem& p, const internal::ScaledTranscription& t,
                                const CeresOcpOptions& opt, const std::vector<double>& z,
                                const AlState& al, double viol, PolishSchedule* schedule,
                                int* inner_total) {
  OcpResult start;
  start.z = z;
  start.lambda_defect = al.lambda_defect;
  start.lambda_hinge = al.lambda_hinge;
  bool cycled = false;
  OcpResult rk = internal::SolveKktFrom(p, t, opt, start, &cycled);
  schedule->Attempted(viol, cycled);
  if (rk.summary.status == OcpStatus::kOptimal) return rk;
  *inner_total += rk.summary.iterations;
  if (opt.trace) {
    *opt.trace << "  (" << rk.summary.message << "; augmented Lagrangian continues)\n";
  }
  return std::nullopt;
}

// The augmented-Lagrangian loop from a start z and multiplier state al
// (updated in place); t is p's scaled transcription.
OcpResult RunAugmentedLagrangian(const OcpProblem& p, const internal::ScaledTranscription& t,
                                 const CeresOcpOptions& opt, std::vector<double> z_start,
                                 AlState* al_state) {
  const double t0 = SteadySeconds();
  AlState& al = *al_state;
  OcpResult result;
  result.summary.backend = "ceres";
  result.summary.method = OcpMethod::kAugmentedLagrangian;
  std::vector<double>& z = result.z;
  z = std::move(z_start);
  for (int i = 0; i < p.num_states(); ++i) z[i] = 0;  // x_0 = 0
  AlSubproblem sub(p, t, z.data(), &al);

  ceres::Solver::Options so = internal::LevenbergMarquardtOptions();
  so.max_num_iterations = opt.max_inner_iterations;
  so.function_tolerance = 1e-15;
  so.parameter_tolerance = 1e-14;

  PenaltySchedule penalties(opt);
  PolishSchedule polish(opt);
  int inner_total = 0, outer = 0;
  bool converged = false;
  std::string message;
  double inner_tol = kInitialInnerTolerance;
  for (outer = 1; outer <= opt.max_outer_iterations; ++outer) {
    ceres::Solver::Summary sum;
    so.gradient_tolerance = std::max(kMinInnerTolerance, inner_tol);
    ceres::Solve(so, sub.problem(), &sum);
    inner_total += static_cast<int>(sum.iterations.size());
    if (sum.termination_type == ceres::FAILURE) {
      message = "Ceres inner solve failed: " + sum.message;
      break;
    }
    double dmax, vmax;
    sub.Measure(&dmax, &vmax);
    const double viol = std::max(dmax, vmax);
    if (opt.trace) TraceOuter(*opt.trace, outer, al, so, sum, dmax, vmax);
    sub.UpdateMultipliers(&al);
    if (polish.Due(viol)) {
      std::optional<OcpResult> rk = Polish(p, t, opt, z, al, viol, &polish, &inner_total);
      if (rk) {
        rk->summary.method = OcpMethod::kNewtonPolish;
        rk->summary.message = "augmented Lagrangian, polished by Newton on the KKT conditions";
        rk->summary.iterations += inner_total;
        rk->summary.outer_iterations = outer;
        rk->summary.solve_time_s = SteadySeconds() - t0;
        return std::move(*rk);
      }
    }
    const bool inner_converged = sum.termination_type == ceres::CONVERGENCE;
    const bool tight = so.gradient_tolerance <= opt.optimality_tolerance;
    inner_tol *= kInnerToleranceFactor;
    if (dmax <= opt.defect_tolerance && vmax <= opt.violation_tolerance && inner_converged &&
        tight) {
      converged = true;
      break;
    }
    const InfeasibilityRule rule = penalties.Update(dmax, vmax, inner_converged, &al);
    if (rule != InfeasibilityRule::kNone) {
      result.summary.infeasibility = rule;
      message = "constraint violation " + std::to_string(vmax) +
                (rule == InfeasibilityRule::kPersistsAtCap
                     ? " persists at the largest penalty"
                     : " persists over " + std::to_string(kPersistentRaises) +
                           " tenfold penalty raises");
      break;
    }
  }
  result.summary.iterations = inner_total;
  result.summary.outer_iterations = std::min(outer, opt.max_outer_iterations);
  result.summary.solve_time_s = SteadySeconds() - t0;
  if (converged) {
    result.summary.status = OcpStatus::kOptimal;
    result.summary.message = "augmented Lagrangian converged";
  } else if (result.summary.infeasibility != InfeasibilityRule::kNone) {
    result.summary.status = OcpStatus::kInfeasible;
    result.summary.message = message;
  } else {
    result.summary.status = OcpStatus::kFailed;
    result.summary.message = message.empty() ? "outer iteration limit reached" : message;
  }
  FinishSummary(p, z, &result.summary);
  result.lambda_defect = al.lambda_defect;
  result.lambda_hinge = al.lambda_hinge;
  return result;
}

AlState InitialState(const OcpProblem& p) {
  AlState al;
  al.mu_defect = kInitialDefectPenalty;
  al.mu_hinge = kInitialHingePenalty;
  al.hinges_per_node = internal::HingeLayout(p).per_node;
  al.lambda_defect.assign((p.nodes() - 1) * p.num_states(), 0.0);
  al.lambda_hinge.assign(p.nodes() * al.hinges_per_node, 0.0);
  return al;
}

void CheckOptions(const CeresOcpOptions& opt) {
  std::string err;
  if (!opt.IsValid(&err)) throw std::invalid_argument("Ceres solver options: " + err);
}

}  // namespace

bool CeresOcpOptions::IsValid(std::string* error) const {
  auto bad = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  if (!positive(defect_tolerance)) return bad("defect_tolerance must be positive and finite");
  if (!positive(violation_tolerance)) {
    return bad("violation_tolerance must be positive and finite");
  }
  if (!positive(optimality_tolerance)) {
    return bad("optimality_tolerance must be positive and finite");
  }
  if (max_outer_iterations < 1) return bad("max_outer_iterations must be at least 1");
  if (max_inner_iterations < 1) return bad("max_inner_iterations must be at least 1");
  return true;
}

OcpResult SolveWithCeres(const OcpProblem& p, const CeresOcpOptions& opt,
                         const std::vector<double>* warm) {
  CheckOptions(opt);
  std::vector<double> z0 = warm ? *warm : std::vector<double>(p.num_vars(), 0.0);
  AlState al = InitialState(p);
  return RunAugmentedLagrangian(p, internal::ScaledTranscription(p), opt, std::move(z0), &al);
}

OcpResult SolveWithCeres(const OcpProblem& p, const CeresOcpOptions& opt,
                         const OcpResult& prev) {
  CheckOptions(opt);
  AlState al = InitialState(p);
  if (prev.z.size() != static_cast<size_t>(p.num_vars()) ||
      prev.lambda_defect.size() != al.lambda_defect.size() ||
      prev.lambda_hinge.size() != al.lambda_hinge.size()) {
    return SolveWithCeres(p, opt);
  }
  const internal::ScaledTranscription t(p);
  double newton_time = 0;
  int newton_iterations = 0;
  if (opt.warm_newton) {
    OcpResult r = internal::SolveKktFrom(p, t, opt, prev);
    r.summary.method = OcpMethod::kWarmNewton;
    if (r.summary.status == OcpStatus::kOptimal) return r;
    newton_time = r.summary.solve_time_s;
    newton_iterations = r.summary.iterations;
  }
  al.lambda_defect = prev.lambda_defect;
  al.lambda_hinge = prev.lambda_hinge;
  al.mu_defect = kWarmPenalty;
  al.mu_hinge = kWarmPenalty;
  OcpResult r = RunAugmentedLagrangian(p, t, opt, prev.z, &al);
  r.summary.iterations += newton_iterations;
  r.summary.solve_time_s += newton_time;
  return r;
}

}  // namespace fowtccd
