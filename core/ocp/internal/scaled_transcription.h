// The transcription of Problem (OC) in the Ceres backend's scaled variables
// (internal).
#ifndef FOWTCCD_CORE_OCP_INTERNAL_SCALED_TRANSCRIPTION_H_
#define FOWTCCD_CORE_OCP_INTERNAL_SCALED_TRANSCRIPTION_H_

#include <ceres/ceres.h>

#include <vector>

#include "core/ocp/internal/node_objective.h"
#include "core/ocp/ocp_problem.h"

namespace fowtccd::internal {

// The constant pieces of the transcription in scaled variables, built once
// per problem and shared by the residual blocks of both Ceres formulations
// (augmented Lagrangian, internal/ceres_costs.h; KKT, internal/kkt_costs.h).
struct ScaledTranscription {
  explicit ScaledTranscription(const OcpProblem& p);
  int N, n, nz, nb;
  // Defect k = M0[k] z_k + M1[k] z_{k+1} + c0[k] (n rows).
  std::vector<RowMajorMatrix> M0, M1;
  std::vector<Eigen::VectorXd> c0;
  // Output bound j at node k: g = gy[k](j) + G[k].row(j) z_k (scaled, <= 0).
  std::vector<RowMajorMatrix> G;
  std::vector<Eigen::VectorXd> gy;
  // g of output bound j at node k for the node vector zk (nz values).
  double OutputBound(int k, int j, const double* zk) const {
    double g = gy[k](j);
    for (int i = 0; i < nz; ++i) g += G[k](j, i) * zk[i];
    return g;
  }
  // Objective f = J / h = sum_k f_k(z_k) (internal/node_objective.h), a
  // quadratic: its gradient at node k is H_k z_k + l_k.
  std::vector<RowMajorMatrix> H;
  std::vector<Eigen::VectorXd> l;
  // Simple bounds (scaled; +-inf when none).
  std::vector<Eigen::VectorXd> lo, hi;
};

inline ScaledTranscription::ScaledTranscription(const OcpProblem& p)
    : N(p.nodes()), n(p.num_states()), nz(p.vars_per_node()), nb(p.num_outputs_bounded()) {
  const double h = p.h();
  M0.resize(N - 1), M1.resize(N - 1), c0.resize(N - 1);
  for (int k = 0; k + 1 < N; ++k) p.DefectBlocks(k, &M0[k], &M1[k], &c0[k]);
  G.resize(N), gy.resize(N), H.resize(N), l.resize(N), lo.resize(N), hi.resize(N);
  for (int k = 0; k < N; ++k) {
    G[k].setZero(nb, nz);
    gy[k].setZero(nb);
    for (int j = 0; j < nb; ++j) {
      Eigen::RowVectorXd row;
      p.ScaledOutputBound(j, k, &row, &gy[k](j));
      G[k].row(j) = row;
    }
    // f_k = J_k / h (internal/node_objective.h): H_k its Hessian, l_k its
    // gradient at z_k = 0.
    const NodeObjective f(p, k, p.Weight(k) / h);
    H[k].setZero(nz, nz);
    l[k].setZero(nz);
    H[k](f.i_tau, f.i_tau) = f.HessianTauTau();
    H[k](f.i_beta, f.i_beta) = f.HessianBetaBeta();
    H[k](f.i_theta, f.i_theta) = f.HessianThetaTheta();
    H[k](f.i_tau, f.i_omega) = H[k](f.i_omega, f.i_tau) = f.HessianTauOmega();
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nz);
    f.AddGradient(zero.data(), l[k].data());
    lo[k].resize(nz);
    hi[k].resize(nz);
    p.VariableBounds(k, lo[k].data(), hi[k].data());
  }
}

// One parameter block per node vector z_k = [x~_k, v~_k] of z, node 0's
// states held (x_0 = 0) and its controls free.
inline void AddNodeBlocks(const ScaledTranscription& t, double* z, ceres::Problem* problem) {
  for (int k = 0; k < t.N; ++k) problem->AddParameterBlock(z + k * t.nz, t.nz);
  std::vector<int> fixed_states(t.n);
  for (int i = 0; i < t.n; ++i) fixed_states[i] = i;
  problem->SetManifold(z, new ceres::SubsetManifold(t.nz, fixed_states));
}

// Levenberg-Marquardt as both formulations use it: sparse normal Cholesky
// with SuiteSparse, one thread, non-monotonic steps, silent.
inline ceres::Solver::Options LevenbergMarquardtOptions() {
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  so.num_threads = 1;
  so.use_nonmonotonic_steps = true;
  so.logging_type = ceres::SILENT;
  return so;
}

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_SCALED_TRANSCRIPTION_H_
