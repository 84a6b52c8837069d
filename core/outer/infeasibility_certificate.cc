#include "core/outer/infeasibility_certificate.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace fowtccd {

namespace {

constexpr double kMargin = 1e-9;

}  // namespace

InfeasibilityCertificate CertifyInfeasible(const OcpProblem& p,
                                           const std::vector<double>& lambda_hat) {
  InfeasibilityCertificate cert;
  const int N = p.nodes(), n = p.num_states(), m = n + 2;
  if (lambda_hat.size() != static_cast<size_t>((N - 1) * n)) return cert;
  std::vector<RowMajorMatrix> M0(N - 1), M1(N - 1);
  std::vector<Eigen::VectorXd> c0(N - 1);
  for (int k = 0; k + 1 < N; ++k) p.DefectBlocks(k, &M0[k], &M1[k], &c0[k]);

  cert.lambda_defect = lambda_hat;
  auto lam = [&](int k) { return Eigen::Map<Eigen::VectorXd>(cert.lambda_defect.data() + k * n, n); };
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
    Eigen::VectorXd a = Eigen::VectorXd::Zero(m);
    if (k + 1 < N) a = M0[k].transpose() * lam(k);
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
        const bool wrong = (lo[i] == -inf && q(i) > 0) || (hi[i] == inf && q(i) < 0);
        if (wrong) zero.push_back(i), added = true;
      }
      if (!added) break;
    }
    if (!add_box_min(q)) return cert;
  }
  p.VariableBounds(0, lo.data(), hi.data());
  if (!add_box_min(M0[0].transpose() * lam(0))) return cert;
  for (int k = 0; k + 1 < N; ++k) {
    const Eigen::VectorXd t = lam(k).cwiseProduct(c0[k]);
    phi += t.sum();
    magnitude += t.cwiseAbs().sum();
  }
  cert.phi = phi;
  cert.magnitude = magnitude;
  cert.infeasible = std::isfinite(phi) && phi > kMargin * magnitude;
  return cert;
}

}  // namespace fowtccd
