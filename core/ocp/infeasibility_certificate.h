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

// The rounding rule above: Phi certifies infeasibility only when finite and
// Phi > kMargin * magnitude (magnitude: the sum of |terms| of Phi).
bool CertifiesInfeasibility(double phi, double magnitude);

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

// The certificate from a least-violation point instead of given multipliers.
//
// V(z) = 1/2 |c(z)|^2 + 1/2 |max(0, g(z))|^2 + 1/2 |z - P_B z|^2 (P_B the
// projection on B, node 0's states held at 0) is a convex piecewise
// quadratic. At a minimizer J^T lambda + G^T nu = -(z - P_B z) for
// lambda = c(z), nu = max(0, g(z)), so q_k is non-zero only where z_k
// leaves B, with the sign of the violated bound, and
//   Phi(lambda, nu) = |c|^2 + |max(0, g)|^2 + |z - P_B z|^2 = 2 V(z),
// positive exactly when the problem is infeasible: near the minimizer the
// certificate holds (CertifyInfeasible is the proof; nothing else is).
//
// Windows. For nodes k1..k2, V_W is V of the defects of intervals
// k1..k2-1 and the bounds of nodes k1..k2, with z_k1 free in B_k1 (held at
// 0 only if k1 = 0): a relaxation of a piece of the problem, so a
// certificate of it is one of the whole problem. Its lambda, nu extended by
// zero give the same Phi for the full problem: q_k1 has no lambda_{k1-1}
// term, q_k2 no lambda_k2 term, and every q_k outside the window is 0. The
// window is the support of lambda_start (intervals with |lambda_k| >
// 1e-3 max; a neighbouring infeasible result's defect multipliers), or,
// where that spans more than half the horizon or lambda_start does not fit,
// the nodes where z_start violates the output or simple bounds (squared
// violation > 1e-2 of the largest), or everything; it starts 100 nodes
// before and ends 25 after, and the lead-in doubles (the lead-out with it)
// until the window is the whole horizon or the certificate holds.
//
// The minimizer of V_W from z_start's window: a generalized Newton method.
// At z, J^T J + W(z) is a generalized Hessian of V_W (J the block-bidiagonal
// defect Jacobian, W the Gauss-Newton terms G_j^T G_j of the violated output
// bounds and the unit diagonal of the violated simple bounds); the step
// solves (J^T J + W + mu s I) d = -grad V_W (s the largest diagonal entry of
// J^T J), banded with 2 nz - 1 subdiagonals, by Cholesky (LAPACK dpbtrf).
// The full step is taken when it lowers V_W (it minimizes the quadratic of
// z's piece), else the exact minimum of V_W along d (phi(t) = V_W(z + t d)
// is a convex piecewise quadratic: its breakpoints are walked in order). mu
// starts at 1e-6, divides by 3 after a full step (floor 1e-10) and doubles
// after a step the kinks cut below 0.9 (ceiling 1). The certificate is
// checked after a full step, a step that stayed in its piece of V_W, or a
// stall; a point with V_W <= 1e-20 is feasible to rounding and ends that
// window uncertified. At most max_iterations Newton steps in all;
// iterations: the steps spent; z_end: z_start with the windows' points (a
// start for a neighbouring problem).
InfeasibilityCertificate CertifyByLeastViolation(
    const OcpProblem& problem, const std::vector<double>& z_start,
    const std::vector<double>& lambda_start, int max_iterations, int* iterations,
    std::vector<double>* z_end = nullptr);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OCP_INFEASIBILITY_CERTIFICATE_H_
