// fowtccd optimize: the surrogate-guided outer loop (core/outer/optimizer.h)
// over the plant box, every plant evaluated through the results store the
// sweep uses, so plants a sweep or an earlier run stored are reused.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "apps/fowtccd/cli_common.h"
#include "apps/mpi/mpi_session.h"
#include "apps/mpi/plant_pool.h"
#include "apps/fowtccd/commands.h"
#include "core/economics/lcoe.h"
#include "core/linear/model_database.h"
#include "core/model/fowt_model.h"
#include "core/model/platform.h"
#include "core/outer/optimizer.h"
#include "core/outer/outer_loop_policy.h"
#include "core/outer/plant_evaluation.h"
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
DEFINE_int32(budget, 40, "optimize: plant evaluations, the initial design included (default: 40)");
DEFINE_int32(batch, 1,
             "optimize: plants proposed per iteration, q >= 1 (default: the number of MPI "
             "processes, 1 without mpirun)");
DEFINE_double(tolerance, 1e-4,
              "optimize: stop when the maximum expected improvement is below this fraction "
              "of the incumbent LCOE (default: 1e-4)");

namespace fowtccd::cli {

namespace {

namespace fs = std::filesystem;

// --initial: the initial design over the plant box.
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
  if (v.rfind("lhs:", 0) == 0 && count(v.substr(4), &a) && a >= 2) {
    return LatinHypercube(lo, hi, a, 20240613);
  }
  const size_t x = v.find('x');
  if (x != std::string::npos && count(v.substr(0, x), &a) && count(v.substr(x + 1), &b) &&
      a >= 1 && b >= 1) {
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

}  // namespace

int RunOptimize() {
  const double t0 = SteadySeconds();
  // Under an MPI launcher every rank checks the flags and builds the
  // problem; rank 0 alone touches the folder and the store and runs the
  // optimizer, the other ranks evaluate the plants it hands out.
  const MpiSession mpi;
  const bool root = mpi.rank() == 0;
  StudyConfig config, costed;
  std::string dir, script;
  double theta = 0, omega = 0;
  OptimizerSurrogate surrogate = OptimizerSurrogate::kKriging;
  int threads = 1, batch = 1;
  Eigen::Vector2d lo, hi;
  Eigen::MatrixXd initial;
  std::shared_ptr<const RotorPerformance> rotor;
  std::optional<ResultsStore> store;
  // The known constraint: design feasibility (static stability, trim).
  const auto admissible = [&](const Eigen::VectorXd& x) {
    return BuildDesign(config, rotor, x(0), x(1)).status == DesignStatus::kOk;
  };
  const auto setup = [&] {
    // Every flag and the folder are checked before any model is built.
    config = LoadConfigFromFlags();
    dir = OutFromFlags();
    theta = ThetaMaxFromFlags().value_or(config.constraints.platform_pitch_max_deg);
    omega = OmegaMaxFromFlags().value_or(config.constraints.gen_speed_max_radps);
    costed = CostedFromFlags(config);
    surrogate = ForFlag("surrogate", [] { return ParseOptimizerSurrogate(FLAGS_surrogate); });
    if (FLAGS_model != "cases" && FLAGS_model != "lcoe") {
      throw FlagError("model", "expected cases or lcoe, got '" + FLAGS_model + "'");
    }
    if (FLAGS_budget < 1 || FLAGS_budget > 100000) {
      throw FlagError("budget", "expected 1..100000 plant evaluations, got " +
                                    std::to_string(FLAGS_budget));
    }
    // Default: one plant per process, so every process has work.
    batch = FlagGiven("batch") ? FLAGS_batch : mpi.size();
    if (batch < 1 || batch > 1024) {
      throw FlagError("batch", "expected 1..1024 plants per iteration, got " +
                                   std::to_string(batch));
    }
    if (!(FLAGS_tolerance > 0) || !(FLAGS_tolerance < 1)) {
      throw FlagError("tolerance", "expected a fraction in (0, 1), got " + Num(FLAGS_tolerance));
    }
    // Default: this host's hardware threads shared by its ranks.
    const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    threads = ThreadsFromFlags(std::max(1, hw / mpi.local_size()));
    const AxisGrid& acs = config.plant_grid.column_spacing_m;
    const AxisGrid& acd = config.plant_grid.column_diameter_m;
    if (!(acs.min < acs.max) || !(acd.min < acd.max)) {
      throw InputError("plant_grid: optimize needs min < max on both axes");
    }
    lo = Eigen::Vector2d(acs.min, acd.min);
    hi = Eigen::Vector2d(acs.max, acd.max);
    // --initial=store: the plants already stored in DIR at these limits
    // (read below, by rank 0, which alone runs the optimizer).
    const bool from_store = FLAGS_initial == "store";
    if (!from_store) initial = InitialFromFlags(lo, hi);
    rotor = LoadRotorPerformance(config);
    if (!root) return;
    const std::string store_path = (fs::path(dir) / "results.sqlite").string();
    if (from_store) {
      if (!fs::exists(store_path)) {
        throw FlagError("initial", "store: " + store_path +
                                       " does not exist (sweep into this --out first)");
      }
      PrepareOuterLoopFolderForFlag(dir);
      store.emplace(ResultsStore::Open(store_path, OuterLoopSettingsText(ConfigPathFromFlags(), config)));
      std::vector<std::pair<double, double>> sites;
      for (const PlantRecord& p : store->Plants(store->hash())) {
        const PlantKey& k = p.key;
        if (k.theta_max_deg != theta || k.omega_max_radps != omega) continue;
        if (k.cs_m < lo(0) || k.cs_m > hi(0) || k.cd_m < lo(1) || k.cd_m > hi(1)) continue;
        sites.emplace_back(k.cs_m, k.cd_m);
      }
      std::sort(sites.begin(), sites.end());
      if (sites.empty()) {
        throw FlagError("initial", "store: " + store_path + " holds no plant at theta " +
                                       Num(theta) + " deg, omega " + Num(omega) +
                                       " rad/s inside the plant box");
      }
      initial.resize(sites.size(), 2);
      for (size_t i = 0; i < sites.size(); ++i) initial.row(i) << sites[i].first, sites[i].second;
    }
    // The initial design's admissible plants are all evaluated first.
    int usable = 0;
    for (Eigen::Index i = 0; i < initial.rows(); ++i) {
      usable += admissible(initial.row(i).transpose()) ? 1 : 0;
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
    script = (fs::path(DataDir()).parent_path() / "scripts" / "plot_optimize.py").string();
    if (FLAGS_plot && !fs::exists(script)) throw FlagError("plot", script + " not found");
    if (!from_store) {
      PrepareOuterLoopFolderForFlag(dir);
      store.emplace(ResultsStore::Open(store_path, OuterLoopSettingsText(ConfigPathFromFlags(), config)));
    }
  };
  if (const std::optional<int> rc = SetUpOnEveryRank(mpi, "fowtccd optimize", setup)) return *rc;

  // One plant evaluation, on one thread per process; warm starts from the
  // nearest plant this process evaluated in this run.
  PlantEvaluatorOptions eo;
  eo.theta_max_deg = theta;
  eo.omega_max_radps = omega;
  eo.plant_model = PlantModel::kDirect;
  eo.threads = threads;
  std::unique_ptr<PlantEvaluator> evaluator;
  std::vector<PlantEvaluation> done;
  const bool warm_start = FLAGS_warm_start;
  const Evaluate evaluate_plant = [&](const PlantKey& key, const EvaluatedPlant*) {
    if (!evaluator) evaluator = std::make_unique<PlantEvaluator>(config, eo);
    const PlantEvaluation* warm =
        warm_start ? NearestEvaluated(done, config.plant_grid, key.cs_m, key.cd_m) : nullptr;
    PlantEvaluation e = evaluator->Evaluate(key.cs_m, key.cd_m, warm);
    e.record.key = key;
    EvaluatedPlant out;
    out.record = e.record;
    if (e.economics) {
      out.summary = {e.economics->aep_net_MWh, e.economics->capital_per_kw,
                     e.economics->lcoe_per_MWh, e.economics->infeasible_cases};
    } else {
      out.summary.lcoe_per_MWh = std::numeric_limits<double>::infinity();
    }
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
  const std::string hash = store->hash();

  // Economics: the exact capital cost; N(x) and w_k from the same code as
  // every plant's LCOE (a plant with every case at 1 W, one case at 1 W).
  const CapitalCostModel capital = CapitalCostModel::FromConfig(costed);
  const std::vector<double>& means = config.wind_cases.mean_speeds_mps;
  const auto unit_cases = [&](int only) {
    std::vector<CaseResult> cases;
    for (size_t k = 0; k < means.size(); ++k) {
      const bool on = only < 0 || int(k) == only;
      cases.push_back({means[k], on ? 1.0 : 0.0, on});
    }
    return cases;
  };
  OptimizerProblem problem;
  problem.lower = lo;
  problem.upper = hi;
  const std::vector<CaseResult> all_unit = unit_cases(-1);
  problem.numerator = [&](const Eigen::VectorXd& x) {
    const PlantEconomics e = EvaluatePlantEconomics(costed, capital, x(0), x(1), all_unit);
    return e.lcoe_per_MWh * e.aep_net_MWh;
  };
  for (size_t k = 0; k < means.size(); ++k) {
    problem.case_weights.push_back(
        EvaluatePlantEconomics(costed, capital, lo(0), lo(1), unit_cases(k)).aep_net_MWh);
  }
  problem.admissible = admissible;
  // The case powers fall steeply towards the static-stability edge, where
  // the platform's pitch stiffness C_55 goes to zero: their surrogates also
  // see log(1 / C_55) (milliseconds, no trim).
  problem.features = [&](const Eigen::VectorXd& x) {
    const double c55 = ComputePlatform(config, x(0), x(1)).pitch_stiffness_Nmprad;
    Eigen::VectorXd f(1);
    f(0) = c55 > 0 ? -std::log(c55) : -std::log(1e-3);
    return f;
  };

  // A batch through the store: plants stored before are reused, the others
  // evaluated (here, or spread over the processes of an MPI job) and stored
  // as each finishes.
  int inner_solves = 0;
  std::map<std::pair<double, double>, PlantEconomics> economics;  // per evaluated plant
  problem.evaluate = [&](const std::vector<Eigen::VectorXd>& xs) {
    std::vector<PlantKey> keys;
    std::vector<bool> stored;
    for (const Eigen::VectorXd& x : xs) {
      keys.push_back({x(0), x(1), theta, omega});
      stored.push_back(store->HasPlant(hash, keys.back()));
    }
    if (!pool) {
      fowtccd::RunSweep(keys, &*store, hash, evaluate_plant, SweepOptions{}, nullptr);
    } else {
      SweepWriter writer(keys, &*store, hash, nullptr);
      const std::vector<std::size_t> pending = writer.pending();
      std::vector<PlantKey> todo;
      for (std::size_t i : pending) todo.push_back(keys[i]);
      pool->Run(todo, job, [&](const PlantMessage& m, int) {
        writer.Store(pending[m.index], m.record, m.summary, m.evaluate_s);
      });
    }
    std::vector<Outcome> out;
    for (size_t i = 0; i < keys.size(); ++i) {
      const std::optional<PlantRecord> r = store->FindPlant(hash, keys[i]);
      if (!r) throw InputError(store->path() + ": plant missing after its evaluation");
      if (!stored[i]) inner_solves += r->solves.size();
      Outcome o;
      o.reused = stored[i];
      o.objective = std::numeric_limits<double>::infinity();
      o.case_feasible.assign(means.size(), false);
      o.case_value.assign(means.size(), 0.0);
      if (r->design_feasible) {
        const std::vector<CaseResult> cases = CaseResults(*r);
        if (cases.size() != means.size()) {
          throw InputError(store->path() + ": a stored plant has " +
                           std::to_string(cases.size()) + " cases, the config " +
                           std::to_string(means.size()));
        }
        const PlantEconomics e =
            EvaluatePlantEconomics(costed, capital, keys[i].cs_m, keys[i].cd_m, cases);
        economics[{keys[i].cs_m, keys[i].cd_m}] = e;
        o.objective = e.lcoe_per_MWh;
        for (size_t k = 0; k < cases.size(); ++k) {
          o.case_feasible[k] = cases[k].feasible;
          o.case_value[k] = cases[k].avg_power_W;
        }
      }
      out.push_back(o);
    }
    return out;
  };

  OptimizerOptions oo;
  oo.model = FLAGS_model == "cases" ? OptimizerModel::kCases : OptimizerModel::kSingle;
  oo.surrogate = surrogate;
  oo.initial = initial;
  oo.budget = FLAGS_budget;
  oo.batch = batch;
  oo.tolerance = FLAGS_tolerance;
  oo.on_progress = [&](const OptimizerProgress& p) {
    std::cerr << "fowtccd optimize: iteration " << p.iteration << ", " << p.evaluations
              << " plant evaluations, incumbent " << Fixed(p.incumbent, 4)
              << " $/MWh, max EI " << (std::isnan(p.max_ei) ? "-" : Num(p.max_ei))
              << " $/MWh, " << Fixed(SteadySeconds() - t0, 1) << " s\n";
  };
  OptimizerResult r;
  try {
    r = RunOptimizer(problem, oo);
  } catch (const std::exception& e) {
    if (!pool) throw;
    AbortJob(mpi, "fowtccd optimize", e);  // the other ranks wait for work
  }
  if (pool) pool->Close();

  // history.csv and summary.json.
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
  nlohmann::json j = {{"cs_m", nullptr}, {"cd_m", nullptr}, {"lcoe_per_MWh", nullptr},
                      {"aep_MWh", nullptr}, {"capex_per_kW", nullptr}};
  if (r.x.size()) {
    const PlantEconomics& e = economics.at({r.x(0), r.x(1)});
    j["cs_m"] = r.x(0);
    j["cd_m"] = r.x(1);
    j["lcoe_per_MWh"] = e.lcoe_per_MWh;
    j["aep_MWh"] = e.aep_net_MWh;
    j["capex_per_kW"] = e.capital_per_kw;
  }
  const double elapsed = SteadySeconds() - t0;
  j["plant_evaluations"] = r.history.size();
  j["inner_solves"] = inner_solves;
  j["reused"] = r.reused;
  j["elapsed_s"] = elapsed;
  j["loo_rmse_per_MWh"] = Finite(r.loo_rmse);
  j["stop_reason"] = OptimizerStopName(r.stop);
  j["iterations"] = r.iterations;
  j["max_expected_improvement_per_MWh"] = Finite(r.max_ei);
  j["inadmissible_initial"] = r.inadmissible_initial;
  j["final_fits"] = {{"surrogates", r.fits.surrogates},
                     {"nugget_raised", r.fits.nugget_raised},
                     {"max_nugget", r.fits.max_nugget},
                     {"merged_duplicates", r.fits.merged_duplicates},
                     {"min_rcond", Finite(r.fits.min_rcond)}};
  j["theta_max_deg"] = theta;
  j["omega_max_radps"] = omega;
  j["cost_factors"] = {costed.cost.spacing_cost_factor, costed.cost.diameter_cost_factor};
  j["surrogate"] = FLAGS_surrogate;
  j["model"] = FLAGS_model;
  j["initial"] = FLAGS_initial;
  j["budget"] = FLAGS_budget;
  j["batch"] = batch;
  j["ranks"] = mpi.size();
  j["warm_start"] = warm_start;
  j["tolerance"] = FLAGS_tolerance;
  j["settings_hash"] = hash;
  ReplaceFileDurably(dir, "history.csv", csv.str());
  ReplaceFileDurably(dir, "summary.json", j.dump(2) + "\n");
  if (r.x.size()) {
    std::cout << "optimum " << Fixed(r.objective, 4) << " $/MWh at c_s " << Fixed(r.x(0), 3)
              << " m, c_d " << Fixed(r.x(1), 3) << " m (theta " << Num(theta) << " deg)\n";
  } else {
    std::cout << "no design with a finite LCOE\n";
  }
  std::cerr << "fowtccd optimize: " << r.history.size() << " plant evaluations (" << r.reused
            << " reused, " << inner_solves << " solves), stop: " << OptimizerStopName(r.stop) << ", "
            << Fixed(elapsed, 1) << " s\n";

  if (FLAGS_plot) {
    // The plot's data: the surrogate's LCOE on a 61 x 61 lattice and every
    // stored plant of these settings (a sweep's grid among them) at these
    // limits and cost factors.
    std::ostringstream map;
    map << "cs_m,cd_m,predicted_lcoe,admissible\n";
    const std::vector<double> gs = AxisGrid{lo(0), hi(0), 61}.Values();
    const std::vector<double> gd = AxisGrid{lo(1), hi(1), 61}.Values();
    for (double cs : gs) {
      for (double cd : gd) {
        const Eigen::Vector2d x(cs, cd);
        const bool ok = problem.admissible(x);
        const double f = ok && r.predict ? r.predict(x) : std::nan("");
        map << Csv(cs) << "," << Csv(cd) << "," << CsvOrEmpty(std::isfinite(f) || std::isinf(f), f)
            << "," << (ok ? 1 : 0) << "\n";
      }
    }
    std::ostringstream plants;
    plants << "cs_m,cd_m,feasible,lcoe_per_MWh\n";
    for (const PlantRecord& p : store->Plants(hash)) {
      if (p.key.theta_max_deg != theta || p.key.omega_max_radps != omega) continue;
      double f = std::numeric_limits<double>::infinity();
      if (p.design_feasible) {
        f = EvaluatePlantEconomics(costed, capital, p.key.cs_m, p.key.cd_m, CaseResults(p))
                .lcoe_per_MWh;
      }
      plants << Csv(p.key.cs_m) << "," << Csv(p.key.cd_m) << "," << (p.design_feasible ? 1 : 0)
             << "," << CsvOrEmpty(p.design_feasible, f) << "\n";
    }
    ReplaceFileDurably(dir, "surrogate_map.csv", map.str());
    ReplaceFileDurably(dir, "stored_plants.csv", plants.str());
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir + "'";
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
      throw FlagError("plot", "scripts/plot_optimize.py failed (exit status " +
                                  std::to_string(rc) +
                                  "); history.csv and summary.json are written");
    }
  }
  return 0;
}

}  // namespace fowtccd::cli
