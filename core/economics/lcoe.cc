#include "core/economics/lcoe.h"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "core/economics/weibull.h"
#include "core/util/error.h"

namespace fowtccd {

namespace {

void RequireNonNegative(double v, const char* what) {
  if (!(std::isfinite(v) && v >= 0)) {
    throw InputError(std::string("LCOE: ") + what +
                     " must be finite and >= 0, got " + Num(v));
  }
}

}  // namespace

double LcoePerMWh(double capex_per_kW, double opex_per_kw_yr,
                  double fixed_charge_rate, double rated_power_W,
                  double aep_MWh) {
  RequireNonNegative(capex_per_kW, "capital cost [$/kW]");
  RequireNonNegative(opex_per_kw_yr, "opex [$/kW/yr]");
  RequireNonNegative(fixed_charge_rate, "fixed charge rate");
  RequireNonNegative(aep_MWh, "net AEP [MWh]");
  if (!(std::isfinite(rated_power_W) && rated_power_W > 0)) {
    throw InputError("LCOE: rated power must be finite and > 0 W, got " +
                     Num(rated_power_W));
  }
  const double annual_cost =
      (fixed_charge_rate * capex_per_kW + opex_per_kw_yr) * rated_power_W *
      1e-3;
  if (aep_MWh == 0) return std::numeric_limits<double>::infinity();
  return annual_cost / aep_MWh;
}

PlantEconomics ComputePlantEconomics(const CostConfig& cost,
                                     double rated_power_W,
                                     double capex_per_kW,
                                     const std::vector<CaseResult>& cases) {
  const Weibull weibull(cost.weibull_shape, cost.weibull_scale_mps);
  Aep aep =
      ComputeAep(cases, weibull, cost.aep_weighting, cost.wake_loss_factor);
  PlantEconomics e;
  e.lcoe_per_MWh =
      LcoePerMWh(capex_per_kW, cost.opex_per_kw_yr, cost.fixed_charge_rate,
                 rated_power_W, aep.net_MWh);
  e.cases = std::move(aep.cases);
  e.weight_sum = aep.weight_sum;
  e.aep_gross_MWh = aep.gross_MWh;
  e.aep_MWh = aep.net_MWh;
  e.capex_per_kW = capex_per_kW;
  e.opex_per_kw_yr = cost.opex_per_kw_yr;
  e.infeasible_cases = aep.infeasible_cases;
  return e;
}

PlantEconomics EvaluatePlantEconomics(const StudyConfig& config,
                                      const CapitalCostModel& capital,
                                      double column_spacing_m,
                                      double column_diameter_m,
                                      const std::vector<CaseResult>& cases) {
  const double capex_per_kW = capital.ScaledPerKw(
      column_spacing_m, column_diameter_m, ConfiguredCostFactors(config.cost));
  return ComputePlantEconomics(config.cost, config.schedule.rated_power_W,
                               capex_per_kW, cases);
}

}  // namespace fowtccd
