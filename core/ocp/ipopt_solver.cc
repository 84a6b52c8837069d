#include "core/ocp/ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>

#include "core/ocp/internal/node_objective.h"
#include "core/util/clock.h"

namespace fowtccd {

namespace {

using Ipopt::Index;
using Ipopt::Number;

class OcpTnlp : public Ipopt::TNLP {
 public:
  OcpTnlp(const OcpProblem& p, const std::vector<double>* warm)
      : p_(p), warm_(warm), n_(p.num_states()), nz_(n_ + 2), N_(p.nodes()),
        nb_(p.num_outputs_bounded()) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = N_ * nz_;
    m = (N_ - 1) * (n_ + nb_);
    nnz_jac = (N_ - 1) * n_ * 2 * nz_ + (N_ - 1) * nb_ * nz_;
    nnz_h = N_ * 4;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl,
                       Number* gu) override {
    for (int k = 0; k < N_; ++k) p_.VariableBounds(k, xl + k * nz_, xu + k * nz_);
    for (int i = 0; i < n; ++i) {
      if (std::isinf(xl[i])) xl[i] = -2e19;
      if (std::isinf(xu[i])) xu[i] = 2e19;
    }
    int r = 0;
    for (int k = 0; k + 1 < N_; ++k) {
      for (int i = 0; i < n_; ++i, ++r) gl[r] = gu[r] = 0;
    }
    for (int k = 1; k < N_; ++k) {
      for (int j = 0; j < nb_; ++j, ++r) {
        gl[r] = -2e19;
        gu[r] = p_.StateBoundsAt(k) ? p_.output_bounds()[j].max / p_.bound_scale(j) : 2e19;
      }
    }
    (void)m;
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*,
                          Index, bool, Number*) override {
    if (!init_x) return true;
    for (int i = 0; i < n; ++i) x[i] = warm_ ? (*warm_)[i] : 0.0;
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = p_.Objective(x) / p_.horizon();
    return true;
  }

  bool eval_grad_f(Index n, const Number* z, bool, Number* g) override {
    const double tf = p_.horizon();
    for (int i = 0; i < n; ++i) g[i] = 0;
    for (int k = 0; k < N_; ++k) {
      internal::NodeObjective(p_, k, p_.Weight(k) / tf).AddGradient(z + k * nz_, g + k * nz_);
    }
    return true;
  }

  bool eval_g(Index, const Number* z, bool, Index, Number* g) override {
    int r = 0;
    for (int k = 0; k + 1 < N_; ++k, r += n_) p_.Defect(z, k, g + r);
    Eigen::VectorXd x;
    Eigen::Vector2d v;
    for (int k = 1; k < N_; ++k) {
      p_.Unscale(z, k, &x, &v);
      for (int j = 0; j < nb_; ++j, ++r) {
        g[r] = p_.Output(j, k, x, v) / p_.bound_scale(j);
      }
    }
    return true;
  }

  bool eval_jac_g(Index, const Number*, bool, Index, Index nele_jac, Index* irow,
                  Index* jcol, Number* val) override {
    if (irow) return FillJacobian(irow, jcol, nullptr);
    // The Jacobian is constant (affine defects, linear output rows): its
    // values are computed at the first request only.
    if (jacobian_.empty()) {
      jacobian_.resize(nele_jac);
      FillJacobian(nullptr, nullptr, jacobian_.data());
    }
    std::copy(jacobian_.begin(), jacobian_.end(), val);
    return true;
  }

  // The structure (irow, jcol) or the values (val) of the constraint
  // Jacobian: the defects' affine blocks and the scaled output rows.
  bool FillJacobian(Index* irow, Index* jcol, Number* val) const {
    RowMajorMatrix M[2];
    Eigen::VectorXd c0;
    Eigen::RowVectorXd row;
    double g0;
    int e = 0;
    for (int k = 0; k + 1 < N_; ++k) {
      if (!irow) p_.DefectBlocks(k, &M[0], &M[1], &c0);
      for (int i = 0; i < n_; ++i) {
        for (int side = 0; side < 2; ++side) {
          for (int c = 0; c < nz_; ++c, ++e) {
            if (irow) {
              irow[e] = k * n_ + i;
              jcol[e] = (k + side) * nz_ + c;
            } else {
              val[e] = M[side](i, c);
            }
          }
        }
      }
    }
    const int base = (N_ - 1) * n_;
    for (int k = 1; k < N_; ++k) {
      for (int j = 0; j < nb_; ++j) {
        if (!irow) p_.ScaledOutputBound(j, k, &row, &g0);
        for (int c = 0; c < nz_; ++c, ++e) {
          if (irow) {
            irow[e] = base + (k - 1) * nb_ + j;
            jcol[e] = k * nz_ + c;
          } else {
            val[e] = row(c);
          }
        }
      }
    }
    return true;
  }

  bool eval_h(Index, const Number*, bool, Number obj_factor, Index, const Number*,
              bool, Index, Index* irow, Index* jcol, Number* val) override {
    const double tf = p_.horizon();
    int e = 0;
    for (int k = 0; k < N_; ++k) {
      const int b = k * nz_;
      const internal::NodeObjective f(p_, k, obj_factor * p_.Weight(k) / tf);
      if (irow) {
        irow[e] = b + f.i_tau, jcol[e++] = b + f.i_tau;
        irow[e] = b + f.i_beta, jcol[e++] = b + f.i_beta;
        irow[e] = b + f.i_theta, jcol[e++] = b + f.i_theta;
        irow[e] = b + f.i_tau, jcol[e++] = b + f.i_omega;  // i_tau > i_omega: lower triangle
        continue;
      }
      val[e++] = f.HessianTauTau();
      val[e++] = f.HessianBetaBeta();
      val[e++] = f.HessianThetaTheta();
      val[e++] = f.HessianTauOmega();
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x,
                         const Number*, const Number*, Index, const Number*,
                         const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    z_.assign(x, x + n);
  }

  Ipopt::SolverReturn status_ = Ipopt::UNASSIGNED;
  std::vector<double> z_;

 private:
  const OcpProblem& p_;
  const std::vector<double>* warm_;
  const int n_, nz_, N_, nb_;
  std::vector<double> jacobian_;  // constant values, once computed
};

}  // namespace

OcpResult SolveWithIpopt(const OcpProblem& problem, const IpoptOptions& opt,
                         const std::vector<double>* warm) {
  const double t0 = SteadySeconds();
  Ipopt::SmartPtr<OcpTnlp> nlp = new OcpTnlp(problem, warm);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", opt.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", opt.constraint_tolerance);
  app->Options()->SetIntegerValue("max_iter", opt.max_iterations);
  app->Options()->SetIntegerValue("print_level", opt.print_level);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  // The variables and constraints are already scaled to order one; Ipopt's
  // gradient-based rescaling would loosen the constraint tolerance.
  app->Options()->SetStringValue("nlp_scaling_method", "none");
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  OcpResult r;
  r.summary.backend = "ipopt";
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    r.summary.message = "Ipopt failed to initialize";
    return r;
  }
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
  r.summary.solve_time_s =
      (SteadySeconds() - t0);
  if (Ipopt::IsValid(app->Statistics())) {
    r.summary.iterations = app->Statistics()->IterationCount();
  }
  r.z = nlp->z_;
  r.summary.method = OcpMethod::kInteriorPoint;
  if (r.z.empty()) r.z.assign(problem.num_vars(), 0.0);
  switch (st) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      r.summary.status = OcpStatus::kOptimal;
      r.summary.message = st == Ipopt::Solve_Succeeded ? "Ipopt: optimal"
                                                       : "Ipopt: acceptable level";
      break;
    case Ipopt::Infeasible_Problem_Detected:
      r.summary.status = OcpStatus::kInfeasible;
      r.summary.infeasibility = InfeasibilityRule::kLocalInfeasibility;
      r.summary.message = "Ipopt: converged to a point of local infeasibility";
      break;
    default:
      r.summary.status = OcpStatus::kFailed;
      r.summary.message = "Ipopt: return status " + std::to_string(static_cast<int>(st));
  }
  FinishSummary(problem, r.z, &r.summary);
  return r;
}

}  // namespace fowtccd
