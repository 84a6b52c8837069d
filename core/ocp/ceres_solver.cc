#include "core/ocp/ceres_solver.h"

#include <ceres/ceres.h>

#include "core/ocp/internal/ceres_costs.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <memory>

namespace fowtccd {

using internal::AlState;
using internal::DefectCost;
using internal::NodeCost;


OcpResult SolveWithCeres(const OcpProblem& p, const CeresOcpOptions& opt,
                         const std::vector<double>* warm) {
  const auto t0 = std::chrono::steady_clock::now();
  const int N = p.nodes(), n = p.num_states(), nz = n + 2, nb = p.num_outputs_bounded();
  OcpResult result;
  result.summary.backend = "ceres";
  std::vector<double>& z = result.z;
  z.assign(p.num_vars(), 0.0);
  if (warm) z = *warm;
  for (int i = 0; i < n; ++i) z[i] = 0;  // x_0 = 0

  AlState al;
  al.mu_defect = opt.initial_defect_penalty;
  al.mu_hinge = opt.initial_hinge_penalty;
  al.hinges_per_node = 7 + nb;
  al.lambda_defect.assign((N - 1) * n, 0.0);
  al.lambda_hinge.assign(N * al.hinges_per_node, 0.0);

  const OcpOptions& o = p.options();
  const double shift = 3 * o.power_weight * o.gen_efficiency * o.torque_max_Nm *
                       std::max(o.omega_max_radps, 1.0);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  std::vector<std::unique_ptr<DefectCost>> defects;
  std::vector<std::unique_ptr<NodeCost>> nodes;
  auto X = [&](int k) { return z.data() + k * nz; };
  auto U = [&](int k) { return z.data() + k * nz + n; };
  for (int k = 0; k < N; ++k) {
    problem.AddParameterBlock(X(k), n);
    problem.AddParameterBlock(U(k), 2);
  }
  problem.SetParameterBlockConstant(X(0));
  for (int k = 0; k + 1 < N; ++k) {
    defects.push_back(std::make_unique<DefectCost>(p, k, &al));
    problem.AddResidualBlock(defects.back().get(), nullptr, X(k), U(k), X(k + 1), U(k + 1));
  }
  for (int k = 0; k < N; ++k) {
    nodes.push_back(std::make_unique<NodeCost>(p, k, &al, shift));
    problem.AddResidualBlock(nodes.back().get(), nullptr, X(k), U(k));
  }

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  so.num_threads = 1;
  so.use_nonmonotonic_steps = true;
  so.max_num_iterations = opt.max_inner_iterations;
  so.function_tolerance = 1e-15;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;

  auto measure = [&](double* dmax, double* vmax) {
    *dmax = 0, *vmax = 0;
    std::vector<double> g(al.hinges_per_node);
    for (int k = 0; k + 1 < N; ++k) {
      const double* blocks[4] = {X(k), U(k), X(k + 1), U(k + 1)};
      for (int i = 0; i < n; ++i) *dmax = std::max(*dmax, std::abs(defects[k]->Raw(blocks, i)));
    }
    for (int k = 0; k < N; ++k) {
      nodes[k]->Hinges(X(k), U(k), g.data());
      for (double v : g) *vmax = std::max(*vmax, v);
    }
  };
  double prev_viol = 1e300;
  int inner_total = 0, outer = 0;
  bool converged = false, infeasible = false, stalled_at_cap = false;
  std::string message;
  for (outer = 1; outer <= opt.max_outer_iterations; ++outer) {
    ceres::Solver::Summary sum;
    ceres::Solve(so, &problem, &sum);
    inner_total += static_cast<int>(sum.iterations.size());
    if (sum.termination_type == ceres::FAILURE) {
      message = "Ceres inner solve failed: " + sum.message;
      break;
    }
    double dmax, vmax;
    measure(&dmax, &vmax);
    const double viol = std::max(dmax, vmax);
    if (std::getenv("FOWTCCD_DEBUG_AL")) {
      std::fprintf(stderr, "%s | pre %.4f min %.4f lin %.4f eval %.4f jac %.4f total %.4f\n",
                   sum.message.c_str(), sum.preprocessor_time_in_seconds,
                   sum.minimizer_time_in_seconds, sum.linear_solver_time_in_seconds,
                   sum.residual_evaluation_time_in_seconds,
                   sum.jacobian_evaluation_time_in_seconds, sum.total_time_in_seconds);
      std::fprintf(stderr, "outer %d inner %zu term %d cost %.12g dmax %.3g vmax %.3g mu %.3g/%.3g obj %.12g\n",
                   outer, sum.iterations.size(), int(sum.termination_type), sum.final_cost,
                   dmax, vmax, al.mu_defect, al.mu_hinge, p.Objective(z.data()));
    }
    // Multiplier updates (first-order).
    for (int k = 0; k + 1 < N; ++k) {
      const double* blocks[4] = {X(k), U(k), X(k + 1), U(k + 1)};
      for (int i = 0; i < n; ++i) {
        al.lambda_defect[k * n + i] += al.mu_defect * defects[k]->Raw(blocks, i);
      }
    }
    std::vector<double> g(al.hinges_per_node);
    for (int k = 0; k < N; ++k) {
      nodes[k]->Hinges(X(k), U(k), g.data());
      for (int h = 0; h < al.hinges_per_node; ++h) {
        double& l = al.lambda_hinge[k * al.hinges_per_node + h];
        l = std::max(0.0, l + al.mu_hinge * g[h]);
      }
    }
    if (dmax <= opt.defect_tolerance && vmax <= opt.violation_tolerance &&
        sum.termination_type == ceres::CONVERGENCE) {
      converged = true;
      break;
    }
    // Raise the penalties only when the inner solve converged, the violation
    // stopped falling fast, and it is already small; large penalties early
    // make the inner problems ill-conditioned (LM then suppresses exactly the
    // dynamically feasible directions).
    const bool at_cap = al.mu_defect >= opt.max_penalty && al.mu_hinge >= opt.max_penalty;
    if (viol > 0.25 * prev_viol) {
      if (at_cap) {
        if (stalled_at_cap && vmax > 1e3 * opt.violation_tolerance) {
          infeasible = true;
          message = "constraint violation " + std::to_string(vmax) +
                    " persists at the largest penalty";
          break;
        }
        stalled_at_cap = true;
      } else if (sum.termination_type == ceres::CONVERGENCE) {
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
  return result;
}

}  // namespace fowtccd
