// The reference backend: Problem (OC) solved by Ipopt (interior point, exact
// Hessian, MUMPS) with bounds, defects and output constraints handled
// natively. Used to certify the Ceres solutions (--solver=ipopt).
#ifndef FOWTCCD_CORE_OCP_IPOPT_SOLVER_H_
#define FOWTCCD_CORE_OCP_IPOPT_SOLVER_H_

#include <vector>

#include "core/ocp/ocp_solution.h"

namespace fowtccd {

struct IpoptOptions {
  double tolerance = 1e-10;          // Ipopt tol (scaled NLP)
  double constraint_tolerance = 1e-10;
  int max_iterations = 3000;
  int print_level = 0;
};

// warm: a scaled start (z of a previous solve), or null for z = 0 (the
// operating-point trajectory).
[[nodiscard]] OcpResult SolveWithIpopt(const OcpProblem& problem,
                                       const IpoptOptions& options = {},
                                       const std::vector<double>* warm = nullptr);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OCP_IPOPT_SOLVER_H_
