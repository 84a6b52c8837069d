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

#include <filesystem>

#include "core/io/matlab_lpv.h"
#include "core/io/openfast_lin.h"
#include "core/linear/model_database.h"
#include "core/lpv/lpv_model.h"
#include "core/lpv/plant_grid.h"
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

  // LPV evaluation over a 2,500-node horizon (issue #3 target <= 2 ms).
  auto bench_lpv = [&](const fowtccd::LinearModelSet& set, const char* name) {
    const fowtccd::LpvModel lpv = fowtccd::LpvModel::Build(set);
    Eigen::VectorXd w(2500);
    for (int k = 0; k < w.size(); ++k) w(k) = 14 + 3 * std::sin(0.01 * k) + 0.5 * std::sin(0.37 * k);
    fowtccd::LpvBatch batch;
    double best = 1e300;
    for (int r = 0; r < 20 * FLAGS_repeats; ++r) {
      const auto t = std::chrono::steady_clock::now();
      lpv.EvaluateBatch(w, &batch);
      best = std::min(best, Seconds(t));
    }
    std::cout << nlohmann::json{{"bench", "lpv_eval_batch"},
                                {"source", name},
                                {"nodes", w.size()},
                                {"channels", lpv.num_channels()},
                                {"elapsed_s", best}}
                     .dump()
              << std::endl;
  };
  bench_lpv(*fowtccd::DesignModelSet(db.Design(2, 3), "rom"), "rom");
  const std::string shared = fowtccd::SharedDataDir();
  if (std::filesystem::exists(shared + "/weis-lpv/SS2py.mat")) {
    bench_lpv(fowtccd::ReadWeisMat(shared + "/weis-lpv/SS2py.mat"), "SS2py.mat");
  }
  const std::string lin = shared + "/openfast-lin/iea15-umainesemi";
  if (std::filesystem::exists(lin)) {
    double best = 1e300;
    int models = 0;
    for (int r = 0; r < FLAGS_repeats; ++r) {
      const auto t = std::chrono::steady_clock::now();
      models = static_cast<int>(
          fowtccd::ReadLinFolder(lin, fowtccd::LinSelection::PaperDefault()).points.size());
      best = std::min(best, Seconds(t));
    }
    std::cout << nlohmann::json{{"bench", "load_lin_folder"},
                                {"files", 31},
                                {"models", models},
                                {"elapsed_s", best}}
                     .dump()
              << std::endl;
  } else {
    std::cout << nlohmann::json{{"bench", "load_lin_folder"},
                                {"skipped", "no ../shared/data"}}
                     .dump()
              << std::endl;
  }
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
