// fowtccd sweep: the outer loop over a c_s x c_d grid at one or several
// pitch limits, resumable from its results store, then the economics of
// every plant from the stored solves with the current cost settings.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>
#include <tuple>

#include "apps/fowtccd/cli_common.h"
#include "apps/fowtccd/commands.h"
#include "apps/mpi/distributed_sweep.h"
#include "apps/mpi/mpi_session.h"
#include "core/economics/lcoe.h"
#include "core/outer/plant_evaluation.h"
#include "core/outer/outer_loop_policy.h"
#include "core/outer/results_store.h"
#include "core/outer/sweep.h"
#include "core/util/error.h"
#include "core/util/paths.h"
#include "core/util/staged_output.h"
#include "core/util/text.h"

DEFINE_string(grid, "",
              "sweep: plants per axis, NSxND, at most 10^6 plants with the pitch limits "
              "(default: the config's plant_grid counts)");
DEFINE_string(cs_range, "",
              "sweep: column spacing range MIN,MAX in m (default: the config's plant_grid)");
DEFINE_string(cd_range, "",
              "sweep: column diameter range MIN,MAX in m (default: the config's plant_grid)");

namespace fowtccd::cli {

namespace {

namespace fs = std::filesystem;

// --grid=NSxND, both counts >= 1.
void GridCounts(const StudyConfig& config, int* ns, int* nd) {
  *ns = config.plant_grid.column_spacing_m.count;
  *nd = config.plant_grid.column_diameter_m.count;
  if (!FlagGiven("grid")) return;
  const size_t x = FLAGS_grid.find('x');
  const auto count = [](const std::string& t, int* n) {
    if (t.empty() || t.size() > 6 || t.find_first_not_of("0123456789") != std::string::npos) {
      return false;
    }
    *n = std::stoi(t);
    return *n >= 1;
  };
  if (x == std::string::npos || !count(FLAGS_grid.substr(0, x), ns) ||
      !count(FLAGS_grid.substr(x + 1), nd)) {
    throw FlagError("grid", "expected NSxND with counts >= 1 (e.g. 60x60), got '" +
                                FLAGS_grid + "'");
  }
}

AxisSpec Axis(const char* flag, const AxisGrid& fallback, int count) {
  AxisSpec a{fallback.min, fallback.max, count};
  if (FlagGiven(flag)) {
    std::tie(a.min, a.max) = PositivePair(flag, "MIN,MAX in m, both > 0");
  }
  if (!(a.min < a.max) && !(count == 1 && a.min == a.max)) {
    throw FlagError(flag, "expected MIN < MAX, got " + Num(a.min) + "," + Num(a.max));
  }
  // The capital cost model is calibrated on the config's plant grid (its
  // corners); a range beyond it would extrapolate the cost (and reach
  // designs whose geometry does not exist).
  if (a.min < fallback.min || a.max > fallback.max) {
    throw FlagError(flag, "expected a range inside the config's plant grid [" + Num(fallback.min) +
                              ", " + Num(fallback.max) +
                              "] m, where the capital cost model is calibrated; got " +
                              Num(a.min) + "," + Num(a.max));
  }
  return a;
}

// One row of lcoe.csv.
struct Row {
  PlantKey key;
  bool feasible = false;
  PlantEconomics economics;  // feasible designs only
};

// What the flags and the folder give, checked before any model is built.
struct Setup {
  StudyConfig config, costed;
  std::string dir, script;
  int ns = 0, nd = 0;
  PlantGrid grid;
  std::vector<double> thetas;
  double omega = 0;
  int threads = 1;
  std::vector<PlantKey> order;
  std::optional<FolderLock> lock;     // rank 0: the one writer of the folder
  std::optional<ResultsStore> store;  // rank 0
};

// Every rank: the flags and the order; rank 0 also the folder and store.
void SetUpFromFlags(const MpiSession& mpi, Setup* s) {
  s->config = LoadConfigFromFlags();
  s->dir = OutFromFlags();
  GridCounts(s->config, &s->ns, &s->nd);
  s->grid.cs = Axis("cs_range", s->config.plant_grid.column_spacing_m, s->ns);
  s->grid.cd = Axis("cd_range", s->config.plant_grid.column_diameter_m, s->nd);
  s->thetas = ThetaMaxListFromFlags(s->config.constraints.platform_pitch_max_deg);
  s->omega = OmegaMaxFromFlags().value_or(s->config.constraints.gen_speed_max_radps);
  s->costed = CostedFromFlags(s->config);
  // Default: this host's hardware threads shared by its ranks.
  const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  s->threads = ThreadsFromFlags(std::max(1, hw / mpi.local_size()));
  if (FLAGS_plot) s->script = ScriptPath("plot_sweep.py");
  if (FLAGS_plot && !fs::exists(s->script)) {
    throw FlagError("plot", s->script + " not found");
  }
  s->order = ForFlag("grid", [&] { return fowtccd::SweepOrder(s->grid, s->thetas, {s->omega}); });
  if (mpi.rank() != 0) return;
  s->lock.emplace(PrepareOuterLoopFolderForFlag(s->dir));
  s->store.emplace(ResultsStore::Open((fs::path(s->dir) / "results.sqlite").string(),
                                      OuterLoopSettingsText(ConfigPathFromFlags(), s->config)));
}

// One plant evaluation: one evaluator per pitch limit, built when its first
// plant needs solving. Warm starts: the payload is the full evaluation (a
// few MB); the sweep drops each one once no unstarted plant has it as its
// nearest.
class PlantEvaluations {
 public:
  explicit PlantEvaluations(const Setup& s) : s_(s) {}

  EvaluatedPlant operator()(const PlantKey& key, const EvaluatedPlant* neighbour) {
    std::unique_ptr<PlantEvaluator>& ev = evaluators_[key.theta_max_deg];
    if (!ev) {
      PlantEvaluatorOptions o;
      o.theta_max_deg = key.theta_max_deg;
      o.omega_max_radps = key.omega_max_radps;
      o.plant_model = PlantModel::kDirect;
      o.threads = s_.threads;
      ev = std::make_unique<PlantEvaluator>(s_.config, o);
    }
    std::shared_ptr<const PlantEvaluation> warm;
    if (warm_start_ && neighbour && neighbour->warm_start) {
      warm = std::static_pointer_cast<const PlantEvaluation>(neighbour->warm_start);
      if (warm && !warm->record.design_feasible) warm.reset();
    }
    auto e = std::make_shared<PlantEvaluation>(ev->Evaluate(key.cs_m, key.cd_m, warm.get()));
    e->record.key = key;
    EvaluatedPlant out{e->record, StoredSummary(e->economics), nullptr};
    if (warm_start_) out.warm_start = e;
    return out;
  }

 private:
  const Setup& s_;
  const bool warm_start_ = FLAGS_warm_start;
  std::map<double, std::unique_ptr<PlantEvaluator>> evaluators_;
};

// The economics of every plant of the order from its stored solves, sorted
// by (theta, c_s, c_d).
std::vector<Row> StoredRows(const Setup& s) {
  std::map<std::tuple<double, double, double, double>, PlantRecord> stored;
  for (PlantRecord& r : s.store->Plants(s.store->hash())) {
    const PlantKey& k = r.key;
    stored.emplace(std::make_tuple(k.theta_max_deg, k.omega_max_radps, k.cs_m, k.cd_m),
                   std::move(r));
  }
  const CapitalCostModel capital = CapitalCostModel::FromConfig(s.costed);
  std::vector<Row> rows;
  for (const PlantKey& k : s.order) {
    const auto it =
        stored.find(std::make_tuple(k.theta_max_deg, k.omega_max_radps, k.cs_m, k.cd_m));
    if (it == stored.end()) {
      throw InputError(s.store->path() + ": plant c_s=" + Num(k.cs_m) + ", c_d=" + Num(k.cd_m) +
                       " missing after the sweep");
    }
    Row row{k, it->second.design_feasible, {}};
    if (row.feasible) {
      row.economics =
          EvaluatePlantEconomics(s.costed, capital, k.cs_m, k.cd_m, CaseResults(it->second));
    }
    rows.push_back(std::move(row));
  }
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return std::tie(a.key.theta_max_deg, a.key.cs_m, a.key.cd_m) <
           std::tie(b.key.theta_max_deg, b.key.cs_m, b.key.cd_m);
  });
  return rows;
}

// Per pitch limit, the least finite LCOE of the rows (printed, and
// summary.json's "optimum").
nlohmann::json Optima(const std::vector<double>& thetas, const std::vector<Row>& rows) {
  nlohmann::json optima = nlohmann::json::array();
  for (double theta : thetas) {
    const Row* best = nullptr;
    for (const Row& r : rows) {
      if (r.key.theta_max_deg != theta || !r.feasible ||
          !std::isfinite(r.economics.lcoe_per_MWh)) {
        continue;
      }
      if (!best || r.economics.lcoe_per_MWh < best->economics.lcoe_per_MWh) best = &r;
    }
    nlohmann::json o = {{"theta_max_deg", theta}, {"cs_m", nullptr}, {"cd_m", nullptr},
                        {"lcoe_per_MWh", nullptr}, {"aep_MWh", nullptr},
                        {"capex_per_kW", nullptr}};
    std::cout << "theta " << Num(theta) << " deg: ";
    if (best) {
      o["cs_m"] = best->key.cs_m;
      o["cd_m"] = best->key.cd_m;
      o["lcoe_per_MWh"] = best->economics.lcoe_per_MWh;
      o["aep_MWh"] = best->economics.aep_MWh;
      o["capex_per_kW"] = best->economics.capex_per_kW;
      char buf[160];
      std::snprintf(buf, sizeof(buf), "optimum %.2f $/MWh at c_s %.3f m, c_d %.3f m\n",
                    best->economics.lcoe_per_MWh, best->key.cs_m, best->key.cd_m);
      std::cout << buf;
    } else {
      std::cout << "no design with a finite LCOE\n";
    }
    optima.push_back(o);
  }
  return optima;
}

std::string LcoeCsv(const std::vector<Row>& rows) {
  std::ostringstream csv;
  csv << "cs_m,cd_m,theta_max_deg,feasible,aep_MWh,capex_per_kW,lcoe_per_MWh,"
         "n_infeasible_cases\n";
  for (const Row& r : rows) {
    const PlantEconomics& e = r.economics;
    csv << Csv(r.key.cs_m) << "," << Csv(r.key.cd_m) << "," << Csv(r.key.theta_max_deg) << ","
        << (r.feasible ? 1 : 0) << "," << CsvOrEmpty(r.feasible, e.aep_MWh) << ","
        << CsvOrEmpty(r.feasible, e.capex_per_kW) << ","
        << CsvOrEmpty(r.feasible, e.lcoe_per_MWh) << ","
        << (r.feasible ? std::to_string(e.infeasible_cases) : "") << "\n";
  }
  return csv.str();
}

}  // namespace

int RunSweep() {
  // Under an MPI launcher every rank checks the flags and builds the order;
  // rank 0 alone touches the folder and the store. The ranks then agree on
  // whether every setup succeeded before any plant is handed out.
  const MpiSession mpi;
  const bool root = mpi.rank() == 0;
  Setup setup;
  Progress progress(&std::cerr, 5.0);
  std::optional<SweepWriter> writer;  // rank 0 under MPI
  if (const std::optional<int> rc = SetUpOnEveryRank(mpi, "fowtccd sweep", [&] {
        SetUpFromFlags(mpi, &setup);
        if (root && mpi.size() > 1) {
          writer.emplace(setup.order, &*setup.store, setup.store->hash(), &progress);
        }
      })) {
    return *rc;
  }
  PlantEvaluations evaluations(setup);
  const Evaluate evaluate = [&](const PlantKey& key, const EvaluatedPlant* neighbour) {
    return evaluations(key, neighbour);
  };
  const std::string hash = setup.store ? setup.store->hash() : std::string();
  SweepSummary s;
  std::vector<int> by_rank;
  if (mpi.size() == 1) {
    s = fowtccd::RunSweep(setup.order, &*setup.store, hash, evaluate, SweepOptions{}, &progress);
    by_rank = {s.evaluated};
  } else {
    const DistributedSweepSummary d = RunDistributedSweep(
        mpi, setup.order, root ? &*writer : nullptr, evaluate, "fowtccd sweep");
    if (!root) return 0;
    s = d.sweep;
    by_rank = d.evaluated_by_rank;
  }

  const std::vector<Row> rows = StoredRows(setup);
  const PlantGrid& grid = setup.grid;
  const StudyConfig& costed = setup.costed;
  nlohmann::json j = {{"plants", s.plants},
                      {"evaluated", s.evaluated},
                      {"reused", s.reused},
                      {"solves", s.solves},
                      {"infeasible_designs", s.infeasible_designs},
                      {"infeasible_cases", s.infeasible_cases},
                      {"elapsed_s", s.elapsed_s},
                      {"mean_plant_s", s.mean_plant_s},
                      {"ranks", mpi.size()},
                      {"evaluated_by_rank", by_rank},
                      {"grid", {setup.ns, setup.nd}},
                      {"cs_range_m", {grid.cs.min, grid.cs.max}},
                      {"cd_range_m", {grid.cd.min, grid.cd.max}},
                      {"omega_max_radps", setup.omega},
                      {"cost_factors",
                       {costed.cost.spacing_cost_factor, costed.cost.diameter_cost_factor}},
                      {"settings_hash", hash},
                      {"optimum", Optima(setup.thetas, rows)}};
  ReplaceFileDurably(setup.dir, "lcoe.csv", LcoeCsv(rows));
  ReplaceFileDurably(setup.dir, "summary.json", SummaryText(j));
  std::cerr << "fowtccd sweep: " << s.plants << " plants (" << s.evaluated << " evaluated, "
            << s.reused << " reused, " << s.solves << " solves), " << Num(s.elapsed_s)
            << " s\n";
  if (FLAGS_plot) {
    const std::string cmd = "/usr/bin/python3 '" + setup.script + "' '" +
                            (fs::path(setup.dir) / "lcoe.csv").string() + "' --out '" +
                            setup.dir + "'";
    RunPlotScript(cmd, "scripts/plot_sweep.py", "lcoe.csv and summary.json");
  }
  return 0;
}

}  // namespace fowtccd::cli
