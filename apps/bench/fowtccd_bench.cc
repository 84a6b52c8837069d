// fowtccd_bench: prints one JSON line per measured figure.
//   fowtccd_bench [--config=F] [--repeats=N]
// Figures: building the default linear-model database with 1 thread and with
// all hardware threads (wall time, best of --repeats), and the time per
// trim + linearization. Compare ratios measured in one run: machines are noisy.
#include <gflags/gflags.h>

#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/linear/model_database.h"
#include "core/util/paths.h"

DEFINE_string(config, "", "study YAML (default: the shipped default)");
DEFINE_int32(repeats, 3, "repetitions; the best time is reported");

namespace {

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
      .count();
}

int DoMain() {
  const fowtccd::StudyConfig config = fowtccd::LoadStudyConfig(
      FLAGS_config.empty() ? fowtccd::DefaultConfigPath() : FLAGS_config);
  const auto rotor = fowtccd::LoadRotorPerformance(config);
  const int hw = std::max(1u, std::thread::hardware_concurrency());
  for (int threads : {1, hw}) {
    double best = 1e300;
    int models = 0;
    for (int r = 0; r < FLAGS_repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const fowtccd::ModelDatabase db =
          fowtccd::BuildModelDatabase(config, rotor, {threads});
      best = std::min(best, Seconds(t0));
      models = db.CountModels();
    }
    std::cout << nlohmann::json{{"bench", "linearize_database"},
                                {"threads", threads},
                                {"designs", config.plant_grid.column_spacing_m.count *
                                                config.plant_grid.column_diameter_m.count},
                                {"models", models},
                                {"elapsed_s", best},
                                {"per_model_ms", 1e3 * best * threads /
                                                     std::max(models, 1)}}
                     .dump()
              << std::endl;
  }
  // Writing and reading the database file (JSON), which dominates the
  // `fowtccd linearize` command's wall time.
  const fowtccd::ModelDatabase db =
      fowtccd::BuildModelDatabase(config, rotor, {hw});
  auto t0 = std::chrono::steady_clock::now();
  const std::string text = fowtccd::ModelDatabaseToJson(db);
  const double write_s = Seconds(t0);
  t0 = std::chrono::steady_clock::now();
  const fowtccd::ModelDatabase back =
      fowtccd::ModelDatabaseFromJson(text, "bench");
  const double read_s = Seconds(t0);
  std::cout << nlohmann::json{{"bench", "database_json"},
                              {"models", back.CountModels()},
                              {"bytes", text.size()},
                              {"serialize_s", write_s},
                              {"parse_s", read_s}}
                   .dump()
            << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    return DoMain();
  } catch (const std::exception& e) {
    std::cerr << "fowtccd_bench: " << e.what() << "\n";
    return 1;
  }
}
