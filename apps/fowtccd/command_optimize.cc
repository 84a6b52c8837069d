// fowtccd optimize: the surrogate-guided outer loop (core/outer/optimizer.h)
// on the plant problem (core/outer/plant_problem.h), every plant evaluated
// through the results store the sweep uses, so plants a sweep or an earlier
// run stored are reused. One optimization per pitch limit of --theta-max-deg,
// one after another, each with its own surrogates, all over the one store.
// This file parses the flags, runs the plants here or over MPI ranks, and
// writes history.csv, summary.json and the plot data.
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
              "--out's results.sqlite at these limits, e.g. a coarse sweep's; per pitch "
              "limit, its own plants) (default: 4x4)");
DEFINE_int32(budget, 40,
             "optimize: plant evaluations per pitch limit, the initial design included, "
             "1..2000 (default: 40)");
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
  std::vector<double> thetas;  // --theta-max-deg, in the order given
  double omega = 0;
  OptimizerOptions options;               // its initial design: initials[k]
  std::vector<Eigen::MatrixXd> initials;  // per pitch limit (rank 0)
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

// Refuses an initial design without an admissible plant or with more than
// --budget of them; `at` names its pitch limit ("" when it has none).
void CheckInitial(const Setup& s, const Eigen::MatrixXd& initial, const std::string& at) {
  // The initial design's admissible plants are all evaluated first.
  int usable = 0;
  for (Eigen::Index i = 0; i < initial.rows(); ++i) {
    usable += DesignAdmissible(s.config, s.rotor, initial(i, 0), initial(i, 1));
  }
  if (usable == 0) {
    throw FlagError("initial", "no plant of the initial design '" + FLAGS_initial + "'" + at +
                                   " is statically stable and trimmable");
  }
  if (usable > FLAGS_budget) {
    throw FlagError("budget", "the initial design '" + FLAGS_initial + "'" + at + " has " +
                                  std::to_string(usable) + " admissible plants, more than " +
                                  std::to_string(FLAGS_budget) + " evaluations");
  }
}

// Rank 0: the folder, the store and the initial designs' admissible counts.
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
    // Per pitch limit, the plants stored at that limit (theta is part of a
    // plant's key: a plant of another limit is another plant).
    open();
    for (double theta : s->thetas) {
      Eigen::MatrixXd initial = StoredDesigns(*s->store, theta, s->omega, s->lo, s->hi);
      if (initial.rows() == 0) {
        throw FlagError("initial", "store: " + store_path + " holds no plant at theta " +
                                       Num(theta) + " deg, omega " + Num(s->omega) +
                                       " rad/s inside the plant box");
      }
      CheckInitial(*s, initial,
                   s->thetas.size() > 1 ? " at theta " + Num(theta) + " deg" : "");
      s->initials.push_back(std::move(initial));
    }
  } else {
    CheckInitial(*s, s->initials.front(), "");  // the same design at every limit
  }
  if (FLAGS_plot) s->script = ScriptPath("plot_optimize.py");
  if (FLAGS_plot && !fs::exists(s->script)) throw FlagError("plot", s->script + " not found");
  if (!from_store) open();
}

// Every rank: the flags and the rotor; rank 0 also the folder and store.
void SetUpFromFlags(const MpiSession& mpi, Setup* s) {
  s->config = LoadConfigFromFlags();
  s->dir = OutFromFlags();
  s->thetas = ThetaMaxListFromFlags(s->config.constraints.platform_pitch_max_deg);
  s->omega = OmegaMaxFromFlags().value_or(s->config.constraints.gen_speed_max_radps);
  s->costed = CostedFromFlags(s->config);
  OptionsFromFlags(mpi.size(), mpi.local_size(), s);
  PlantBox(s->config, &s->lo, &s->hi);
  if (FLAGS_initial != "store") {
    s->initials.assign(s->thetas.size(), InitialFromFlags(s->lo, s->hi));
  }
  s->rotor = LoadRotorPerformance(s->config);
  if (mpi.rank() == 0) OpenStoreAndInitial(s);
}

// With several pitch limits, history.csv, surrogate_map.csv and
// stored_plants.csv end in a theta_max_deg column; with one they are as
// before the list.
bool SeveralLimits(const Setup& s) { return s.thetas.size() > 1; }

std::string LimitColumn(const Setup& s, const char* text) {
  return SeveralLimits(s) ? text : "";
}

// "theta 4 deg (2/5): " with several pitch limits, "" with one.
std::string LimitLabel(const Setup& s, std::size_t k) {
  if (!SeveralLimits(s)) return "";
  return "theta " + Num(s.thetas[k]) + " deg (" + std::to_string(k + 1) + "/" +
         std::to_string(s.thetas.size()) + "): ";
}

// history.csv's rows of one limit's run; `tail` its theta_max_deg field
// (",T", or "" with one limit).
std::string HistoryRows(const OptimizerResult& r, const std::string& tail) {
  std::ostringstream csv;
  for (const OptimizerSample& s : r.history) {
    const bool finite = std::isfinite(s.outcome.objective);
    const bool proposed = s.iteration > 0;
    csv << s.iteration << "," << Csv(s.x(0)) << "," << Csv(s.x(1)) << ","
        << CsvOrEmpty(true, s.outcome.objective) << "," << (finite ? 1 : 0) << ","
        << CsvOrEmpty(proposed && !std::isnan(s.predicted), s.predicted) << ","
        << CsvOrEmpty(proposed && !std::isnan(s.predicted_sd), s.predicted_sd) << ","
        << CsvOrEmpty(proposed, s.expected_improvement) << ","
        << std::count(s.outcome.case_feasible.begin(), s.outcome.case_feasible.end(), false)
        << tail << "\n";
  }
  return csv.str();
}

// summary.json's entry of one pitch limit: its optimum (the best evaluated
// plant; nulls when none has a finite LCOE) and its optimization's counts.
nlohmann::json LimitJson(double theta, const OptimizerResult& r, const PlantProblem& plants,
                         double elapsed_s) {
  nlohmann::json j = {{"theta_max_deg", theta}, {"cs_m", nullptr},       {"cd_m", nullptr},
                      {"lcoe_per_MWh", nullptr}, {"aep_MWh", nullptr}, {"capex_per_kW", nullptr}};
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
  return j;
}

// One pitch limit's optimization, as the files need it once its problem is
// gone.
struct LimitRun {
  nlohmann::json entry;  // summary.json's optimum[k]
  std::string history;   // history.csv's rows
  std::string map, stored;  // --plot: surrogate_map.csv's, stored_plants.csv's rows
  long long evaluations = 0, reused = 0, solves = 0;
};

// --plot's rows of one limit: the surrogate's LCOE on a kMapPoints^2
// lattice and every stored plant of these settings (a sweep's grid among
// them) at this limit and omega, with the run's cost factors.
void PlotRows(const Setup& s, double theta, const std::string& tail, const OptimizerResult& r,
              const PlantProblem& plants, LimitRun* run) {
  std::ostringstream map;
  const std::vector<double> gs = AxisGrid{s.lo(0), s.hi(0), kMapPoints}.Values();
  const std::vector<double> gd = AxisGrid{s.lo(1), s.hi(1), kMapPoints}.Values();
  for (double cs : gs) {
    for (double cd : gd) {
      const bool ok = plants.problem().admissible(Eigen::Vector2d(cs, cd));
      const double f = ok && r.predict ? r.predict(Eigen::Vector2d(cs, cd)) : std::nan("");
      map << Csv(cs) << "," << Csv(cd) << "," << CsvOrEmpty(std::isfinite(f) || std::isinf(f), f)
          << "," << (ok ? 1 : 0) << tail << "\n";
    }
  }
  std::ostringstream stored;
  for (const PlantRecord& p : s.store->Plants(s.store->hash())) {
    if (p.key.theta_max_deg != theta || p.key.omega_max_radps != s.omega) continue;
    const double f = p.design_feasible ? plants.EconomicsOf(p).lcoe_per_MWh
                                       : std::numeric_limits<double>::infinity();
    stored << Csv(p.key.cs_m) << "," << Csv(p.key.cd_m) << "," << (p.design_feasible ? 1 : 0)
           << "," << CsvOrEmpty(p.design_feasible, f) << tail << "\n";
  }
  run->map = map.str();
  run->stored = stored.str();
}

// Pitch limit k's optimization over the store, its own surrogates; stdout
// its optimum, stderr its progress and count (times since the run's start
// t0).
LimitRun OptimizeAtLimit(Setup& s, std::size_t k, const StorePlants& store_plants, double t0) {
  const double theta = s.thetas[k];
  const double t = SteadySeconds();
  const std::string label = LimitLabel(s, k);
  const PlantProblem plants(s.config, s.costed, s.rotor, &*s.store, theta, s.omega, store_plants);
  OptimizerOptions options = s.options;
  options.initial = s.initials[k];
  options.on_progress = [&](const OptimizerProgress& p) {
    std::cerr << "fowtccd optimize: " << label << "iteration " << p.iteration << ", "
              << p.evaluations << " plant evaluations, incumbent " << Fixed(p.incumbent, 4)
              << " $/MWh, max EI " << (std::isnan(p.max_ei) ? "-" : Num(p.max_ei))
              << " $/MWh, " << Fixed(SteadySeconds() - t0, 1) << " s\n";
  };
  const OptimizerResult r = RunOptimizer(plants.problem(), options);
  const std::string tail = SeveralLimits(s) ? "," + Csv(theta) : "";
  LimitRun run;
  run.entry = LimitJson(theta, r, plants, SteadySeconds() - t);
  run.history = HistoryRows(r, tail);
  run.evaluations = static_cast<long long>(r.history.size());
  run.reused = r.reused;
  run.solves = plants.inner_solves();
  if (FLAGS_plot) PlotRows(s, theta, tail, r, plants, &run);
  if (r.x.size()) {
    std::cout << "optimum " << Fixed(r.objective, 4) << " $/MWh at c_s " << Fixed(r.x(0), 3)
              << " m, c_d " << Fixed(r.x(1), 3) << " m (theta " << Num(theta) << " deg)\n";
  } else {
    std::cout << "no design with a finite LCOE (theta " << Num(theta) << " deg)\n";
  }
  std::cerr << "fowtccd optimize: " << label << run.evaluations << " plant evaluations ("
            << run.reused << " reused, " << run.solves << " solves), stop: "
            << OptimizerStopName(r.stop) << ", " << Fixed(SteadySeconds() - t0, 1) << " s\n";
  return run;
}

// summary.json: the run's totals and settings, and `optimum`, one entry per
// pitch limit in the order given; with one limit its entry's fields are
// also at the top level (the layout before the list).
nlohmann::json SummaryJson(const Setup& s, const std::vector<LimitRun>& runs, int ranks,
                           double elapsed_s) {
  nlohmann::json j = runs.size() == 1 ? runs.front().entry : nlohmann::json::object();
  nlohmann::json optima = nlohmann::json::array();
  long long evaluations = 0, reused = 0, solves = 0;
  for (const LimitRun& run : runs) {
    optima.push_back(run.entry);
    evaluations += run.evaluations;
    reused += run.reused;
    solves += run.solves;
  }
  j["optimum"] = optima;
  j["plant_evaluations"] = evaluations;
  j["inner_solves"] = solves;
  j["reused"] = reused;
  j["elapsed_s"] = elapsed_s;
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

// history.csv, summary.json and, with --plot, the plot data and
// scripts/plot_optimize.py's maps (one per pitch limit).
void WriteOutputs(const Setup& s, const std::vector<LimitRun>& runs, int ranks,
                  double elapsed_s) {
  std::string history =
      "iteration,cs_m,cd_m,lcoe_per_MWh,feasible,predicted_lcoe,predicted_sd,"
      "expected_improvement,n_infeasible_cases" +
      LimitColumn(s, ",theta_max_deg") + "\n";
  for (const LimitRun& run : runs) history += run.history;
  ReplaceFileDurably(s.dir, "history.csv", history);
  ReplaceFileDurably(s.dir, "summary.json",
                     SummaryText(SummaryJson(s, runs, ranks, elapsed_s)));
  if (SeveralLimits(s)) {
    long long evaluations = 0, reused = 0, solves = 0;
    for (const LimitRun& run : runs) {
      evaluations += run.evaluations;
      reused += run.reused;
      solves += run.solves;
    }
    std::cerr << "fowtccd optimize: " << runs.size() << " pitch limits, " << evaluations
              << " plant evaluations (" << reused << " reused, " << solves << " solves), "
              << Fixed(elapsed_s, 1) << " s\n";
  }
  if (!FLAGS_plot) return;
  std::string map = "cs_m,cd_m,predicted_lcoe,admissible" + LimitColumn(s, ",theta_max_deg") + "\n";
  std::string stored =
      "cs_m,cd_m,feasible,lcoe_per_MWh" + LimitColumn(s, ",theta_max_deg") + "\n";
  for (const LimitRun& run : runs) {
    map += run.map;
    stored += run.stored;
  }
  ReplaceFileDurably(s.dir, "surrogate_map.csv", map);
  ReplaceFileDurably(s.dir, "stored_plants.csv", stored);
  RunPlotScript("/usr/bin/python3 '" + s.script + "' '" + s.dir + "'",
                "scripts/plot_optimize.py", "history.csv and summary.json");
}

// One plant evaluation on s.threads threads per process, by an evaluator at
// the plant's limits, built when its first plant needs solving; warm starts
// from the nearest plant this process evaluated at those limits in this
// run. The pitch limits are optimized one after another, so a plant at
// other limits drops the evaluator and warm starts (a few MB a plant) of
// the previous ones.
class PlantEvaluations {
 public:
  explicit PlantEvaluations(const Setup& s) : s_(s) {}

  EvaluatedPlant operator()(const PlantKey& key) {
    if (!evaluator_ || key.theta_max_deg != theta_ || key.omega_max_radps != omega_) {
      evaluator_.reset();
      done_.clear();
      PlantEvaluatorOptions o;
      o.theta_max_deg = key.theta_max_deg;
      o.omega_max_radps = key.omega_max_radps;
      o.plant_model = PlantModel::kDirect;
      o.threads = s_.threads;
      evaluator_ = std::make_unique<PlantEvaluator>(s_.config, o);
      theta_ = key.theta_max_deg;
      omega_ = key.omega_max_radps;
    }
    const PlantEvaluation* warm =
        warm_start_ ? NearestEvaluated(done_, s_.config.plant_grid, key.cs_m, key.cd_m) : nullptr;
    PlantEvaluation e = evaluator_->Evaluate(key.cs_m, key.cd_m, warm);
    e.record.key = key;
    EvaluatedPlant out{e.record, StoredSummary(e.economics), nullptr};
    if (warm_start_) done_.push_back(std::move(e));
    return out;
  }

 private:
  const Setup& s_;
  const bool warm_start_ = FLAGS_warm_start;
  std::unique_ptr<PlantEvaluator> evaluator_;
  double theta_ = 0, omega_ = 0;  // evaluator_'s limits
  std::vector<PlantEvaluation> done_;
};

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

  PlantEvaluations evaluations(s);
  const Evaluate evaluate_plant = [&](const PlantKey& key, const EvaluatedPlant*) {
    return evaluations(key);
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

  // The pitch limits one after another, each its own problem and surrogates.
  std::vector<LimitRun> runs;
  try {
    for (std::size_t k = 0; k < s.thetas.size(); ++k) {
      runs.push_back(OptimizeAtLimit(s, k, store_plants, t0));
    }
  } catch (const std::exception& e) {
    if (!pool) throw;
    AbortJob(mpi, "fowtccd optimize", e);  // the other ranks wait for work
  }
  if (pool) pool->Close();
  WriteOutputs(s, runs, mpi.size(), SteadySeconds() - t0);
  return 0;
}

}  // namespace fowtccd::cli
