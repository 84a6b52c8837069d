#include <iostream>

#include "apps/fowtccd/cli_common.h"
#include "apps/fowtccd/commands.h"
#include "core/linear/model_database.h"
#include "core/util/clock.h"
#include "core/util/error.h"
#include "core/util/staged_output.h"

namespace fowtccd::cli {

int RunLinearize() {
  if (FlagGiven("threads") && !(FLAGS_threads >= 0 && FLAGS_threads <= 1024)) {
    throw FlagError("threads", "expected 0 (all hardware threads) .. 1024, got " +
                                   std::to_string(FLAGS_threads));
  }
  const StudyConfig config = LoadConfigFromFlags();
  StagedOutput out(OutFromFlags());
  BuildOptions options;
  options.threads = FlagGiven("threads") ? FLAGS_threads : config.linearization.threads;
  const double t0 = SteadySeconds();
  const ModelDatabase db =
      BuildModelDatabase(config, LoadRotorPerformance(config), options);
  const double elapsed =
      (SteadySeconds() - t0);
  nlohmann::json unstable = nlohmann::json::array();
  nlohmann::json failed = nlohmann::json::array();
  int n_dyn_unstable = 0;
  for (const DesignModels& d : db.designs) {
    nlohmann::json entry = {{"column_spacing_m", d.column_spacing_m},
                            {"column_diameter_m", d.column_diameter_m},
                            {"reason", d.reason}};
    if (d.status == DesignStatus::kStaticallyUnstable) unstable.push_back(entry);
    if (d.status == DesignStatus::kTrimFailed) failed.push_back(entry);
    for (const LinearModel& m : d.models) {
      if (AnalyzeModes(m.A).max_real_part > 0) ++n_dyn_unstable;
    }
  }
  nlohmann::json summary = {
      {"n_models", db.CountModels()},
      {"n_designs", db.designs.size()},
      {"n_wind_speeds", db.wind_speeds_mps.size()},
      {"n_unstable", unstable.size()},
      {"unstable_designs", unstable},
      {"n_trim_failed", failed.size()},
      {"trim_failed_designs", failed},
      {"n_models_with_unstable_A", n_dyn_unstable},
      {"elapsed_s", elapsed},
      {"threads", options.threads},
      {"database", "linear_models.json"}};
  out.Add("linear_models.json", ModelDatabaseToJson(db));
  out.Add("summary.json", SummaryText(summary));
  out.Commit();
  std::cerr << "fowtccd linearize: " << db.CountModels() << " models, "
            << unstable.size() << " statically unstable design(s), "
            << failed.size() << " untrimmable, " << elapsed << " s\n";
  for (const auto& u : unstable) {
    std::cerr << "  unstable: c_s=" << u["column_spacing_m"].get<double>()
              << " m, c_d=" << u["column_diameter_m"].get<double>() << " m: "
              << u["reason"].get<std::string>() << "\n";
  }
  return 0;
}

}  // namespace fowtccd::cli
