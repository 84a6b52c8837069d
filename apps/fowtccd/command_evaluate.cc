// fowtccd evaluate: one plant evaluation of the outer loop (Problem (OC) for
// every wind case of one plant design, then AEP and LCOE).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include "apps/fowtccd/cli_common.h"
#include "apps/fowtccd/commands.h"
#include "core/outer/plant_evaluation.h"
#include "core/util/error.h"
#include "core/util/staged_output.h"

DEFINE_string(plant_model, "direct",
              "the plant's linear models: direct (the ROM trimmed and linearized at the "
              "plant) or grid (the plant grid interpolated bilinearly; inside the grid "
              "only) (default: direct)");

namespace fowtccd::cli {

namespace {

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

}  // namespace

int RunEvaluate() {
  // Everything the flags say is checked before any model is built.
  const StudyConfig config = LoadConfigFromFlags();
  StagedOutput out(OutFromFlags());
  if (!FlagGiven("cs") && !FlagGiven("cd")) {
    throw InputError("--cs=M --cd=M are required (the nominal plant: --cs=" +
                     Num(config.platform.nominal_column_spacing_m) +
                     " --cd=" + Num(config.platform.nominal_column_diameter_m) + ")");
  }
  double cs, cd;
  PlantFromFlags(config, &cs, &cd);
  PlantEvaluatorOptions o;
  o.theta_max_deg = ThetaMaxFromFlags();
  o.omega_max_radps = OmegaMaxFromFlags();
  o.plant_model = ForFlag("plant_model", [] { return ParsePlantModel(FLAGS_plant_model); });
  if (o.plant_model == PlantModel::kGrid) CheckInsidePlantGrid(config.plant_grid, cs, cd);
  o.threads = ThreadsFromFlags(std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  o.on_case_done = [](int, const SolveRecord& r) {
    std::cerr << "fowtccd evaluate: case " << r.wind_case << " (" << Num(r.wind_mean_mps)
              << " m/s): " << OcpStatusName(r.status);
    if (r.status == OcpStatus::kOptimal) {
      std::cerr << ", " << Fixed(r.avg_power_W / 1e6, 4) << " MW, replay " << r.replay_verdict;
      if (std::isfinite(r.replay_avg_power_W)) {
        std::cerr << " " << Fixed(r.replay_avg_power_W / 1e6, 4) << " MW";
      }
    }
    std::cerr << ", " << r.iterations << " iterations, " << Fixed(r.solve_time_s, 3) << " s\n";
  };

  const PlantEvaluator evaluator(config, o);
  const PlantEvaluation e = evaluator.Evaluate(cs, cd);
  const PlantRecord& rec = e.record;

  std::ostringstream csv;
  csv << "case,wind_mean_mps,weibull_weight,status,avg_power_W,iterations,solve_time_s,"
         "replay_verdict,replay_avg_power_W,power_ceiling_W,above_ceiling\n";
  for (size_t k = 0; k < rec.solves.size(); ++k) {
    const SolveRecord& r = rec.solves[k];
    const bool optimal = r.status == OcpStatus::kOptimal;
    const bool above = optimal && r.avg_power_W > r.power_ceiling_W;
    csv << r.wind_case << "," << Csv(r.wind_mean_mps) << "," << Csv(e.economics->cases[k].weight)
        << "," << OcpStatusName(r.status) << "," << (optimal ? Csv(r.avg_power_W) : "") << ","
        << r.iterations << "," << Csv(r.solve_time_s) << "," << r.replay_verdict << ","
        << CsvOrEmpty(std::isfinite(r.replay_avg_power_W), r.replay_avg_power_W) << ","
        << Csv(r.power_ceiling_W) << ","
        << (optimal ? (above ? "true" : "false") : "") << "\n";
    if (above) {
      std::cerr << "fowtccd evaluate: warning: case " << r.wind_case << "'s mean power "
                << Fixed(r.avg_power_W / 1e6, 4) << " MW is above the rotor's power ceiling "
                << Fixed(r.power_ceiling_W / 1e6, 4) << " MW\n";
    }
  }
  const nlohmann::json j = EvaluateSummary(config, evaluator, e, cs, cd);
  out.Add("cases.csv", csv.str());
  out.Add("summary.json", SummaryText(j));
  out.Commit();
  std::cerr << "fowtccd evaluate: c_s=" << Num(cs) << " m, c_d=" << Num(cd) << " m ("
            << PlantModelName(o.plant_model) << ", Theta_max " << Num(evaluator.theta_max_deg())
            << " deg, omega_max " << Num(evaluator.omega_max_radps()) << " rad/s): ";
  if (!e.economics) {
    std::cerr << "infeasible design: " << rec.reason << "\n";
    return 0;
  }
  std::cerr << "LCOE " << Fixed(e.economics->lcoe_per_MWh, 2) << " $/MWh, AEP "
            << Fixed(e.economics->aep_MWh, 0) << " MWh, capex " << Fixed(j["capex_per_kW"].get<double>(), 1)
            << " $/kW, " << e.economics->infeasible_cases << " of " << rec.solves.size()
            << " cases infeasible, " << Fixed(rec.elapsed_s, 2) << " s\n";
  return 0;
}

}  // namespace fowtccd::cli
