#include "core/ocp/infeasibility_certificate.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "core/ocp/internal/hinge_layout.h"
#include "core/ocp/internal/scaled_transcription.h"

namespace fowtccd {

namespace {

constexpr double kMargin = 1e-9;

// The defect c_k = M0 z_k + M1 z_{k+1} + c0 as a Ceres residual.
class DefectResidual : public ceres::CostFunction {
 public:
  DefectResidual(const internal::ScaledTranscription& t, int k) : t_(t), k_(k) {
    set_num_residuals(t.n);
    mutable_parameter_block_sizes()->assign({t.nz, t.nz});
  }
  bool Evaluate(const double* const* z, double* r,
                double** jac) const override {
    Eigen::Map<Eigen::VectorXd> c(r, t_.n);
    c = t_.M0[k_] * Eigen::Map<const Eigen::VectorXd>(z[0], t_.nz) +
        t_.M1[k_] * Eigen::Map<const Eigen::VectorXd>(z[1], t_.nz) + t_.c0[k_];
    if (jac) {
      if (jac[0]) Eigen::Map<RowMajorMatrix>(jac[0], t_.n, t_.nz) = t_.M0[k_];
      if (jac[1]) Eigen::Map<RowMajorMatrix>(jac[1], t_.n, t_.nz) = t_.M1[k_];
    }
    return true;
  }

 private:
  const internal::ScaledTranscription& t_;
  int k_;
  double s_ = 1;
};

// The output-bound violations max(0, g_{j,k}(z_k)) of node k.
class OutputViolation : public ceres::CostFunction {
 public:
  OutputViolation(const internal::ScaledTranscription& t, int k, double s)
      : t_(t), k_(k), s_(s) {
    set_num_residuals(t.nb);
    mutable_parameter_block_sizes()->assign({t.nz});
  }
  bool Evaluate(const double* const* z, double* r,
                double** jac) const override {
    for (int j = 0; j < t_.nb; ++j) {
      const double g = t_.OutputBound(k_, j, z[0]);
      r[j] = s_ * std::max(0.0, g);
      if (jac && jac[0]) {
        for (int i = 0; i < t_.nz; ++i)
          jac[0][j * t_.nz + i] = g > 0 ? s_ * t_.G[k_](j, i) : 0.0;
      }
    }
    return true;
  }

 private:
  const internal::ScaledTranscription& t_;
  int k_;
  double s_ = 1;
};

// The distances s (z_k - proj_{B_k} z_k) of node k's variables from their
// bounds (node 0's fixed states excluded).
class BoundViolation : public ceres::CostFunction {
 public:
  BoundViolation(const internal::ScaledTranscription& t, int k, double s)
      : t_(t), k_(k), s_(s) {
    set_num_residuals(t.nz);
    mutable_parameter_block_sizes()->assign({t.nz});
  }
  bool Evaluate(const double* const* z, double* r,
                double** jac) const override {
    for (int i = 0; i < t_.nz; ++i) {
      const bool fixed = k_ == 0 && i < t_.n;
      const double p = std::min(t_.hi[k_](i), std::max(t_.lo[k_](i), z[0][i]));
      const bool out = !fixed && p != z[0][i];
      r[i] = out ? s_ * (z[0][i] - p) : 0.0;
      if (jac && jac[0]) {
        for (int l = 0; l < t_.nz; ++l)
          jac[0][i * t_.nz + l] = (out && l == i) ? s_ : 0.0;
      }
    }
    return true;
  }

 private:
  const internal::ScaledTranscription& t_;
  int k_;
  double s_;
};

}  // namespace

std::vector<double> OutputBoundMultipliers(
    const OcpProblem& p, const std::vector<double>& lambda_hinge) {
  const internal::HingeLayout hl(p);
  const int N = p.nodes(), nb = hl.outputs;
  if (lambda_hinge.size() != static_cast<size_t>(N * hl.per_node)) return {};
  std::vector<double> nu(N * nb, 0.0);
  for (int k = 0; k < N; ++k) {
    if (!p.StateBoundsAt(k)) continue;
    for (int j = 0; j < nb; ++j)
      nu[k * nb + j] = lambda_hinge[hl.At(k, hl.Output(j))];
  }
  return nu;
}

InfeasibilityCertificate CertifyInfeasible(
    const OcpProblem& p, const std::vector<double>& lambda_hat,
    const std::vector<double>& nu_hat) {
  InfeasibilityCertificate cert;
  const int N = p.nodes(), n = p.num_states(), m = n + 2,
            nb = p.num_outputs_bounded();
  if (lambda_hat.size() != static_cast<size_t>((N - 1) * n)) return cert;
  if (!nu_hat.empty() && nu_hat.size() != static_cast<size_t>(N * nb))
    return cert;
  // nu >= 0 on the output bounds of the nodes where they hold, 0 elsewhere.
  cert.nu_output.assign(N * nb, 0.0);
  std::vector<Eigen::RowVectorXd> G(N * nb);
  std::vector<double> g0(N * nb, 0.0);
  for (int k = 0; k < N && !nu_hat.empty(); ++k) {
    if (!p.StateBoundsAt(k)) continue;
    for (int j = 0; j < nb; ++j) {
      const double v = nu_hat[k * nb + j];
      if (!(v > 0) || !std::isfinite(v)) continue;
      cert.nu_output[k * nb + j] = v;
      p.ScaledOutputBound(j, k, &G[k * nb + j], &g0[k * nb + j]);
    }
  }
  // sum_j nu_{j,k} row_{j,k}^T, the output bounds' part of q_k.
  auto output_q = [&](int k) {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(m);
    for (int j = 0; j < nb; ++j) {
      const double v = cert.nu_output[k * nb + j];
      if (v > 0) r += v * G[k * nb + j].transpose();
    }
    return r;
  };
  std::vector<RowMajorMatrix> M0(N - 1), M1(N - 1);
  std::vector<Eigen::VectorXd> c0(N - 1);
  for (int k = 0; k + 1 < N; ++k) p.DefectBlocks(k, &M0[k], &M1[k], &c0[k]);

  cert.lambda_defect = lambda_hat;
  auto lam = [&](int k) {
    return Eigen::Map<Eigen::VectorXd>(cert.lambda_defect.data() + k * n, n);
  };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> lo(m), hi(m);
  double phi = 0, magnitude = 0;
  // Adds min_{z in [lo, hi]} q^T z; false if it is -infinity.
  auto add_box_min = [&](const Eigen::VectorXd& q) {
    for (int i = 0; i < m; ++i) {
      if (q(i) == 0) continue;
      const double bound = q(i) > 0 ? lo[i] : hi[i];
      if (!std::isfinite(bound)) return false;
      phi += q(i) * bound;
      magnitude += std::abs(q(i) * bound);
    }
    return true;
  };

  for (int k = N - 1; k >= 1; --k) {
    p.VariableBounds(k, lo.data(), hi.data());
    Eigen::VectorXd a = output_q(k);
    if (k + 1 < N) a += M0[k].transpose() * lam(k);
    const Eigen::MatrixXd P = M1[k - 1].transpose();  // m x n
    // The state components that must vanish: unbounded on both sides, then
    // one-sided ones found with the wrong sign.
    std::vector<int> zero;
    for (int i = 0; i < n; ++i) {
      if (lo[i] == -inf && hi[i] == inf) zero.push_back(i);
    }
    Eigen::VectorXd q;
    for (int round = 0; round <= n; ++round) {
      if (!zero.empty()) {
        Eigen::MatrixXd PE(zero.size(), n);
        Eigen::VectorXd r(zero.size());
        const Eigen::VectorXd q0 = a + P * lam(k - 1);
        for (size_t e = 0; e < zero.size(); ++e) {
          PE.row(e) = P.row(zero[e]);
          r(e) = -q0(zero[e]);
        }
        const Eigen::VectorXd y = (PE * PE.transpose()).ldlt().solve(r);
        lam(k - 1) += PE.transpose() * y;
      }
      q = a + P * lam(k - 1);
      for (int i : zero) q(i) = 0;  // zero by construction, up to rounding
      bool added = false;
      for (int i = 0; i < n; ++i) {
        const bool wrong =
            (lo[i] == -inf && q(i) > 0) || (hi[i] == inf && q(i) < 0);
        if (wrong) zero.push_back(i), added = true;
      }
      if (!added) break;
    }
    if (!add_box_min(q)) return cert;
  }
  p.VariableBounds(0, lo.data(), hi.data());
  if (!add_box_min(M0[0].transpose() * lam(0) + output_q(0))) return cert;
  for (int k = 0; k + 1 < N; ++k) {
    const Eigen::VectorXd t = lam(k).cwiseProduct(c0[k]);
    phi += t.sum();
    magnitude += t.cwiseAbs().sum();
  }
  for (int i = 0; i < N * nb; ++i) {
    phi += cert.nu_output[i] * g0[i];
    magnitude += std::abs(cert.nu_output[i] * g0[i]);
  }
  cert.phi = phi;
  cert.magnitude = magnitude;
  cert.infeasible = std::isfinite(phi) && phi > kMargin * magnitude;
  return cert;
}

namespace {

// Checks the certificate of the current point every kCheckEvery iterations
// and ends the minimization once it holds.
class CheckCertificate : public ceres::IterationCallback {
 public:
  CheckCertificate(const OcpProblem& p, const internal::ScaledTranscription& t,
                   const std::vector<double>& z, double weight,
                   InfeasibilityCertificate* cert)
      : p_(p), t_(t), z_(z), weight_(weight), cert_(cert) {}
  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& s) override {
    // V = 0 to rounding: a feasible point, no certificate to find.
    if (s.cost < kFeasibleCost) return ceres::SOLVER_ABORT;
    if (s.iteration == 0 || s.iteration % kCheckEvery != 0)
      return ceres::SOLVER_CONTINUE;
    *cert_ = Check();
    return cert_->infeasible ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                             : ceres::SOLVER_CONTINUE;
  }
  // The certificate from lambda = c(z), nu = w max(0, g(z)).
  InfeasibilityCertificate Check() const {
    const int N = t_.N, n = t_.n, m = t_.nz, nb = t_.nb;
    std::vector<double> lambda((N - 1) * n), nu(N * nb, 0.0);
    for (int k = 0; k + 1 < N; ++k)
      p_.Defect(z_.data(), k, lambda.data() + k * n);
    for (int k = 0; k < N; ++k) {
      if (!p_.StateBoundsAt(k)) continue;
      for (int j = 0; j < nb; ++j) {
        nu[k * nb + j] =
            weight_ * std::max(0.0, t_.OutputBound(k, j, z_.data() + k * m));
      }
    }
    return CertifyInfeasible(p_, lambda, nu);
  }
  static constexpr int kCheckEvery = 10;
  static constexpr double kFeasibleCost = 1e-20;

 private:
  const OcpProblem& p_;
  const internal::ScaledTranscription& t_;
  const std::vector<double>& z_;
  double weight_;
  InfeasibilityCertificate* cert_;
};

}  // namespace

InfeasibilityCertificate CertifyByLeastViolation(
    const OcpProblem& p, const std::vector<double>& z_start, int max_iterations,
    int* iterations, std::vector<double>* z_end) {
  constexpr double kWeight = 1;
  InfeasibilityCertificate cert;
  if (iterations) *iterations = 0;
  const internal::ScaledTranscription t(p);
  const int N = t.N, n = t.n, m = t.nz, nb = t.nb;
  if (z_start.size() != static_cast<size_t>(N * m)) return cert;
  std::vector<double> z = z_start;
  for (int i = 0; i < n; ++i) z[i] = 0;
  const double sw = std::sqrt(kWeight);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  internal::AddNodeBlocks(t, z.data(), &problem);
  for (int k = 0; k + 1 < N; ++k) {
    problem.AddResidualBlock(new DefectResidual(t, k), nullptr,
                             z.data() + k * m, z.data() + (k + 1) * m);
  }
  for (int k = 0; k < N; ++k) {
    double* zk = z.data() + k * m;
    if (nb > 0 && p.StateBoundsAt(k)) {
      problem.AddResidualBlock(new OutputViolation(t, k, sw), nullptr, zk);
    }
    problem.AddResidualBlock(new BoundViolation(t, k, sw), nullptr, zk);
  }
  CheckCertificate check(p, t, z, kWeight, &cert);
  ceres::Solver::Options so = internal::LevenbergMarquardtOptions();
  so.max_num_iterations = max_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.max_trust_region_radius = 1e8;  // keeps the LM damping off zero: V is flat
                                     // along the dynamics' free directions
  so.update_state_every_iteration = true;
  so.callbacks.push_back(&check);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (iterations) *iterations = static_cast<int>(summary.iterations.size());
  if (!cert.infeasible) cert = check.Check();
  if (z_end) *z_end = std::move(z);
  return cert;
}

}  // namespace fowtccd
