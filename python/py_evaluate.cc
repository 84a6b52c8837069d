// fowtccd.evaluate: one plant evaluation, the path of `fowtccd evaluate`
// (apps/fowtccd/command_evaluate.cc): PlantEvaluator::Evaluate, then the
// capital cost of the evaluator's model with the config's cost factors.
#include <pybind11/numpy.h>

#include <cmath>

#include "apps/fowtccd/cli_common.h"
#include "core/outer/plant_evaluation.h"
#include "core/util/error.h"
#include "python/py_common.h"
#include "python/py_module.h"

namespace fowtccd::py {

namespace {

// cases.csv of the CLI as columns (avg_power_W NaN unless optimal,
// replay_avg_power_W NaN when not replayed, above_ceiling false unless
// optimal).
pyb::dict CasesDict(const PlantEvaluation& e) {
  const std::vector<SolveRecord>& solves = e.record.solves;
  const auto n = static_cast<pyb::ssize_t>(solves.size());
  pyb::array_t<long long> wind_case(n), iterations(n);
  pyb::array_t<double> mean(n), weight(n), power(n), time(n), replay_power(n), ceiling(n);
  pyb::array_t<bool> above(n);
  pyb::list status, verdict;
  for (pyb::ssize_t k = 0; k < n; ++k) {
    const SolveRecord& r = solves[k];
    const bool optimal = r.status == OcpStatus::kOptimal;
    wind_case.mutable_at(k) = r.wind_case;
    mean.mutable_at(k) = r.wind_mean_mps;
    weight.mutable_at(k) = e.economics ? e.economics->cases[k].weight : std::nan("");
    status.append(OcpStatusName(r.status));
    power.mutable_at(k) = optimal ? r.avg_power_W : std::nan("");
    iterations.mutable_at(k) = r.iterations;
    time.mutable_at(k) = r.solve_time_s;
    verdict.append(r.replay_verdict);
    replay_power.mutable_at(k) = r.replay_avg_power_W;
    ceiling.mutable_at(k) = r.power_ceiling_W;
    above.mutable_at(k) = optimal && r.avg_power_W > r.power_ceiling_W;
  }
  pyb::dict d;
  d["case"] = wind_case;
  d["wind_mean_mps"] = mean;
  d["weibull_weight"] = weight;
  d["status"] = status;
  d["avg_power_W"] = power;
  d["iterations"] = iterations;
  d["solve_time_s"] = time;
  d["replay_verdict"] = verdict;
  d["replay_avg_power_W"] = replay_power;
  d["power_ceiling_W"] = ceiling;
  d["above_ceiling"] = above;
  return d;
}

// summary.json of the CLI.
nlohmann::json SummaryJson(const StudyConfig& config, const PlantEvaluator& evaluator,
                           const PlantEvaluation& e, double cs, double cd) {
  nlohmann::json j = cli::EvaluateSummary(config, evaluator, e, cs, cd);
  // Beyond the CLI's summary: the resolved bounds and the plant model.
  j["theta_max_deg"] = evaluator.theta_max_deg();
  j["omega_max_radps"] = evaluator.omega_max_radps();
  j["plant_model"] = PlantModelName(evaluator.options().plant_model);
  return j;
}

}  // namespace

pyb::dict Evaluate(double cs, double cd, const pyb::object& theta_max_deg,
                   const pyb::object& omega_max_radps, const pyb::object& config,
                   int threads, const std::string& plant_model) {
  CheckLength(cs, "cs");
  CheckLength(cd, "cd");
  PlantEvaluatorOptions o;
  if (auto t = OptionalFloat(theta_max_deg, "theta_max_deg")) o.theta_max_deg = CheckThetaMax(*t);
  if (auto w = OptionalFloat(omega_max_radps, "omega_max_radps")) {
    o.omega_max_radps = CheckOmegaMax(*w);
  }
  if (plant_model != "direct" && plant_model != "grid") {
    throw UsageError("plant_model: expected direct or grid, got '" + plant_model + "'");
  }
  o.plant_model = ParsePlantModel(plant_model);
  o.threads = CheckThreads(threads);
  const ConfigFile file(config);
  std::optional<StudyConfig> study;
  std::unique_ptr<PlantEvaluator> evaluator;
  std::optional<PlantEvaluation> e;
  {
    const pyb::gil_scoped_release release;
    file.Named([&] {
      study = LoadStudyConfig(file.path());
      if (o.plant_model == PlantModel::kGrid) CheckInsidePlantGrid(study->plant_grid, cs, cd);
      evaluator = std::make_unique<PlantEvaluator>(*study, o);
      e = evaluator->Evaluate(cs, cd);
    });
  }
  pyb::dict out = FromJson(SummaryJson(*study, *evaluator, *e, cs, cd));
  out["cases"] = CasesDict(*e);
  return out;
}

}  // namespace fowtccd::py
