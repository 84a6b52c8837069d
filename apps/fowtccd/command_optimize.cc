// fowtccd optimize: the surrogate-guided outer loop (core/outer/optimizer.h)
// on the plant problem (core/outer/plant_problem.h), every plant evaluated
// through the results store the sweep uses, so plants a sweep or an earlier
// run stored are reused. This file parses the flags, runs the plants here or
// over MPI ranks, and writes history.csv, summary.json and the plot data.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "apps/fowtccd/cli_common.h"
#include "apps/fowtccd/commands.h"
#include "apps/mpi/mpi_session.h"
#include "apps/mpi/plant_pool.h"
#include "core/model/fowt_model.h"
#include "core/outer/optimizer.h"
#include "core/outer/outer_loop_policy.h"
#include "core/outer/plant_evaluation.h"
#include "core/outer/plant_problem.h"
#include "core/outer/progress.h"
#include "core/outer/results_store.h"
#include "core/outer/sweep.h"
#include "core/util/error.h"
#include "core/util/paths.h"
#include "core/util/staged_output.h"
#include "core/util/text.h"

DEFINE_string(surrogate, "kriging",
              "optimize: kriging (expected improvement) or rbf (cubic RBF, distance-based "
              "exploration score) (default: kriging)");
DEFINE_string(model, "cases",
              "optimize: cases (a surrogate of each wind case's power and a feasibility "
              "classifier per case, LCOE = annual cost / AEP) or lcoe (one surrogate of the "
              "LCOE, the naive baseline) (default: cases)");
DEFINE_string(initial, "4x4",
              "optimize: initial design, NSxND grid over the plant box, lhs:N (a Latin "
              "hypercube of N points, fixed seed) or store (every plant stored in "
              "--out's results.sqlite at these limits, e.g. a coarse sweep's) (default: 4x4)");
DEFINE_int32(budget, 40,
             "optimize: plant evaluations, the initial design included, 1..2000 (default: 40)");
DEFINE_int32(batch, 1,
             "optimize: plants proposed per iteration, q >= 1 (default: the number of MPI "
             "processes, 1 without mpirun)");
DEFINE_double(tolerance, 1e-4,
              "optimize: stop (kriging) when at two consecutive searches the maximum expected "
              "improvement is below this fraction of the incumbent LCOE and no edge bracket "
              "is open (default: 1e-4)");

namespace fowtccd::cli {

namespace {

namespace fs = std::filesystem;

// The Latin hypercube's seed: fixed, so that a rerun asks for the same plants
// (and finds them in the store).
constexpr std::uint64_t kLatinHypercubeSeed = 20240613;
// The largest --budget: every surrogate holds n x n matrices of the n
// plants evaluated (2,000: 32 MB each, one per wind case and classifier),
// and the studies need dozens; 100,000 would need 80 GB a matrix.
constexpr int kMaxBudget = 2000;
// The plot's surrogate map: points per axis of the plant box.
constexpr int kMapPoints = 61;

// --initial (not "store"): the initial design over the plant box.
Eigen::MatrixXd InitialFromFlags(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const std::string v = FLAGS_initial;
  const auto count = [](const std::string& t, int* n) {
    if (t.empty() || t.size() > 4 || t.find_first_not_of("0123456789") != std::string::npos) {
      return false;
    }
    *n = std::stoi(t);
    return true;
  };
  int a = 0, b = 0;
  // No design larger than the largest budget is built (9999x9999 would be
  // 10^8 points before the budget check refuses it).
  const auto bounded = [&](long long points) {
    if (points > kMaxBudget) {
      throw FlagError("initial", "'" + v + "' has " + std::to_string(points) +
                                     " points, more than the largest budget (" +
                                     std::to_string(kMaxBudget) + ")");
    }
  };
  if (v.rfind("lhs:", 0) == 0 && count(v.substr(4), &a) && a >= 2) {
    bounded(a);
    return LatinHypercube(lo, hi, a, kLatinHypercubeSeed);
  }
  const size_t x = v.find('x');
  if (x != std::string::npos && count(v.substr(0, x), &a) && count(v.substr(x + 1), &b) &&
      a >= 1 && b >= 1) {
    bounded(static_cast<long long>(a) * b);
    return GridDesign(lo, hi, a, b);
  }
  throw FlagError("initial",
                  "expected NSxND (counts >= 1, e.g. 4x4), lhs:N (N >= 2) or store, got '" + v +
                      "'");
}

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return std::isnan(v) ? "-" : "inf";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// What the flags and the folder give, checked before any model is built.
struct Setup {
  StudyConfig config, costed;
  std::string dir, script;
  double theta = 0, omega = 0;
  OptimizerOptions options;
  int threads = 1;
  Eigen::Vector2d lo, hi;
  std::shared_ptr<const RotorPerformance> rotor;
  std::optional<FolderLock> lock;     // rank 0: the one writer of the folder
  std::optional<ResultsStore> store;  // rank 0
};

// The optimizer's flags (--surrogate, --model, --budget, --batch,
// --tolerance) and --threads; `ranks` processes, `local_ranks` on this host.
void OptionsFromFlags(int ranks, int local_ranks, Setup* s) {
  OptimizerOptions& o = s->options;
  o.surrogate = ForFlag("surrogate", [] { return ParseOptimizerSurrogate(FLAGS_surrogate); });
  if (FLAGS_model != "cases" && FLAGS_model != "lcoe") {
    throw FlagError("model", "expected cases or lcoe, got '" + FLAGS_model + "'");
  }
  o.model = FLAGS_model == "cases" ? OptimizerModel::kCases : OptimizerModel::kSingle;
  if (FLAGS_budget < 1 || FLAGS_budget > kMaxBudget) {
    throw FlagError("budget", "expected 1.." + std::to_string(kMaxBudget) +
                                  " plant evaluations, got " + std::to_string(FLAGS_budget));
  }
  o.budget = FLAGS_budget;
  // Default: one plant per process, so every process has work.
  o.batch = FlagGiven("batch") ? FLAGS_batch : ranks;
  if (o.batch < 1 || o.batch > 1024) {
    throw FlagError("batch", "expected 1..1024 plants per iteration, got " +
                                 std::to_string(o.batch));
  }
  if (!(FLAGS_tolerance > 0) || !(FLAGS_tolerance < 1)) {
    throw FlagError("tolerance", "expected a fraction in (0, 1), got " + Num(FLAGS_tolerance));
  }
  o.tolerance = FLAGS_tolerance;
  // Default: this host's hardware threads shared by its ranks.
  const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  s->threads = ThreadsFromFlags(std::max(1, hw / local_ranks));
}

// Rank 0: the folder, the store and the initial design's admissible count.
void OpenStoreAndInitial(Setup* s) {
  const std::string store_path = (fs::path(s->dir) / "results.sqlite").string();
  const bool from_store = FLAGS_initial == "store";
  if (from_store && !fs::exists(store_path)) {
    throw FlagError("initial", "store: " + store_path +
                                   " does not exist (sweep into this --out first)");
  }
  const auto open = [&] {
    s->lock.emplace(PrepareOuterLoopFolderForFlag(s->dir));
    s->store.emplace(
        ResultsStore::Open(store_path, OuterLoopSettingsText(ConfigPathFromFlags(), s->config)));
  };
  if (from_store) {
    open();
    s->options.initial = StoredDesigns(*s->store, s->theta, s->omega, s->lo, s->hi);
    if (s->options.initial.rows() == 0) {
      throw FlagError("initial", "store: " + store_path + " holds no plant at theta " +
                                     Num(s->theta) + " deg, omega " + Num(s->omega) +
                                     " rad/s inside the plant box");
    }
  }
  // The initial design's admissible plants are all evaluated first.
  int usable = 0;
  for (Eigen::Index i = 0; i < s->options.initial.rows(); ++i) {
    usable += DesignAdmissible(s->config, s->rotor, s->options.initial(i, 0),
                               s->options.initial(i, 1));
  }
  if (usable == 0) {
    throw FlagError("initial", "no plant of the initial design '" + FLAGS_initial +
                                   "' is statically stable and trimmable");
  }
  if (usable > FLAGS_budget) {
    throw FlagError("budget", "the initial design '" + FLAGS_initial + "' has " +
                                  std::to_string(usable) + " admissible plants, more than " +
                                  std::to_string(FLAGS_budget) + " evaluations");
  }
  s->script = (fs::path(DataDir()).parent_path() / "scripts" / "plot_optimize.py").string();
  if (FLAGS_plot && !fs::exists(s->script)) throw FlagError("plot", s->script + " not found");
  if (!from_store) open();
}

// Every rank: the flags and the rotor; rank 0 also the folder and store.
void SetUpFromFlags(const MpiSession& mpi, Setup* s) {
  s->config = LoadConfigFromFlags();
  s->dir = OutFromFlags();
  s->theta = ThetaMaxFromFlags().value_or(s->config.constraints.platform_pitch_max_deg);
  s->omega = OmegaMaxFromFlags().value_or(s->config.constraints.gen_speed_max_radps);
  s->costed = CostedFromFlags(s->config);
  OptionsFromFlags(mpi.size(), mpi.local_size(), s);
  PlantBox(s->config, &s->lo, &s->hi);
  if (FLAGS_initial != "store") s->options.initial = InitialFromFlags(s->lo, s->hi);
  s->rotor = LoadRotorPerformance(s->config);
  if (mpi.rank() == 0) OpenStoreAndInitial(s);
}

std::string HistoryCsv(const OptimizerResult& r) {
  std::ostringstream csv;
  csv << "iteration,cs_m,cd_m,lcoe_per_MWh,feasible,predicted_lcoe,predicted_sd,"
         "expected_improvement,n_infeasible_cases\n";
  for (const OptimizerSample& s : r.history) {
    const bool finite = std::isfinite(s.outcome.objective);
    const bool proposed = s.iteration > 0;
    csv << s.iteration << "," << Csv(s.x(0)) << "," << Csv(s.x(1)) << ","
        << CsvOrEmpty(true, s.outcome.objective) << "," << (finite ? 1 : 0) << ","
        << CsvOrEmpty(proposed && !std::isnan(s.predicted), s.predicted) << ","
        << CsvOrEmpty(proposed && !std::isnan(s.predicted_sd), s.predicted_sd) << ","
        << CsvOrEmpty(proposed, s.expected_improvement) << ","
        << std::count(s.outcome.case_feasible.begin(), s.outcome.case_feasible.end(), false)
        << "\n";
  }
  return csv.str();
}

nlohmann::json SummaryJson(const Setup& s, const OptimizerResult& r, const PlantProblem& plants,
                           int ranks, double elapsed_s) {
  nlohmann::json j = {{"cs_m", nullptr}, {"cd_m", nullptr}, {"lcoe_per_MWh", nullptr},
                      {"aep_MWh", nullptr}, {"capex_per_kW", nullptr}};
  if (r.x.size()) {
    const PlantEconomics* e = plants.EvaluatedEconomics(r.x(0), r.x(1));
    if (!e) throw std::logic_error("optimize: the optimum's economics are missing");
    j["cs_m"] = r.x(0);
    j["cd_m"] = r.x(1);
    j["lcoe_per_MWh"] = e->lcoe_per_MWh;
    j["aep_MWh"] = e->aep_MWh;
    j["capex_per_kW"] = e->capex_per_kW;
  }
  j["plant_evaluations"] = r.history.size();
  j["inner_solves"] = plants.inner_solves();
  j["reused"] = r.reused;
  j["elapsed_s"] = elapsed_s;
  j["loo_rmse_per_MWh"] = Finite(r.loo_rmse);
  j["stop_reason"] = OptimizerStopName(r.stop);
  j["iterations"] = r.iterations;
  j["max_expected_improvement_per_MWh"] = Finite(r.max_ei);
  j["inadmissible_initial"] = r.inadmissible_initial;
  j["final_fits"] = {{"surrogates", r.fits.surrogates},
                     {"nugget_raised", r.fits.nugget_raised},
                     {"max_nugget", r.fits.max_nugget},
                     {"merged_duplicates", r.fits.merged_duplicates},
                     {"failed_fits", r.fits.failed_fits},
                     {"min_rcond", Finite(r.fits.min_rcond)}};
  j["theta_max_deg"] = s.theta;
  j["omega_max_radps"] = s.omega;
  j["cost_factors"] = {s.costed.cost.spacing_cost_factor, s.costed.cost.diameter_cost_factor};
  j["surrogate"] = FLAGS_surrogate;
  j["model"] = FLAGS_model;
  j["initial"] = FLAGS_initial;
  j["budget"] = FLAGS_budget;
  j["batch"] = s.options.batch;
  j["ranks"] = ranks;
  j["warm_start"] = FLAGS_warm_start;
  j["tolerance"] = FLAGS_tolerance;
  j["settings_hash"] = s.store->hash();
  return j;
}

// --plot: the surrogate's LCOE on a kMapPoints^2 lattice and every stored
// plant of these settings (a sweep's grid among them) at these limits and
// cost factors, then scripts/plot_optimize.py.
void WritePlot(const Setup& s, const OptimizerResult& r, const PlantProblem& plants) {
  std::ostringstream map;
  map << "cs_m,cd_m,predicted_lcoe,admissible\n";
  const std::vector<double> gs = AxisGrid{s.lo(0), s.hi(0), kMapPoints}.Values();
  const std::vector<double> gd = AxisGrid{s.lo(1), s.hi(1), kMapPoints}.Values();
  for (double cs : gs) {
    for (double cd : gd) {
      const bool ok = plants.problem().admissible(Eigen::Vector2d(cs, cd));
      const double f = ok && r.predict ? r.predict(Eigen::Vector2d(cs, cd)) : std::nan("");
      map << Csv(cs) << "," << Csv(cd) << "," << CsvOrEmpty(std::isfinite(f) || std::isinf(f), f)
          << "," << (ok ? 1 : 0) << "\n";
    }
  }
  std::ostringstream stored;
  stored << "cs_m,cd_m,feasible,lcoe_per_MWh\n";
  for (const PlantRecord& p : s.store->Plants(s.store->hash())) {
    if (p.key.theta_max_deg != s.theta || p.key.omega_max_radps != s.omega) continue;
    const double f = p.design_feasible ? plants.EconomicsOf(p).lcoe_per_MWh
                                       : std::numeric_limits<double>::infinity();
    stored << Csv(p.key.cs_m) << "," << Csv(p.key.cd_m) << "," << (p.design_feasible ? 1 : 0)
           << "," << CsvOrEmpty(p.design_feasible, f) << "\n";
  }
  ReplaceFileDurably(s.dir, "surrogate_map.csv", map.str());
  ReplaceFileDurably(s.dir, "stored_plants.csv", stored.str());
  RunPlotScript("/usr/bin/python3 '" + s.script + "' '" + s.dir + "'",
                "scripts/plot_optimize.py", "history.csv and summary.json");
}

}  // namespace

int RunOptimize() {
  const double t0 = SteadySeconds();
  // Under an MPI launcher every rank checks the flags and builds the
  // problem; rank 0 alone touches the folder and the store and runs the
  // optimizer, the other ranks evaluate the plants it hands out.
  const MpiSession mpi;
  const bool root = mpi.rank() == 0;
  Setup s;
  if (const std::optional<int> rc =
          SetUpOnEveryRank(mpi, "fowtccd optimize", [&] { SetUpFromFlags(mpi, &s); })) {
    return *rc;
  }

  // One plant evaluation, on s.threads threads per process; warm starts from
  // the nearest plant this process evaluated in this run.
  PlantEvaluatorOptions eo;
  eo.theta_max_deg = s.theta;
  eo.omega_max_radps = s.omega;
  eo.plant_model = PlantModel::kDirect;
  eo.threads = s.threads;
  std::unique_ptr<PlantEvaluator> evaluator;
  std::vector<PlantEvaluation> done;
  const bool warm_start = FLAGS_warm_start;
  const Evaluate evaluate_plant = [&](const PlantKey& key, const EvaluatedPlant*) {
    if (!evaluator) evaluator = std::make_unique<PlantEvaluator>(s.config, eo);
    const PlantEvaluation* warm =
        warm_start ? NearestEvaluated(done, s.config.plant_grid, key.cs_m, key.cd_m) : nullptr;
    PlantEvaluation e = evaluator->Evaluate(key.cs_m, key.cd_m, warm);
    e.record.key = key;
    EvaluatedPlant out{e.record, StoredSummary(e.economics), nullptr};
    if (warm_start) done.push_back(std::move(e));
    return out;
  };
  const PlantJob job = [&](std::size_t index, const PlantKey& key) {
    const double t = SteadySeconds();
    EvaluatedPlant e = evaluate_plant(key, nullptr);
    return PlantMessage{index, std::move(e.record), e.summary, SteadySeconds() - t};
  };
  if (!root) {
    ServePlants(mpi, job, "fowtccd optimize");
    return 0;
  }
  std::optional<PlantPool> pool;
  if (mpi.size() > 1) pool.emplace(mpi, "fowtccd optimize");
  ResultsStore& store = *s.store;
  const std::string hash = store.hash();

  // A batch's plants not stored yet: evaluated here, or spread over the
  // processes of an MPI job, and stored as each finishes.
  const StorePlants store_plants = [&](const std::vector<PlantKey>& keys) {
    if (!pool) {
      fowtccd::RunSweep(keys, &store, hash, evaluate_plant, SweepOptions{}, nullptr);
      return;
    }
    SweepWriter writer(keys, &store, hash, nullptr);
    const std::vector<std::size_t> pending = writer.pending();
    std::vector<PlantKey> todo;
    for (std::size_t i : pending) todo.push_back(keys[i]);
    pool->Run(todo, job, [&](const PlantMessage& m, int) {
      writer.Store(pending[m.index], m.record, m.summary, m.evaluate_s);
    });
  };
  const PlantProblem plants(s.config, s.costed, s.rotor, &store, s.theta, s.omega, store_plants);

  s.options.on_progress = [&](const OptimizerProgress& p) {
    std::cerr << "fowtccd optimize: iteration " << p.iteration << ", " << p.evaluations
              << " plant evaluations, incumbent " << Fixed(p.incumbent, 4)
              << " $/MWh, max EI " << (std::isnan(p.max_ei) ? "-" : Num(p.max_ei))
              << " $/MWh, " << Fixed(SteadySeconds() - t0, 1) << " s\n";
  };
  OptimizerResult r;
  try {
    r = RunOptimizer(plants.problem(), s.options);
  } catch (const std::exception& e) {
    if (!pool) throw;
    AbortJob(mpi, "fowtccd optimize", e);  // the other ranks wait for work
  }
  if (pool) pool->Close();

  const double elapsed = SteadySeconds() - t0;
  ReplaceFileDurably(s.dir, "history.csv", HistoryCsv(r));
  ReplaceFileDurably(s.dir, "summary.json",
                     SummaryJson(s, r, plants, mpi.size(), elapsed).dump(2) + "\n");
  if (r.x.size()) {
    std::cout << "optimum " << Fixed(r.objective, 4) << " $/MWh at c_s " << Fixed(r.x(0), 3)
              << " m, c_d " << Fixed(r.x(1), 3) << " m (theta " << Num(s.theta) << " deg)\n";
  } else {
    std::cout << "no design with a finite LCOE\n";
  }
  std::cerr << "fowtccd optimize: " << r.history.size() << " plant evaluations (" << r.reused
            << " reused, " << plants.inner_solves() << " solves), stop: "
            << OptimizerStopName(r.stop) << ", " << Fixed(elapsed, 1) << " s\n";
  if (FLAGS_plot) WritePlot(s, r, plants);
  return 0;
}

}  // namespace fowtccd::cli
