#include "core/outer/plant_evaluation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "core/linear/model_database.h"
#include "core/lpv/lpv_model.h"
#include "core/lpv/plant_grid.h"
#include "core/model/trim.h"
#include "core/ocp/ocp_problem.h"
#include "core/ocp/infeasibility_certificate.h"
#include "core/outer/outer_loop_policy.h"
#include "core/outer/warm_starts.h"
#include "core/replay/replay.h"
#include "core/util/clock.h"
#include "core/util/error.h"
#include "core/wind/turbulence.h"

namespace fowtccd {

namespace {

double SecondsSince(double t0) { return SteadySeconds() - t0; }

bool Inside(const AxisGrid& axis, double q) {
  const double tol = 1e-9 * std::max(1.0, std::abs(q));
  return q >= axis.min - tol && q <= axis.max + tol;
}

// Newton iterations of the least-violation certificate before
// a cold solve.
constexpr int kLeastViolationIterations = 150;

// The case solved from `previous` (null: cold) by the rule of the header.
struct CaseSolve {
  OcpResult result;
  CaseStart start = CaseStart::kCold;
  int iterations = 0;
  double time_s = 0;
};

CaseSolve SolveCase(const OcpProblem& problem, const CeresOcpOptions& options,
                    const OcpResult* previous) {
  CaseSolve s;
  const OcpStatus before = previous ? previous->summary.status : OcpStatus::kFailed;
  if (before == OcpStatus::kOptimal) {
    s.result = SolveWithCeres(problem, options, *previous);
    s.start = CaseStart::kWarm;
    s.iterations = s.result.summary.iterations;
    s.time_s = s.result.summary.solve_time_s;
    if (s.result.summary.status == OcpStatus::kOptimal) return s;
    s.start = CaseStart::kWarmThenCold;
  } else if (before == OcpStatus::kInfeasible) {
    const double t0 = SteadySeconds();
    InfeasibilityCertificate cert = CertifyInfeasible(
        problem, previous->lambda_defect, OutputBoundMultipliers(problem, previous->lambda_hinge));
    std::string from = "the neighbour's multipliers";
    const bool own_multipliers = cert.infeasible;
    std::vector<double> z = previous->z;  // not a point of this problem
    if (!own_multipliers) {
      cert = CertifyByLeastViolation(problem, previous->z, previous->lambda_defect,
                                     kLeastViolationIterations,
                                     &s.iterations, &z);
      from = "a least-violation point from the neighbour's";
    }
    s.time_s = SecondsSince(t0);
    if (cert.infeasible) {
      s.start = CaseStart::kCertified;
      OcpSummary& m = s.result.summary;
      m.backend = "ceres";
      m.status = OcpStatus::kInfeasible;
      m.infeasibility = InfeasibilityRule::kNone;
      m.iterations = s.iterations;
      m.message = "certified infeasible by weak duality from " + from + " (Phi = " +
                  Num(cert.phi) + ", magnitude " + Num(cert.magnitude) + ")";
      m.solve_time_s = s.time_s;
      // The least-violation point when there is one, for the next neighbour.
      s.result.z = std::move(z);
      s.result.lambda_defect = std::move(cert.lambda_defect);
      // The least-violation certificate has no simple-bound multipliers.
      s.result.lambda_hinge = previous->lambda_hinge;
      if (!own_multipliers) {
        std::fill(s.result.lambda_hinge.begin(), s.result.lambda_hinge.end(), 0.0);
      }
      return s;
    }
    s.start = CaseStart::kUncertifiedThenCold;
  }
  OcpResult cold = SolveWithCeres(problem, options);
  s.iterations += cold.summary.iterations;
  s.time_s += cold.summary.solve_time_s;
  s.result = std::move(cold);
  return s;
}

}  // namespace

PlantModel ParsePlantModel(const std::string& name) {
  if (name == "direct") return PlantModel::kDirect;
  if (name == "grid") return PlantModel::kGrid;
  throw InputError("plant model: expected direct or grid, got '" + name + "'");
}

const char* PlantModelName(PlantModel m) {
  return m == PlantModel::kDirect ? "direct" : "grid";
}

const char* CaseStartName(CaseStart s) {
  switch (s) {
    case CaseStart::kCold:
      return "cold";
    case CaseStart::kWarm:
      return "warm";
    case CaseStart::kWarmThenCold:
      return "warm, then cold";
    case CaseStart::kCertified:
      return "certified infeasible";
    case CaseStart::kUncertifiedThenCold:
      return "not certified, then cold";
  }
  return "?";
}

PlantEvaluator::PlantEvaluator(const StudyConfig& config, PlantEvaluatorOptions options)
    : config_(config),
      options_(std::move(options)),
      capital_(CapitalCostModel::FromConfig(config)) {
  if (options_.threads < 1) {
    throw InputError("plant evaluation: threads must be at least 1, got " +
                     std::to_string(options_.threads));
  }
  if (config_.solver.backend != "ceres") {
    throw InputError(config_.source_file + ": solver.backend: the plant evaluation warm-starts "
                     "Ceres solves and needs ceres, got '" + config_.solver.backend + "'");
  }
  std::string err;
  if (!options_.ceres.IsValid(&err)) throw InputError("plant evaluation: Ceres options: " + err);
  const OcpOptions oo =
      OcpOptionsFromConfig(config_, options_.theta_max_deg, options_.omega_max_radps);
  if (!oo.IsValid(&err)) throw InputError("plant evaluation: " + err);
  theta_max_deg_ = oo.theta_max_rad * 180 / M_PI;
  omega_max_radps_ = oo.omega_max_radps;
  rotor_ = LoadRotorPerformance(config_);
  cp_max_ = CpMax(*rotor_).cp;
  const int n = static_cast<int>(config_.wind_cases.mean_speeds_mps.size());
  for (int c = 1; c <= n; ++c) {
    const WindSeries w = GenerateRotorEffectiveWind(WindCaseOptions(config_, c));
    const double horizon = std::min(config_.wind_cases.horizon_s, w.Duration());
    winds_.push_back(ResampleWind(w, config_.solver.nodes, horizon, w.t_s.front()));
  }
  if (options_.plant_model == PlantModel::kGrid) {
    const ModelDatabase db = BuildModelDatabase(config_, rotor_);
    grid_ = std::make_unique<const PlantGridModels>(PlantGridModels::FromDatabase(db, "rom"));
  }
}

PlantEvaluator::~PlantEvaluator() = default;

PlantEvaluation PlantEvaluator::Evaluate(double cs, double cd,
                                         const PlantEvaluation* neighbour) const {
  const double t0 = SteadySeconds();
  if (!(cs > 0 && std::isfinite(cs)) || !(cd > 0 && std::isfinite(cd))) {
    throw InputError("plant evaluation: expected a positive, finite design, got c_s=" + Num(cs) +
                     " m, c_d=" + Num(cd) + " m");
  }
  if (options_.plant_model == PlantModel::kGrid) CheckInsidePlantGrid(config_.plant_grid, cs, cd);
  capital_.CheckInBox(cs, cd);  // before any solve: the economics need it
  PlantEvaluation ev;
  PlantRecord& rec = ev.record;
  rec.key = {cs, cd, theta_max_deg_, omega_max_radps_};

  // 1. Design feasibility (and, for kDirect, the models) from the ROM at x_p.
  const DesignModels design = BuildDesign(config_, rotor_, cs, cd);
  if (design.status != DesignStatus::kOk) {
    rec.design_feasible = false;
    rec.reason = std::string(DesignStatusName(design.status)) + ": " + design.reason;
    rec.elapsed_s = ev.setup_s = SecondsSince(t0);
    return ev;
  }
  // 2. The plant's LPV model.
  std::optional<LinearModelSet> set;
  if (options_.plant_model == PlantModel::kDirect) {
    set = DesignModelSet(design, "rom");
  } else {
    try {
      set = grid_->At(cs, cd, PlantInterpolation::kLinear);
    } catch (const InputError& e) {
      rec.design_feasible = false;
      rec.reason = std::string("grid plant model: ") + e.what();
      rec.elapsed_s = ev.setup_s = SecondsSince(t0);
      return ev;
    }
  }
  const LpvModel lpv = LpvModel::Build(std::move(*set));
  // The plant's nonlinear ROM, for the replays.
  const FowtModel rom(config_, rotor_, cs, cd);
  const OcpOptions oo =
      OcpOptionsFromConfig(config_, options_.theta_max_deg, options_.omega_max_radps);
  const int n = static_cast<int>(winds_.size());
  const bool warm = neighbour && neighbour->record.design_feasible &&
                    static_cast<int>(neighbour->results.size()) == n;
  ev.setup_s = SecondsSince(t0);

  // 3. The cases on the threads.
  ev.results.resize(n);
  ev.starts.resize(n);
  rec.solves.resize(n);
  // The cases start in order of their expected cost, dearest first (the
  // neighbour's solve times, else the windiest first), so that the last one
  // to start is a cheap one. The order changes no result.
  std::vector<int> order(n);
  for (int k = 0; k < n; ++k) order[k] = n - 1 - k;
  if (warm) {
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return neighbour->record.solves[a].solve_time_s > neighbour->record.solves[b].solve_time_s;
    });
  }
  std::atomic<int> next{0};
  std::mutex report;
  std::vector<std::exception_ptr> errors(options_.threads);
  auto work = [&](int tid) {
    try {
      for (int i = next++; i < n; i = next++) {
        const int k = order[i];
        const OcpProblem problem(lpv, winds_[k], oo);
        CaseSolve s = SolveCase(problem, options_.ceres, warm ? &neighbour->results[k] : nullptr);
        SolveRecord& r = rec.solves[k];
        r.wind_case = k + 1;
        r.wind_mean_mps = config_.wind_cases.mean_speeds_mps[k];
        r.status = s.result.summary.status;
        r.avg_power_W = s.result.summary.avg_power_W;
        r.objective = s.result.summary.objective / problem.horizon();
        r.iterations = s.iterations;
        r.solve_time_s = s.time_s;
        // The replay starts from the ROM's trim at w(0); a case whose initial
        // wind the plant cannot trim at is not replayed.
        r.power_ceiling_W = ComputeCaseCeiling(rom.params(), cp_max_, problem).total_W();
        if (s.result.summary.status == OcpStatus::kOptimal && Trim(rom, problem.wind(0)).ok) {
          const ReplayResult rp = ReplaySolution(rom, problem, s.result.z, true);
          r.replay_verdict = ReplayVerdictName(rp.verdict);
          r.replay_avg_power_W = rp.avg_power_W;
        } else {
          r.replay_verdict = "none";
          r.replay_avg_power_W = std::numeric_limits<double>::quiet_NaN();
        }
        ev.results[k] = std::move(s.result);
        ev.starts[k] = s.start;
        if (options_.on_case_done) {
          std::lock_guard<std::mutex> lock(report);
          options_.on_case_done(k, r);
        }
      }
    } catch (...) {
      errors[tid] = std::current_exception();
      next = n;
    }
  };
  const int threads = std::min(options_.threads, n);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }

  // 4. Economics: a case that is not optimal earns nothing (outer_loop_policy.h).
  ev.economics = EvaluatePlantEconomics(config_, capital_, cs, cd, CaseResults(rec));
  rec.elapsed_s = SecondsSince(t0);
  return ev;
}

void CheckInsidePlantGrid(const PlantGridConfig& grid, double cs, double cd) {
  const AxisGrid& gs = grid.column_spacing_m;
  const AxisGrid& gd = grid.column_diameter_m;
  if (Inside(gs, cs) && Inside(gd, cd)) return;
  throw InputError("plant design c_s=" + Num(cs) + " m, c_d=" + Num(cd) +
                   " m is outside the plant grid [" + Num(gs.min) + ", " + Num(gs.max) + "] x [" +
                   Num(gd.min) + ", " + Num(gd.max) + "] m that the grid plant model interpolates");
}

const PlantEvaluation* NearestEvaluated(const std::vector<PlantEvaluation>& done,
                                        const PlantGridConfig& grid, double cs, double cd) {
  const double ss = grid.column_spacing_m.max - grid.column_spacing_m.min;
  const double sd = grid.column_diameter_m.max - grid.column_diameter_m.min;
  const PlantKey at{cs, cd, 0, 0};
  const PlantEvaluation* best = nullptr;
  double best_d2 = 0;
  for (const PlantEvaluation& e : done) {
    if (!e.record.design_feasible || e.results.empty()) continue;
    const double d2 = PlantDistanceSquared(at, e.record.key, ss, sd);
    if (!best || d2 < best_d2) best = &e, best_d2 = d2;
  }
  return best;
}

}  // namespace fowtccd
