// A certificate that a transcribed Problem (OC) has no feasible point, by
// weak duality of its constraints (a Farkas certificate), checked without
// solving the problem.
//
// In the scaled variables z_k of OcpProblem the constraints are
//   c_k(z) = M0_k z_k + M1_k z_{k+1} + c0_k = 0    (defects, k = 0..N-2)
//   z_k in B_k = [lo_k, hi_k]                       (VariableBounds: x_0 = 0,
//                                                    speed, platform pitch and
//                                                    control bounds)
// and the output bounds where StateBoundsAt(k) (OcpProblem::ScaledOutputBound)
//   g_{j,k}(z) = row_{j,k} z_k + g0_{j,k} <= 0.
// For any multipliers lambda_k and nu_{j,k} >= 0,
//   Phi(lambda, nu) = min_{z in B} sum_k lambda_k^T c_k(z) + sum nu_{j,k}
//   g_{j,k}(z)
//     = sum_k lambda_k^T c0_k + sum nu g0 + sum_k min_{z_k in B_k} q_k^T z_k,
//   q_k = M0_k^T lambda_k + M1_{k-1}^T lambda_{k-1} + sum_j nu_{j,k}
//   row_{j,k}^T (terms absent at the ends), min_{z in [lo, hi]} q z = q lo (q >
//   0), q hi (q < 0), 0 (q = 0),
// and a feasible z gives c(z) = 0, g(z) <= 0, so Phi(lambda, nu) <= 0.
// Phi > 0 therefore proves the problem infeasible. Phi is finite only if q_k
// vanishes in every component unbounded on both sides, is <= 0 where only
// hi is finite and >= 0 where only lo is. (nu = 0 drops the output bounds:
// a certificate of the larger feasible set holds all the more.)
//
// The candidate (lambda-hat, nu-hat) is the defect and output-bound
// multipliers of an infeasible augmented-Lagrangian result (the updates
// lambda += mu c grow along the residual of the least-violation point,
// which is such a certificate for its own problem), typically a
// neighbouring plant's; nu-hat is clipped at 0 and kept as it is. lambda-hat
// is repaired to make Phi finite for this problem: for k = N-1 down to 1,
// with lambda_k and nu fixed, lambda_{k-1} = lambda-hat_{k-1} + delta with
// the smallest |delta| that zeroes the components of q_k (nu's rows
// included) on unbounded sides (a one-sided component is zeroed only if its
// sign is wrong); node 0's states are fixed and need nothing, and no output
// bound holds there. The state block of M1 is S^-1 (I - h/2 A) S,
// invertible, so the rows are independent.
//
// Rounding: the repaired components are zero only to rounding, and Phi is a
// sum of ~N (n + 2 + nb) terms; the problem counts as certified infeasible only
// when Phi > kMargin * (sum of the magnitudes of those terms), kMargin = 1e-9.
#ifndef FOWTCCD_CORE_OCP_INFEASIBILITY_CERTIFICATE_H_
#define FOWTCCD_CORE_OCP_INFEASIBILITY_CERTIFICATE_H_

#include <vector>

#include "core/ocp/ocp_problem.h"

namespace fowtccd {

struct InfeasibilityCertificate {
  bool infeasible = false;            // Phi > kMargin * magnitude
  double phi = 0;                     // Phi(lambda) of the repaired multipliers
  double magnitude = 0;               // sum of |terms| of Phi
  std::vector<double> lambda_defect;  // the repaired lambda, (N-1) n
  std::vector<double> nu_output;      // the nu used, N nb (node-major)
};

// Checks the certificate for `problem` from the candidate multipliers
// (lambda: layout of OcpResult::lambda_defect, interval-major, (N-1) n;
// nu: N nb, entry k nb + j, empty for nu = 0). A candidate of the wrong size
// is not certified.
InfeasibilityCertificate CertifyInfeasible(
    const OcpProblem& problem, const std::vector<double>& lambda_defect,
    const std::vector<double>& nu_output = {});

// The output-bound multipliers nu (N nb, entry k nb + j, 0 where the bounds
// do not hold) in OcpResult::lambda_hinge; empty if its size does not fit.
std::vector<double> OutputBoundMultipliers(
    const OcpProblem& problem, const std::vector<double>& lambda_hinge);

// The certificate from a least-violation point instead of given multipliers:
// Levenberg-Marquardt from z_start on
//   V(z) = 1/2 |c(z)|^2 + w/2 |max(0, g(z))|^2 + w/2 |z - P_B z|^2   (w = 1,
//   P_B the projection on B, node 0's states fixed at 0),
// a convex piecewise quadratic, checking every 10 iterations (and at the
// end) the certificate from lambda = c(z), nu = w max(0, g(z)). At a
// minimizer J^T lambda + G^T nu = -w (z - P_B z), so q_k is non-zero only
// where z_k leaves B, with the sign of the violated bound, and
//   Phi(lambda, nu) = |c|^2 + w |max(0, g)|^2 + w |z - P_B z|^2,
// positive exactly when the problem is infeasible: near the minimizer the
// certificate holds. Optional outputs: the LM iterations spent and the last
// point (a start for a neighbouring problem).
InfeasibilityCertificate CertifyByLeastViolation(
    const OcpProblem& problem, const std::vector<double>& z_start,
    int max_iterations, int* iterations, std::vector<double>* z_end = nullptr);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OCP_INFEASIBILITY_CERTIFICATE_H_
