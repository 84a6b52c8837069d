// The outer loop's plant problem: the turbine-specific OptimizerProblem
// (core/outer/optimizer.h) that fowtccd optimize hands to RunOptimizer, with
// every plant evaluated through the results store.
//
// x = (c_s, c_d) in m, over the config's plant_grid box [min, max]^2.
// f(x) = LCOE in $/MWh = N(x) / E(x), E(x) = sum_k w_k Z_k P_k(x):
//   N(x)  the annual cost (fcr C_F(x) + opex) P_rated in $/yr, computed by
//         the same code as every plant's LCOE (EvaluatePlantEconomics) as
//         LCOE * AEP of the plant with every case at 1 W;
//   w_k   the AEP in MWh of a plant with case k alone at 1 W (the Weibull
//         weight, the hours of a year, availability), the same for every x;
//   Z_k, P_k   case k's verdict (optimal) and mean generator power in W, from
//         the stored plant (outer_loop_policy.h: not optimal earns nothing).
// Since the AEP is linear in the case powers, N / E is the plant's LCOE
// exactly (PlantProblem's test checks it on stored records).
// Known constraint: the design is statically stable and trimmable
// (BuildDesign's status, DesignAdmissible).
// Feature phi(x) = log(1 / C_55) with C_55 the platform's static pitch
// stiffness in N m / rad (milliseconds, no trim): the case powers fall
// steeply towards the static-stability edge where C_55 goes to 0, smoothly
// in phi. Where C_55 <= 0 (unstable, inadmissible anyway), phi = log(1 /
// kMinPitchStiffness).
//
// Evaluation of a batch: the points become PlantKeys at the problem's
// limits (theta_max, omega_max); the caller's StorePlants computes and
// stores those the store lacks (locally, or over MPI ranks); then every
// outcome is read from the store, those stored before flagged reused.
#ifndef FOWTCCD_CORE_OUTER_PLANT_PROBLEM_H_
#define FOWTCCD_CORE_OUTER_PLANT_PROBLEM_H_

#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "core/config/study_config.h"
#include "core/economics/capital_cost.h"
#include "core/economics/lcoe.h"
#include "core/outer/optimizer.h"
#include "core/outer/plant_record.h"
#include "core/outer/results_store.h"

namespace fowtccd {

class RotorPerformance;

// phi's value where C_55 <= 0, in N m / rad: a stiffness far below any
// stable design's (~1e9), so phi there lies beyond every admissible one.
constexpr double kMinPitchStiffness = 1e-3;

// Whether (c_s, c_d) is statically stable and trimmable (the known constraint).
bool DesignAdmissible(const StudyConfig& config, const std::shared_ptr<const RotorPerformance>& rotor,
                      double cs_m, double cd_m);

// The plant box of the config: (c_s, c_d) min and max. InputError unless
// min < max on both axes.
void PlantBox(const StudyConfig& config, Eigen::Vector2d* lower, Eigen::Vector2d* upper);

// The stored plants of `store` (its own hash) at these limits inside the box,
// sorted by (c_s, c_d), one row each (--initial=store's design).
Eigen::MatrixXd StoredDesigns(const ResultsStore& store, double theta_max_deg,
                              double omega_max_radps, const Eigen::Vector2d& lower,
                              const Eigen::Vector2d& upper);

// Computes and stores (under the store's hash) every plant of `keys` the
// store does not hold yet.
using StorePlants = std::function<void(const std::vector<PlantKey>& keys)>;

class PlantProblem {
 public:
  // config: the inner loop's; costed: the same with the economics' cost
  // factors (--cost-factors). The store and store_plants must outlive this.
  PlantProblem(const StudyConfig& config, const StudyConfig& costed,
               std::shared_ptr<const RotorPerformance> rotor, ResultsStore* store,
               double theta_max_deg, double omega_max_radps, StorePlants store_plants);
  PlantProblem(const PlantProblem&) = delete;
  PlantProblem& operator=(const PlantProblem&) = delete;

  // Valid while this object lives (its functions refer to it).
  const OptimizerProblem& problem() const { return problem_; }

  // The outcome and the economics of a stored plant (no store access).
  Outcome OutcomeOf(const PlantRecord& record) const;
  PlantEconomics EconomicsOf(const PlantRecord& record) const;
  // The economics of a plant this problem evaluated with a feasible design,
  // or null.
  const PlantEconomics* EvaluatedEconomics(double cs_m, double cd_m) const;
  // Inner solves computed (not reused) by this problem's evaluations.
  int inner_solves() const { return inner_solves_; }

 private:
  std::vector<Outcome> Evaluate(const std::vector<Eigen::VectorXd>& xs);

  StudyConfig config_, costed_;
  CapitalCostModel capital_;
  std::shared_ptr<const RotorPerformance> rotor_;
  ResultsStore* store_;
  double theta_max_deg_, omega_max_radps_;
  StorePlants store_plants_;
  std::vector<CaseResult> all_unit_;  // every case at 1 W
  OptimizerProblem problem_;
  int inner_solves_ = 0;
  std::map<std::pair<double, double>, PlantEconomics> economics_;  // per evaluated plant
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OUTER_PLANT_PROBLEM_H_
