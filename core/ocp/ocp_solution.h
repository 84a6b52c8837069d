// What every optimal-control solve returns, whichever backend solved it.
#ifndef FOWTCCD_CORE_OCP_OCP_SOLUTION_H_
#define FOWTCCD_CORE_OCP_OCP_SOLUTION_H_

#include <string>
#include <vector>

#include "core/ocp/ocp_problem.h"
#include "core/ocp/ocp_status.h"

namespace fowtccd {

// The method that produced a solve's returned point.
enum class OcpMethod {
  kAugmentedLagrangian,  // Ceres: the augmented Lagrangian alone
  kNewtonPolish,         // Ceres: augmented-Lagrangian iterates finished by
                         // Newton on the KKT conditions (an exact KKT point)
  kWarmNewton,           // Ceres: Newton on the KKT conditions from a previous
                         // result
  kInteriorPoint,        // Ipopt
};
// "augmented Lagrangian", "polished by Newton", "warm Newton", "interior point".
const char* OcpMethodName(OcpMethod m);

// The rule that declared a solve infeasible.
enum class InfeasibilityRule {
  kNone,                // not infeasible
  kPersistsOverRaises,  // Ceres: the violation fell by less than 2x over each
                        // of the last two tenfold penalty raises
  kPersistsAtCap,       // Ceres: no 4x fall over two outer iterations at the
                        // largest penalty
  kLocalInfeasibility,  // Ipopt: converged to a point of local infeasibility
};
const char* InfeasibilityRuleName(InfeasibilityRule r);

struct OcpSummary {
  std::string backend;
  OcpStatus status = OcpStatus::kFailed;
  OcpMethod method = OcpMethod::kAugmentedLagrangian;
  InfeasibilityRule infeasibility = InfeasibilityRule::kNone;
  std::string message;  // detail, for people (its text may change)
  double objective = 0;      // J, the paper's integral
  double avg_power_W = 0;
  double max_defect = 0;     // scaled
  double max_violation = 0;  // scaled
  int iterations = 0;        // inner iterations (Ipopt: iterations)
  int outer_iterations = 0;  // augmented-Lagrangian updates (Ceres)
  double solve_time_s = 0;
  std::vector<std::string> active_constraints;

  // One line: backend, status, iterations, outer iterations, objective,
  // largest defect and violation, the method of the returned point, and for
  // an infeasible solve the rule, for a failed one the message.
  std::string BriefReport() const;
};

struct OcpResult {
  OcpSummary summary;
  std::vector<double> z;  // scaled solver vector (OcpProblem layout)
  // Ceres only: final multipliers, for warm starts of a neighbouring problem
  // (same mesh and constraints).
  std::vector<double> lambda_defect, lambda_hinge;
};

// Fills objective, power, defect, violation and active constraints from z.
void FinishSummary(const OcpProblem& problem, const std::vector<double>& z,
                   OcpSummary* summary);

// The trajectory as CSV with absolute states, controls and outputs.
std::string TrajectoryCsv(const OcpProblem& problem,
                          const std::vector<std::string>& state_names,
                          const std::vector<double>& z);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OCP_OCP_SOLUTION_H_
