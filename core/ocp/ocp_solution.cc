#include "core/ocp/ocp_solution.h"

#include <cstdio>
#include <sstream>

namespace fowtccd {

const char* OcpStatusName(OcpStatus s) {
  switch (s) {
    case OcpStatus::kOptimal:
      return "optimal";
    case OcpStatus::kInfeasible:
      return "infeasible";
    case OcpStatus::kFailed:
      return "failed";
  }
  return "?";
}

std::optional<OcpStatus> OcpStatusFromName(const std::string& text) {
  for (OcpStatus s : {OcpStatus::kOptimal, OcpStatus::kInfeasible, OcpStatus::kFailed}) {
    if (text == OcpStatusName(s)) return s;
  }
  return std::nullopt;
}

const char* OcpMethodName(OcpMethod m) {
  switch (m) {
    case OcpMethod::kAugmentedLagrangian:
      return "augmented Lagrangian";
    case OcpMethod::kNewtonPolish:
      return "polished by Newton";
    case OcpMethod::kWarmNewton:
      return "warm Newton";
    case OcpMethod::kInteriorPoint:
      return "interior point";
  }
  return "?";
}

const char* InfeasibilityRuleName(InfeasibilityRule r) {
  switch (r) {
    case InfeasibilityRule::kNone:
      return "none";
    case InfeasibilityRule::kPersistsOverRaises:
      return "violation persists over penalty raises";
    case InfeasibilityRule::kPersistsAtCap:
      return "violation persists at the penalty cap";
    case InfeasibilityRule::kLocalInfeasibility:
      return "local infeasibility";
  }
  return "?";
}

std::string OcpSummary::BriefReport() const {
  char b[160];
  std::snprintf(b, sizeof(b),
                ": %s, %d iterations, %d outer, objective %.10g, max defect %.3g, "
                "max violation %.3g, ",
                OcpStatusName(status), iterations, outer_iterations, objective, max_defect,
                max_violation);
  std::string s = backend + b + OcpMethodName(method);
  if (status == OcpStatus::kInfeasible) {
    s += std::string("; infeasible: ") + InfeasibilityRuleName(infeasibility);
  } else if (status == OcpStatus::kFailed) {
    s += "; failed: " + message;
  }
  return s;
}

void FinishSummary(const OcpProblem& p, const std::vector<double>& z,
                   OcpSummary* s) {
  s->objective = p.Objective(z.data());
  s->avg_power_W = p.AveragePower(z.data());
  s->max_defect = p.MaxDefect(z.data());
  s->max_violation = p.MaxViolation(z.data());
  s->active_constraints = p.ActiveConstraints(z.data(), 1e-6);
}

std::string TrajectoryCsv(const OcpProblem& p,
                          const std::vector<std::string>& names,
                          const std::vector<double>& z) {
  std::ostringstream o;
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof(b), "%.10g", v);
    return std::string(b);
  };
  o << "t_s,wind_mps";
  for (const auto& n : names) o << "," << n;
  o << ",gen_torque_Nm,blade_pitch_rad,power_W";
  for (const auto& b : p.output_bounds()) o << "," << b.name;
  o << "\n";
  Eigen::VectorXd x;
  Eigen::Vector2d v;
  for (int k = 0; k < p.nodes(); ++k) {
    p.Unscale(z.data(), k, &x, &v);
    const Eigen::VectorXd xa = p.xo(k) + x;
    const Eigen::Vector2d ua = p.uo(k) + v;
    o << num(k * p.h()) << "," << num(p.wind(k));
    for (int i = 0; i < xa.size(); ++i) o << "," << num(xa(i));
    o << "," << num(ua(0)) << "," << num(ua(1)) << ","
      << num(p.options().gen_efficiency * ua(0) * xa(p.omega_index()));
    for (int j = 0; j < p.num_outputs_bounded(); ++j) {
      o << "," << num(p.Output(j, k, x, v));
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace fowtccd
