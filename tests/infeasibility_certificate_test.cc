// The least-violation certificate of core/ocp/infeasibility_certificate.h on
// small ROM problems, against dense computations that share nothing with
// its banded Newton method: V and its gradient from the OcpProblem's own
// defect, output-bound and bound functions, and the least violation V* by
// accelerated gradient descent on V.
#include "core/ocp/infeasibility_certificate.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/lpv/lpv_model.h"
#include "core/lpv/plant_grid.h"
#include "core/ocp/ceres_solver.h"
#include "core/wind/turbulence.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

const LpvModel& RomLpv() { return testing::NominalRomLpv(); }

// Wind case `index` (1-based) on `nodes` nodes over `horizon_s`.
WindOnMesh Wind(int index, int nodes, double horizon_s) {
  const WindSeries w =
      GenerateRotorEffectiveWind(WindCaseOptions(testing::DefaultConfig(), index));
  return ResampleWind(w, nodes, horizon_s, w.t_s.front());
}

// V(z) = 1/2 |c|^2 + 1/2 |max(0, g)|^2 + 1/2 |z - P_B z|^2 and its gradient,
// node 0's states held (their gradient entries 0), by the dense Jacobian.
struct DenseViolation {
  explicit DenseViolation(const OcpProblem& p) : p(p) {
    const int N = p.nodes(), n = p.num_states(), m = n + 2, nb = p.num_outputs_bounded();
    J.setZero((N - 1) * n, N * m);
    c0.setZero((N - 1) * n);
    for (int k = 0; k + 1 < N; ++k) {
      RowMajorMatrix M0, M1;
      Eigen::VectorXd c;
      p.DefectBlocks(k, &M0, &M1, &c);
      J.block(k * n, k * m, n, m) = M0;
      J.block(k * n, (k + 1) * m, n, m) = M1;
      c0.segment(k * n, n) = c;
    }
    for (int k = 0; k < N; ++k) {
      if (!p.StateBoundsAt(k)) continue;
      for (int j = 0; j < nb; ++j) {
        Eigen::RowVectorXd row;
        double g0 = 0;
        p.ScaledOutputBound(j, k, &row, &g0);
        Eigen::RowVectorXd full = Eigen::RowVectorXd::Zero(N * m);
        full.segment(k * m, m) = row;
        G.conservativeResize(G.rows() + 1, N * m);
        G.row(G.rows() - 1) = full;
        gy.conservativeResize(gy.size() + 1);
        gy(gy.size() - 1) = g0;
        nu_index.push_back(k * nb + j);
      }
    }
    lo.resize(N * m), hi.resize(N * m);
    for (int k = 0; k < N; ++k) p.VariableBounds(k, lo.data() + k * m, hi.data() + k * m);
    for (int i = 0; i < n; ++i) lo(i) = -1e300, hi(i) = 1e300;  // held, not bounded
  }
  double Value(const Eigen::VectorXd& z, Eigen::VectorXd* grad = nullptr) const {
    const Eigen::VectorXd c = J * z + c0;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(0);
    if (G.rows() > 0) g = (G * z + gy).cwiseMax(0.0);
    Eigen::VectorXd e = z - z.cwiseMax(lo).cwiseMin(hi);
    if (grad) {
      *grad = J.transpose() * c + e;
      if (G.rows() > 0) *grad += G.transpose() * g;
      grad->head(p.num_states()).setZero();
    }
    return 0.5 * (c.squaredNorm() + g.squaredNorm() + e.squaredNorm());
  }
  // The least violation V*, by Nesterov's accelerated gradient from z = 0.
  double Minimum(int iterations) const {
    const int dim = static_cast<int>(J.cols());
    double L = 1;  // a Lipschitz constant of grad V: |J|^2 + |G|^2 + 1
    L += Eigen::MatrixXd(J.transpose() * J).selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff();
    if (G.rows() > 0) L += (G * G.transpose()).eigenvalues().real().maxCoeff();
    Eigen::VectorXd z = Eigen::VectorXd::Zero(dim), y = z, grad;
    double best = Value(z);
    for (int it = 1; it <= iterations; ++it) {
      Value(y, &grad);
      const Eigen::VectorXd next = y - grad / L;
      y = next + (it - 1.0) / (it + 2.0) * (next - z);
      z = next;
      best = std::min(best, Value(z));
    }
    return best;
  }
  const OcpProblem& p;
  Eigen::MatrixXd J, G;
  Eigen::VectorXd c0, gy, lo, hi;
  std::vector<int> nu_index;
};

// A speed bound of 0.4 rad/s from the first node, far below the operating
// speed (~0.79 rad/s at 16 m/s): infeasible.
OcpProblem ImpossibleSpeedBound(int nodes, double horizon_s) {
  OcpOptions oo = OcpOptionsFromConfig(testing::DefaultConfig(), std::nullopt, 0.4);
  oo.bounds_start_s = 0;
  return OcpProblem(RomLpv(), Wind(7, nodes, horizon_s), oo);
}

// On a 41-node problem: the certificate holds from z = 0; its point is no
// better than the dense least violation V* (nothing is) and the certificate
// obeys weak duality for the least-violation problem,
//   D(lambda, nu) = Phi - 1/2 (|lambda|^2 + |nu|^2 + |J^T lambda + G^T nu|^2)
//                <= V*,
// with Phi > 0.
TEST(LeastViolation, CertifiesAnInfeasibleProblemAgainstADenseMinimum) {
  const OcpProblem p = ImpossibleSpeedBound(41, 10.0);
  const DenseViolation dense(p);
  const double v_star = dense.Minimum(200000);
  ASSERT_GT(v_star, 1e-6);
  int iterations = -1;
  std::vector<double> z_end;
  const InfeasibilityCertificate cert = CertifyByLeastViolation(
      p, std::vector<double>(p.num_vars(), 0.0), {}, 200, &iterations, &z_end);
  ASSERT_TRUE(cert.infeasible) << "Phi " << cert.phi << ", magnitude " << cert.magnitude;
  EXPECT_GT(iterations, 0);
  ASSERT_EQ(z_end.size(), static_cast<size_t>(p.num_vars()));
  const double v_end = dense.Value(Eigen::Map<const Eigen::VectorXd>(z_end.data(), z_end.size()));
  EXPECT_GE(v_end, v_star * (1 - 1e-6));
  EXPECT_LE(v_end, 1.5 * v_star) << "V* " << v_star;
  const Eigen::VectorXd lambda =
      Eigen::Map<const Eigen::VectorXd>(cert.lambda_defect.data(), cert.lambda_defect.size());
  Eigen::VectorXd nu(dense.nu_index.size());
  for (size_t i = 0; i < dense.nu_index.size(); ++i) nu(i) = cert.nu_output[dense.nu_index[i]];
  Eigen::VectorXd q = dense.J.transpose() * lambda;
  if (nu.size() > 0) q += dense.G.transpose() * nu;
  q.head(p.num_states()).setZero();  // node 0's states are held: any q
  const double dual =
      cert.phi - 0.5 * (lambda.squaredNorm() + nu.squaredNorm() + q.squaredNorm());
  EXPECT_LE(dual, v_star * (1 + 1e-6)) << "Phi " << cert.phi;
}

// A feasible problem: the method reaches V = 0 (the least violation of a
// feasible problem) and certifies nothing, from z = 0 and from the
// infeasible problem's point.
TEST(LeastViolation, ReachesZeroAndNeverCertifiesAFeasibleProblem) {
  const OcpOptions oo = OcpOptionsFromConfig(testing::DefaultConfig());
  const OcpProblem p(RomLpv(), Wind(3, 41, 10.0), oo);
  const DenseViolation dense(p);
  const OcpProblem bad = ImpossibleSpeedBound(41, 10.0);
  std::vector<double> infeasible_end;
  ASSERT_TRUE(CertifyByLeastViolation(bad, std::vector<double>(bad.num_vars(), 0.0), {}, 200,
                                      nullptr, &infeasible_end)
                  .infeasible);
  for (const std::vector<double>& start :
       {std::vector<double>(p.num_vars(), 0.0), infeasible_end}) {
    std::vector<double> z_end;
    const InfeasibilityCertificate cert =
        CertifyByLeastViolation(p, start, {}, 200, nullptr, &z_end);
    EXPECT_FALSE(cert.infeasible) << "Phi " << cert.phi;
    EXPECT_LE(dense.Value(Eigen::Map<const Eigen::VectorXd>(z_end.data(), z_end.size())), 1e-12);
  }
}

// Cases of the ROM on 481 nodes over 120 s with the config's bounds (case
// 11, 24 m/s, is infeasible there, cases 3 and 8 optimal): where the least-violation certificate (from z = 0, windows
// from the cold result's multipliers) holds, the cold Ceres solve says
// infeasible; and it holds for each case the cold solve finds infeasible.
TEST(LeastViolation, AgreesWithColdCeresVerdicts) {
  const OcpOptions oo = OcpOptionsFromConfig(testing::DefaultConfig());
  int infeasible = 0, feasible = 0;
  for (int index : {3, 8, 11}) {
    const OcpProblem p(RomLpv(), Wind(index, 481, 120.0), oo);
    const OcpResult cold = SolveWithCeres(p);
    const InfeasibilityCertificate cert =
        CertifyByLeastViolation(p, std::vector<double>(p.num_vars(), 0.0), cold.lambda_defect,
                                300, nullptr);
    if (cold.summary.status == OcpStatus::kInfeasible) {
      ++infeasible;
      EXPECT_TRUE(cert.infeasible) << "case " << index << " Phi " << cert.phi;
    } else {
      ++feasible;
      EXPECT_EQ(cold.summary.status, OcpStatus::kOptimal) << "case " << index;
      EXPECT_FALSE(cert.infeasible) << "case " << index << " Phi " << cert.phi;
    }
  }
  EXPECT_GE(infeasible, 1);
  EXPECT_GE(feasible, 1);
}

// The rounding margin: a Phi at rounding level of its terms' magnitude
// certifies nothing, one clearly above it does; a non-finite Phi never.
TEST(InfeasibilityCertificate, RoundingMarginDecides) {
  const double magnitude = 1e3;
  EXPECT_FALSE(CertifiesInfeasibility(0.0, magnitude));
  EXPECT_FALSE(CertifiesInfeasibility(1e-14 * magnitude, magnitude));  // rounding
  EXPECT_FALSE(CertifiesInfeasibility(1e-9 * magnitude, magnitude));
  EXPECT_TRUE(CertifiesInfeasibility(1e-8 * magnitude, magnitude));
  EXPECT_TRUE(CertifiesInfeasibility(1.0, magnitude));
  EXPECT_FALSE(CertifiesInfeasibility(std::numeric_limits<double>::infinity(), magnitude));
  EXPECT_FALSE(CertifiesInfeasibility(std::nan(""), magnitude));
}

}  // namespace
}  // namespace fowtccd
