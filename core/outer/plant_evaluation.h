// One plant evaluation of the outer loop: for a design x_p = (c_s, c_d),
// the linear models of the plant, Problem (OC) for every wind case of the
// study, and the plant's economics.
//
//   1. Design feasibility, from the ROM at x_p (BuildDesign: static pitch
//      stability, then a trim at every linearization wind within the
//      model's validity). An unstable or untrimmable design is infeasible
//      (record.design_feasible = false, record.reason says why) and no
//      control problem is solved. This costs about a millisecond.
//   2. The LPV model of the plant: the ROM trimmed and linearized at x_p
//      (kDirect, exact) or the config's plant grid interpolated bilinearly
//      at x_p (kGrid, the paper's Sec. 3.4; the grid's 7 x 7 database is
//      built once per evaluator). A grid cell with an infeasible corner
//      cannot be interpolated: the design is reported infeasible for the
//      grid model with that reason.
//   3. Problem (OC) for the N wind cases on `threads` threads (each solve
//      single-threaded Ceres), results in case order. Each solve depends
//      only on its own inputs (and the neighbour's result for the same
//      case), so the records do not depend on the thread count.
//   3b. Every optimal case replayed on the plant's nonlinear ROM
//      (core/replay: verdict and replayed power in the SolveRecord, ~1.5 ms
//      a case; "none" when not optimal or the ROM has no trim at the case's
//      initial wind) and every case's power ceiling. The economics use the
//      optimum's power, whatever the verdict: the verdict is reported, not
//      applied.
//   4. Economics (core/economics): capital cost C_F(c_s, c_d) of a
//      capital-cost model calibrated once per evaluator, AEP with every case
//      that is not optimal counted as zero energy, LCOE.
//
// Warm starts. Evaluate(cs, cd, neighbour) uses the neighbour's case-k
// result for case k:
//   neighbour optimal:    warm start (SolveWithCeres(problem, options,
//                         previous)); a warm verdict that is not optimal is
//                         not trusted: the case is solved again cold and the
//                         cold verdict stands;
//   neighbour infeasible: no solve if its defect and output-bound
//                         multipliers, repaired for this plant, certify this
//                         problem infeasible by weak duality
//                         (core/ocp/infeasibility_certificate.h; ms, and a
//                         proof, not a heuristic); else if the certificate of
//                         a least-violation point does (CertifyByLeastViolation:
//                         Newton on a time window about the neighbour's
//                         multipliers, from the neighbour's point, at most
//                         150 steps); otherwise cold. (A
//                         warm start from an infeasible result was measured
//                         1.5-2.5x slower than a cold solve: its multipliers
//                         are large and the penalty starts high.)
//   neighbour failed, or no neighbour: cold.
// The winds of the cases are generated and resampled on the mesh once per
// evaluator.
#ifndef FOWTCCD_CORE_OUTER_PLANT_EVALUATION_H_
#define FOWTCCD_CORE_OUTER_PLANT_EVALUATION_H_

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/config/study_config.h"
#include "core/economics/capital_cost.h"
#include "core/economics/lcoe.h"
#include "core/ocp/ceres_solver.h"
#include "core/ocp/ocp_solution.h"
#include "core/outer/plant_record.h"
#include "core/wind/wind_series.h"

namespace fowtccd {

class PlantGridModels;
class RotorPerformance;

// Where the plant's linear models come from.
enum class PlantModel { kDirect, kGrid };
// "direct" or "grid"; throws InputError for anything else.
PlantModel ParsePlantModel(const std::string& name);
const char* PlantModelName(PlantModel m);

// How a case's returned result was obtained.
enum class CaseStart {
  kCold,          // from z = 0
  kWarm,          // from the neighbour's result, verdict accepted
  kWarmThenCold,  // the warm verdict was not optimal; solved again cold
  kCertified,     // infeasible by the certificate from the neighbour's
                  // multipliers, no solve
  kUncertifiedThenCold,  // the certificate did not hold; solved cold
};
const char* CaseStartName(CaseStart s);

struct PlantEvaluatorOptions {
  // Bounds of Problem (OC); nullopt: the config's constraints.
  std::optional<double> theta_max_deg;
  std::optional<double> omega_max_radps;
  PlantModel plant_model = PlantModel::kDirect;
  int threads = 1;  // >= 1
  CeresOcpOptions ceres;
  // Called once per finished case (from a worker thread, one call at a
  // time), with the case's 0-based index and its record.
  std::function<void(int, const SolveRecord&)> on_case_done;
};

struct PlantEvaluation {
  PlantRecord record;
  // One per wind case, in case order (empty for an infeasible design): the
  // warm starts of neighbouring plants.
  std::vector<OcpResult> results;
  std::vector<CaseStart> starts;
  // Empty for an infeasible design.
  std::optional<PlantEconomics> economics;
  // Wall clock spent before the cases (design feasibility, the LPV model).
  double setup_s = 0;
};

class PlantEvaluator {
 public:
  // Throws InputError for threads < 1, invalid bounds, a solver.backend
  // other than ceres (warm starts are Ceres results), or a config whose
  // wind cases or cost model cannot be built.
  PlantEvaluator(const StudyConfig& config, PlantEvaluatorOptions options);
  ~PlantEvaluator();
  PlantEvaluator(const PlantEvaluator&) = delete;
  PlantEvaluator& operator=(const PlantEvaluator&) = delete;

  // Evaluates (c_s, c_d) as above; neighbour: a previous evaluation of this
  // evaluator (another plant) whose results warm-start the cases, or null.
  // Throws InputError for a non-positive or non-finite plant, and, for the
  // grid model, a plant outside the plant grid (the message names the
  // grid's box).
  PlantEvaluation Evaluate(double column_spacing_m, double column_diameter_m,
                           const PlantEvaluation* neighbour = nullptr) const;

  const StudyConfig& config() const { return config_; }
  const PlantEvaluatorOptions& options() const { return options_; }
  // The resolved bounds (deg, rad/s).
  double theta_max_deg() const { return theta_max_deg_; }
  double omega_max_radps() const { return omega_max_radps_; }
  const std::vector<WindOnMesh>& winds() const { return winds_; }
  const CapitalCostModel& capital() const { return capital_; }

 private:
  StudyConfig config_;
  PlantEvaluatorOptions options_;
  double theta_max_deg_ = 0;
  double omega_max_radps_ = 0;
  std::shared_ptr<const RotorPerformance> rotor_;
  double cp_max_ = 0;  // the rotor table's largest Cp (the power ceilings)
  std::vector<WindOnMesh> winds_;
  CapitalCostModel capital_;
  std::unique_ptr<const PlantGridModels> grid_;  // kGrid only
};

// Throws InputError (one line naming the grid's box) unless (c_s, c_d) lies
// in the config's plant grid (closed box, 1e-9 relative): the plants the
// grid plant model can interpolate. Evaluate checks it for kGrid; callers
// check it before constructing an evaluator, which builds the grid's
// database first.
void CheckInsidePlantGrid(const PlantGridConfig& grid, double column_spacing_m,
                          double column_diameter_m);

// The design-feasible evaluation in `done` nearest to (c_s, c_d), distances
// measured in units of the plant grid's spans (c_s and c_d weigh alike;
// PlantDistanceSquared of warm_starts.h), or null when there is none.
const PlantEvaluation* NearestEvaluated(const std::vector<PlantEvaluation>& done,
                                        const PlantGridConfig& grid,
                                        double column_spacing_m,
                                        double column_diameter_m);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OUTER_PLANT_EVALUATION_H_
