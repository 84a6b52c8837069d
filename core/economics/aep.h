// Annual energy production from the wind cases' optimal average powers.
//
// PAPER Eq. (Eweibull): E = int P*(W) f(W) dW over the operating region,
// approximated from N cases with means W_1 < ... < W_N and average powers
// P_i as
//   E_gross = 8760 h * sum_i w_i P_i,     E_net = (1 - f_wl) E_gross,
// where f is the Weibull pdf (weibull.h), f_wl the wake-loss factor and the
// case weights w_i are one of (cost.aep_weighting):
//   trapezoid             w_i = tau_i f(W_i), tau the trapezoid weights over
//                         the (possibly non-uniform) means:
//                           tau_1 = (W_2 - W_1)/2, tau_N = (W_N - W_{N-1})/2,
//                           tau_i = (W_{i+1} - W_{i-1})/2 otherwise.
//                         The trapezoid of P f over [W_1, W_N]; sum_i w_i
//                         approximates F(W_N) - F(W_1) (0.87 for 4-24 m/s,
//                         k = 2, c = 11.28 m/s), so the mass outside the
//                         cases' span earns nothing. The paper's method as
//                         its authors coded it.
//   trapezoid_normalized  the same weights divided by their sum (sum 1).
//   pdf_normalized        w_i = f(W_i) / sum_j f(W_j) (sum 1), close to WEIS,
//                         which normalizes the CDF probabilities of the
//                         wind-speed bins to sum to one (equal for uniform
//                         bins to first order).
// Normalizing the trapezoid raises the AEP by 1 / sum_i w_i (~15 % for the
// paper's cases, OUTER-LOOP.md); pdf_normalized gives the end cases a full
// rather than a half interval (for the paper's cases its AEP lies between
// the two trapezoid ones).
//
// An infeasible case (its control problem has no feasible solution) counts
// as zero energy, PAPER Sec. 5.4; its weight is still formed, so the energy
// it would have made is lost, not redistributed.
#ifndef FOWTCCD_CORE_ECONOMICS_AEP_H_
#define FOWTCCD_CORE_ECONOMICS_AEP_H_

#include <vector>

#include "core/config/study_config.h"

namespace fowtccd {

class Weibull;

constexpr double kHoursPerYear = 8760.0;

// tau_i above; throws InputError unless there are >= 2 finite, strictly
// increasing points.
std::vector<double> TrapezoidWeights(const std::vector<double>& points);

// w_i above for the case means; throws InputError unless the means are
// finite, >= 0, strictly increasing (and >= 2 of them for the trapezoids),
// and their weights do not all vanish.
std::vector<double> CaseWeights(const std::vector<double>& case_means_mps,
                                const Weibull& weibull, AepWeighting weighting);

// One wind case's outcome, the input of the AEP.
struct CaseResult {
  double mean_wind_mps = 0;  // the case's design mean W_i
  double avg_power_W = 0;    // optimal average electrical power (feasible)
  bool feasible = false;     // false: counts as zero energy
};

// One wind case's share of the AEP.
struct CaseEnergy {
  double mean_wind_mps = 0;
  double weight = 0;       // w_i
  double avg_power_W = 0;  // as given (not used when infeasible)
  bool feasible = false;
  double energy_MWh = 0;  // gross: 8760 h w_i P_i, 0 when infeasible
};

struct Aep {
  std::vector<CaseEnergy> cases;
  double weight_sum = 0;  // sum_i w_i (the Weibull mass represented)
  double gross_MWh = 0;
  double net_MWh = 0;  // (1 - f_wl) gross
  int infeasible_cases = 0;
};

// Throws InputError for no cases, a bad mean (see CaseWeights), a feasible
// case whose power is not finite and >= 0, or f_wl outside [0, 1).
Aep ComputeAep(const std::vector<CaseResult>& cases, const Weibull& weibull,
               AepWeighting weighting, double wake_loss_factor);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_ECONOMICS_AEP_H_
