// A certificate that a transcribed Problem (OC) has no feasible point, by
// weak duality of its constraints (a Farkas certificate), checked without
// solving the problem.
//
// In the scaled variables z_k of OcpProblem the constraints are
//   c_k(z) = M0_k z_k + M1_k z_{k+1} + c0_k = 0    (defects, k = 0..N-2)
//   z_k in B_k = [lo_k, hi_k]                       (VariableBounds: x_0 = 0,
//                                                    speed, platform pitch and
//                                                    control bounds)
// plus the output bounds, which the certificate leaves out (dropping
// constraints only enlarges the feasible set, so a certificate of the
// smaller system still holds). For any multipliers lambda_k,
//   Phi(lambda) = min_{z in B} sum_k lambda_k^T c_k(z)
//               = sum_k lambda_k^T c0_k + sum_k min_{z_k in B_k} q_k^T z_k,
//   q_k = M0_k^T lambda_k + M1_{k-1}^T lambda_{k-1}   (terms absent at the ends),
//   min_{z in [lo, hi]} q z = q lo (q > 0), q hi (q < 0), 0 (q = 0),
// and a feasible z gives sum_k lambda_k^T c_k(z) = 0, so Phi(lambda) <= 0.
// Phi(lambda) > 0 therefore proves the problem infeasible. Phi is finite
// only if q_k vanishes in every component unbounded on both sides, is <= 0
// where only hi is finite and >= 0 where only lo is.
//
// The candidate lambda-hat is the defect multipliers of an infeasible
// augmented-Lagrangian result (the multiplier updates lambda += mu c grow
// along the residual of the least-violation point, which is such a
// certificate for its own problem), typically a neighbouring plant's. It is
// repaired to make Phi finite for this problem: for k = N-1 down to 1, with
// lambda_k fixed, lambda_{k-1} = lambda-hat_{k-1} + delta with the smallest
// |delta| that zeroes the components of q_k on unbounded sides (a
// one-sided component is zeroed only if its sign is wrong); node 0's
// states are fixed and need nothing. The state block of M1 is
// S^-1 (I - h/2 A) S, invertible, so the rows are independent.
//
// Rounding: the repaired components are zero only to rounding, and Phi is a
// sum of ~N (n + 2) terms; the problem counts as certified infeasible only
// when Phi > kMargin * (sum of the magnitudes of those terms), kMargin = 1e-9.
#ifndef FOWTCCD_CORE_OUTER_INFEASIBILITY_CERTIFICATE_H_
#define FOWTCCD_CORE_OUTER_INFEASIBILITY_CERTIFICATE_H_

#include <vector>

#include "core/ocp/ocp_problem.h"

namespace fowtccd {

struct InfeasibilityCertificate {
  bool infeasible = false;  // Phi > kMargin * magnitude
  double phi = 0;           // Phi(lambda) of the repaired multipliers
  double magnitude = 0;     // sum of |terms| of Phi
  std::vector<double> lambda_defect;  // the repaired lambda, (N-1) n
};

// Checks the certificate for `problem` from the candidate multipliers
// (layout of OcpResult::lambda_defect: interval-major, (N-1) n). A
// candidate of the wrong size is not certified.
InfeasibilityCertificate CertifyInfeasible(const OcpProblem& problem,
                                           const std::vector<double>& lambda_defect);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OUTER_INFEASIBILITY_CERTIFICATE_H_
