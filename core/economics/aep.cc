#include "core/economics/aep.h"

#include <cmath>
#include <string>

#include "core/economics/weibull.h"
#include "core/util/error.h"

namespace fowtccd {

namespace {

void RequireIncreasing(const std::vector<double>& x, const char* what,
                       size_t min_count) {
  if (x.size() < min_count) {
    throw InputError(std::string(what) + ": need at least " +
                     std::to_string(min_count) + ", got " +
                     std::to_string(x.size()));
  }
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw InputError(std::string(what) + ": entry " + std::to_string(i) +
                       " is not finite (" + Num(x[i]) + ")");
    }
    if (i > 0 && !(x[i] > x[i - 1])) {
      throw InputError(std::string(what) + ": must be strictly increasing (" +
                       Num(x[i - 1]) + " then " + Num(x[i]) + " at entry " +
                       std::to_string(i) + ")");
    }
  }
}

}  // namespace

std::vector<double> TrapezoidWeights(const std::vector<double>& points) {
  RequireIncreasing(points, "trapezoid points", 2);
  const size_t n = points.size();
  std::vector<double> tau(n);
  tau[0] = (points[1] - points[0]) / 2;
  tau[n - 1] = (points[n - 1] - points[n - 2]) / 2;
  for (size_t i = 1; i + 1 < n; ++i)
    tau[i] = (points[i + 1] - points[i - 1]) / 2;
  return tau;
}

std::vector<double> CaseWeights(const std::vector<double>& case_means_mps,
                                const Weibull& weibull,
                                AepWeighting weighting) {
  const bool trapezoid = weighting != AepWeighting::kPdfNormalized;
  RequireIncreasing(case_means_mps, "wind case means", trapezoid ? 2 : 1);
  if (case_means_mps.front() < 0) {
    throw InputError("wind case means: must be >= 0 m/s, got " +
                     Num(case_means_mps.front()));
  }
  const size_t n = case_means_mps.size();
  std::vector<double> w(n);
  for (size_t i = 0; i < n; ++i) w[i] = weibull.Pdf(case_means_mps[i]);
  if (trapezoid) {
    const std::vector<double> tau = TrapezoidWeights(case_means_mps);
    for (size_t i = 0; i < n; ++i) w[i] *= tau[i];
  }
  double sum = 0;
  for (double v : w) sum += v;
  if (!(sum > 0 && std::isfinite(sum))) {
    throw InputError("wind case means: the Weibull weights sum to " + Num(sum) +
                     " (the cases lie where the distribution has no mass)");
  }
  if (weighting != AepWeighting::kTrapezoid) {
    for (double& v : w) v /= sum;
  }
  return w;
}

Aep ComputeAep(const std::vector<CaseResult>& cases, const Weibull& weibull,
               AepWeighting weighting, double wake_loss_factor) {
  if (cases.empty()) throw InputError("AEP: no wind cases");
  if (!(wake_loss_factor >= 0 && wake_loss_factor < 1)) {
    throw InputError("AEP: wake loss factor must be in [0, 1), got " +
                     Num(wake_loss_factor));
  }
  std::vector<double> means;
  for (const CaseResult& c : cases) means.push_back(c.mean_wind_mps);
  const std::vector<double> w = CaseWeights(means, weibull, weighting);

  Aep aep;
  for (size_t i = 0; i < cases.size(); ++i) {
    const CaseResult& c = cases[i];
    if (c.feasible && !(std::isfinite(c.avg_power_W) && c.avg_power_W >= 0)) {
      throw InputError("AEP: case " + std::to_string(i + 1) + " (mean " +
                       Num(c.mean_wind_mps) +
                       " m/s): average power must be finite and >= 0 W, got " +
                       Num(c.avg_power_W));
    }
    CaseEnergy e;
    e.mean_wind_mps = c.mean_wind_mps;
    e.weight = w[i];
    e.avg_power_W = c.avg_power_W;
    e.feasible = c.feasible;
    e.energy_MWh = c.feasible ? kHoursPerYear * w[i] * c.avg_power_W * 1e-6 : 0;
    aep.weight_sum += w[i];
    aep.gross_MWh += e.energy_MWh;
    if (!c.feasible) ++aep.infeasible_cases;
    aep.cases.push_back(e);
  }
  aep.net_MWh = (1 - wake_loss_factor) * aep.gross_MWh;
  return aep;
}

}  // namespace fowtccd
