#include "core/ocp/ceres_solver.h"

#include <ceres/ceres.h>

#include "core/ocp/internal/ceres_costs.h"
#include "core/ocp/internal/kkt_newton.h"

#include <chrono>
#include <cmath>
#include <memory>

namespace fowtccd {

using internal::AlState;
using internal::DefectCost;
using internal::NodeCost;

namespace {

using internal::SolveKktFrom;

// The augmented-Lagrangian loop from a start z and multiplier state al (both
// updated in place); t is p's scaled transcription.
OcpResult RunAugmentedLagrangian(const OcpProblem& p,
                                 const internal::ScaledTranscription& t,
                                 const CeresOcpOptions& opt,
                                 std::vector<double> z_start, AlState* al_state) {
  const auto t0 = std::chrono::steady_clock::now();
  const int N = p.nodes(), n = p.num_states(), nz = n + 2;
  AlState& al = *al_state;
  OcpResult result;
  result.summary.backend = "ceres";
  std::vector<double>& z = result.z;
  z = std::move(z_start);
  for (int i = 0; i < n; ++i) z[i] = 0;  // x_0 = 0

  const OcpOptions& o = p.options();
  const double ke = o.power_weight * o.gen_efficiency;
  const double om_ref = std::max(o.omega_max_radps, 1.0);
  // The shift keeps the power residual's argument positive with a margin of
  // 3x its largest value in the bounds (internal/ceres_costs.h).
  const double shift = o.torque_penalty > 0
                           ? 3 * ke * ke / (4 * o.torque_penalty) * om_ref * om_ref
                           : 3 * ke * o.torque_max_Nm * om_ref;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  std::vector<std::unique_ptr<DefectCost>> defects;
  std::vector<std::unique_ptr<NodeCost>> nodes;
  auto Z = [&](int k) { return z.data() + k * nz; };
  internal::AddNodeBlocks(t, z.data(), &problem);
  for (int k = 0; k + 1 < N; ++k) {
    defects.push_back(std::make_unique<DefectCost>(t, k, &al));
    problem.AddResidualBlock(defects.back().get(), nullptr, Z(k), Z(k + 1));
  }
  for (int k = 0; k < N; ++k) {
    nodes.push_back(std::make_unique<NodeCost>(p, t, k, &al, shift));
    problem.AddResidualBlock(nodes.back().get(), nullptr, Z(k));
  }

  ceres::Solver::Options so = internal::LevenbergMarquardtOptions();
  so.max_num_iterations = opt.max_inner_iterations;
  so.function_tolerance = 1e-15;
  so.parameter_tolerance = 1e-14;

  // Defects and hinge values at the current z, once per outer iteration:
  // their maxima decide convergence, and they update the multipliers.
  const int H = al.hinges_per_node;
  std::vector<double> c((N - 1) * n), g(N * H);
  auto measure = [&](double* dmax, double* vmax) {
    *dmax = 0, *vmax = 0;
    for (int k = 0; k + 1 < N; ++k) {
      const double* blocks[2] = {Z(k), Z(k + 1)};
      for (int i = 0; i < n; ++i) {
        c[k * n + i] = defects[k]->Raw(blocks, i);
        *dmax = std::max(*dmax, std::abs(c[k * n + i]));
      }
    }
    for (int k = 0; k < N; ++k) nodes[k]->Hinges(Z(k), g.data() + k * H);
    for (double v : g) *vmax = std::max(*vmax, v);
  };
  double prev_viol = 1e300;
  std::vector<double> raise_violations;  // max violation at each penalty raise
  int inner_total = 0, outer = 0;
  bool converged = false, infeasible = false, stalled_at_cap = false;
  std::string message;
  double inner_tol = opt.initial_inner_tolerance;
  double polish_at = opt.polish_start_violation;
  int polish_attempts = 0;
  for (outer = 1; outer <= opt.max_outer_iterations; ++outer) {
    ceres::Solver::Summary sum;
    so.gradient_tolerance = std::max(1e-14, inner_tol);
    ceres::Solve(so, &problem, &sum);
    inner_total += static_cast<int>(sum.iterations.size());
    if (sum.termination_type == ceres::FAILURE) {
      message = "Ceres inner solve failed: " + sum.message;
      break;
    }
    double dmax, vmax;
    measure(&dmax, &vmax);
    const double viol = std::max(dmax, vmax);
    if (opt.trace) {
      *opt.trace << "outer " << outer << ": penalties " << al.mu_defect << "/" << al.mu_hinge
                 << ", inner tolerance " << so.gradient_tolerance << ", "
                 << sum.iterations.size() << " LM iterations, max defect " << dmax
                 << ", max violation " << vmax << ", " << sum.total_time_in_seconds
                 << " s (linear solver " << sum.linear_solver_time_in_seconds
                 << " s, Jacobians " << sum.jacobian_evaluation_time_in_seconds << " s), "
                 << ceres::TerminationTypeToString(sum.termination_type) << "\n";
    }
    // Multiplier updates (first-order).
    for (size_t i = 0; i < c.size(); ++i) al.lambda_defect[i] += al.mu_defect * c[i];
    for (size_t i = 0; i < g.size(); ++i) {
      al.lambda_hinge[i] = std::max(0.0, al.lambda_hinge[i] + al.mu_hinge * g[i]);
    }
    if (opt.newton_polish && viol < polish_at &&
        polish_attempts < opt.max_polish_attempts) {
      ++polish_attempts;
      OcpResult start;
      start.z = z;
      start.lambda_defect = al.lambda_defect;
      start.lambda_hinge = al.lambda_hinge;
      bool cycled = false;
      OcpResult rk = SolveKktFrom(p, t, opt, start, &cycled);
      // After a cycling active-set sweep, wait for a 100x better start.
      polish_at = viol * (cycled ? std::min(opt.polish_violation_factor, 1e-2)
                                 : opt.polish_violation_factor);
      if (rk.summary.status == OcpStatus::kOptimal) {
        rk.summary.message = "augmented Lagrangian, polished by Newton on the KKT conditions";
        rk.summary.iterations += inner_total;
        rk.summary.outer_iterations = outer;
        rk.summary.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return rk;
      }
      inner_total += rk.summary.iterations;
      if (opt.trace) {
        *opt.trace << "  (" << rk.summary.message << "; augmented Lagrangian continues)\n";
      }
    }
    const bool inner_converged = sum.termination_type == ceres::CONVERGENCE;
    const bool tight = so.gradient_tolerance <= opt.optimality_tolerance;
    inner_tol *= opt.inner_tolerance_factor;
    if (dmax <= opt.defect_tolerance && vmax <= opt.violation_tolerance && inner_converged &&
        tight) {
      converged = true;
      break;
    }
    // Raise the penalties only when the inner solve converged, the violation
    // stopped falling fast, and it is already small; large penalties early
    // make the inner problems ill-conditioned (LM then suppresses exactly the
    // dynamically feasible directions).
    const bool at_cap = al.mu_defect >= opt.max_penalty && al.mu_hinge >= opt.max_penalty;
    const bool feasible = dmax <= opt.defect_tolerance && vmax <= opt.violation_tolerance;
    if (!feasible && viol > opt.penalty_raise_ratio * prev_viol) {
      if (at_cap) {
        if (stalled_at_cap && vmax > 1e3 * opt.violation_tolerance) {
          infeasible = true;
          message = "constraint violation " + std::to_string(vmax) +
                    " persists at the largest penalty";
          break;
        }
        stalled_at_cap = true;
      } else if (inner_converged) {
        // Infeasible when the violation persists over tenfold raises: at the
        // last raises it fell by less than persist_factor each time.
        raise_violations.push_back(vmax);
        const int r = static_cast<int>(raise_violations.size());
        bool persists = opt.persistent_raises > 0 && r > opt.persistent_raises &&
                        vmax > 1e3 * opt.violation_tolerance;
        for (int i = r - opt.persistent_raises; persists && i < r; ++i) {
          persists = raise_violations[i] > opt.persist_factor * raise_violations[i - 1];
        }
        if (persists) {
          infeasible = true;
          message = "constraint violation " + std::to_string(vmax) + " persists over " +
                    std::to_string(opt.persistent_raises) + " tenfold penalty raises";
          break;
        }
        al.mu_defect = std::min(opt.max_penalty, al.mu_defect * 10);
        al.mu_hinge = std::min(opt.max_penalty, al.mu_hinge * 10);
      }
    }
    prev_viol = viol;
  }
  result.summary.iterations = inner_total;
  result.summary.outer_iterations = std::min(outer, opt.max_outer_iterations);
  result.summary.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (converged) {
    result.summary.status = OcpStatus::kOptimal;
    result.summary.message = "augmented Lagrangian converged";
  } else if (infeasible) {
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

AlState InitialState(const OcpProblem& p, const CeresOcpOptions& opt) {
  AlState al;
  al.mu_defect = opt.initial_defect_penalty;
  al.mu_hinge = opt.initial_hinge_penalty;
  al.hinges_per_node = NodeCost::kSimpleHinges + p.num_outputs_bounded();
  al.lambda_defect.assign((p.nodes() - 1) * p.num_states(), 0.0);
  al.lambda_hinge.assign(p.nodes() * al.hinges_per_node, 0.0);
  return al;
}

}  // namespace

OcpResult SolveWithCeres(const OcpProblem& p, const CeresOcpOptions& opt,
                         const std::vector<double>* warm) {
  const int n = p.num_states(), nz = n + 2, N = p.nodes();
  // The divisor of N - 1 nearest the requested factor (2499 = 3 7^2 17).
  int f = 1;
  for (int d = 0; d <= opt.coarse_factor && f == 1; ++d) {
    for (int cand : {opt.coarse_factor - d, opt.coarse_factor + d}) {
      if (cand >= 2 && (N - 1) % cand == 0) {
        f = cand;
        break;
      }
    }
  }
  if (opt.coarse_factor <= 1) f = 1;
  std::vector<double> z0 = warm ? *warm : std::vector<double>(p.num_vars(), 0.0);
  AlState al = InitialState(p, opt);
  if (f <= 1 || (N - 1) % f != 0 || (N - 1) / f < opt.min_coarse_intervals) {
    return RunAugmentedLagrangian(p, internal::ScaledTranscription(p), opt, std::move(z0), &al);
  }
  // Mesh continuation: solve every f-th node first, then start the full mesh
  // from the interpolated solution and hinge multipliers. Defect multipliers
  // start from zero: transferring them (scaled by f, 1 or 1/f) was measured
  // slower.
  const OcpProblem coarse = p.Subsample(f);
  const int Nc = coarse.nodes();
  std::vector<double> zc(coarse.num_vars());
  for (int k = 0; k < Nc; ++k) {
    std::copy(z0.begin() + k * f * nz, z0.begin() + (k * f + 1) * nz, zc.begin() + k * nz);
  }
  AlState alc = InitialState(coarse, opt);
  const OcpResult rc = RunAugmentedLagrangian(
      coarse, internal::ScaledTranscription(coarse), opt, std::move(zc), &alc);
  if (rc.summary.status != OcpStatus::kOptimal) {
    // Fall back to the full mesh from the caller's start.
    OcpResult r = RunAugmentedLagrangian(p, internal::ScaledTranscription(p), opt,
                                         std::move(z0), &al);
    r.summary.iterations += rc.summary.iterations;
    r.summary.solve_time_s += rc.summary.solve_time_s;
    return r;
  }
  std::vector<double> z(p.num_vars());
  const int H = al.hinges_per_node;
  for (int k = 0; k < N; ++k) {
    const int kc = std::min(k / f, Nc - 2);
    const double t = double(k - kc * f) / f;
    for (int i = 0; i < nz; ++i) {
      z[k * nz + i] = (1 - t) * rc.z[kc * nz + i] + t * rc.z[(kc + 1) * nz + i];
    }
    for (int h = 0; h < H; ++h) {
      al.lambda_hinge[k * H + h] = (1 - t) * alc.lambda_hinge[kc * H + h] +
                                   t * alc.lambda_hinge[(kc + 1) * H + h];
    }
  }
  al.mu_defect = alc.mu_defect;
  al.mu_hinge = alc.mu_hinge;
  OcpResult r = RunAugmentedLagrangian(p, internal::ScaledTranscription(p), opt,
                                       std::move(z), &al);
  r.summary.iterations += rc.summary.iterations;
  r.summary.outer_iterations += rc.summary.outer_iterations;
  r.summary.solve_time_s += rc.summary.solve_time_s;
  return r;
}

OcpResult SolveWithCeres(const OcpProblem& p, const CeresOcpOptions& opt,
                         const OcpResult& prev) {
  AlState al = InitialState(p, opt);
  if (prev.z.size() != static_cast<size_t>(p.num_vars()) ||
      prev.lambda_defect.size() != al.lambda_defect.size() ||
      prev.lambda_hinge.size() != al.lambda_hinge.size()) {
    return SolveWithCeres(p, opt);
  }
  const internal::ScaledTranscription t(p);
  double newton_time = 0;
  int newton_iterations = 0;
  if (opt.warm_newton) {
    OcpResult r = SolveKktFrom(p, t, opt, prev);
    if (r.summary.status == OcpStatus::kOptimal) return r;
    newton_time = r.summary.solve_time_s;
    newton_iterations = r.summary.iterations;
  }
  al.lambda_defect = prev.lambda_defect;
  al.lambda_hinge = prev.lambda_hinge;
  // Penalties restart moderate: the previous solve ended at the cap, and a
  // large penalty from the first inner solve makes LM crawl (measured: the
  // cap 1e6 took 12x the iterations of 1e3).
  al.mu_defect = opt.warm_penalty;
  al.mu_hinge = opt.warm_penalty;
  OcpResult r = RunAugmentedLagrangian(p, t, opt, prev.z, &al);
  r.summary.iterations += newton_iterations;
  r.summary.solve_time_s += newton_time;
  return r;
}

}  // namespace fowtccd
