// What every optimal-control solve returns, whichever backend solved it.
#ifndef FOWTCCD_CORE_OCP_OCP_SOLUTION_H_
#define FOWTCCD_CORE_OCP_OCP_SOLUTION_H_

#include <string>
#include <vector>

#include "core/ocp/ocp_problem.h"

namespace fowtccd {

enum class OcpStatus {
  kOptimal,     // converged: defects and violation within tolerance
  kInfeasible,  // the constraints cannot be met (violation persists as the
                // penalty grows, or the backend proved local infeasibility)
  kFailed,      // the solver stopped without either (iteration limit, error)
};
const char* OcpStatusName(OcpStatus s);

struct OcpSummary {
  std::string backend;
  OcpStatus status = OcpStatus::kFailed;
  std::string message;
  double objective = 0;      // J, the paper's integral
  double avg_power_W = 0;
  double max_defect = 0;     // scaled
  double max_violation = 0;  // scaled
  int iterations = 0;        // inner iterations (Ipopt: iterations)
  int outer_iterations = 0;  // augmented-Lagrangian updates (Ceres)
  double solve_time_s = 0;
  std::vector<std::string> active_constraints;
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
