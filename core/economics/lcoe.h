// Levelized cost of energy of a plant design (PAPER Sec. 4.1, FACTS "Cost
// and energy"; WISDEM plant_financese).
//
//   LCOE = (fcr C_capital + C_opex) / E_net
//        = (fcr C_capital + C_opex) P_rated / AEP_net        [$/MWh]
// with C_capital [$/kW] (capital_cost.h), C_opex [$/kW/yr], the fixed charge
// rate fcr [1/yr], the rated electrical power P_rated [kW] and the net AEP
// [MWh/yr] (aep.h). Normalizing cost and energy by the rating (the paper's
// E_n in hours) leaves LCOE unchanged. A plant whose net AEP is zero (every
// case infeasible) has LCOE = +infinity.
#ifndef FOWTCCD_CORE_ECONOMICS_LCOE_H_
#define FOWTCCD_CORE_ECONOMICS_LCOE_H_

#include <vector>

#include "core/config/study_config.h"
#include "core/economics/aep.h"
#include "core/economics/capital_cost.h"

namespace fowtccd {

// Throws InputError unless capex, opex, fcr and the rating are finite and
// >= 0 (rating > 0) and the net AEP is finite and >= 0.
double LcoePerMWh(double capex_per_kW, double opex_per_kw_yr,
                  double fixed_charge_rate, double rated_power_W,
                  double aep_MWh);

struct PlantEconomics {
  std::vector<CaseEnergy> cases;  // weight, energy, feasible flag per case
  double weight_sum = 0;
  double aep_gross_MWh = 0;
  double aep_MWh = 0;
  double capex_per_kW = 0;
  double opex_per_kw_yr = 0;
  double lcoe_per_MWh = 0;
  int infeasible_cases = 0;
};

// The economics of one plant from its capital cost and its cases' results,
// with the cost.* settings (fcr, f_wl, opex, Weibull, aep_weighting) and the
// rated power P_rated. Throws InputError as ComputeAep and LcoePerMWh.
PlantEconomics ComputePlantEconomics(const CostConfig& cost,
                                     double rated_power_W,
                                     double capex_per_kW,
                                     const std::vector<CaseResult>& cases);

// The same for the design (c_s, c_d) of a study: capital cost C_F from
// `capital` with the config's cost factors, P_rated the schedule's rated
// power.
PlantEconomics EvaluatePlantEconomics(const StudyConfig& config,
                                      const CapitalCostModel& capital,
                                      double column_spacing_m,
                                      double column_diameter_m,
                                      const std::vector<CaseResult>& cases);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_ECONOMICS_LCOE_H_
