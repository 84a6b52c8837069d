// The plant evaluation of the outer loop (core/outer): design infeasibility
// before any solve, records independent of the thread count, warm starts
// that change no verdict or power, the infeasibility certificate (sound on
// feasible problems, agreeing with cold verdicts where it fires), the LCOE
// from the records, and the grid plant model at a grid node.
//
// A 120 s horizon on 481 nodes (h = 0.25 s) keeps an evaluation of the 11
// cases near half a second; case 11 (24 m/s) is infeasible there at the
// nominal plant, the others optimal.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "core/economics/capital_cost.h"
#include "core/economics/lcoe.h"
#include "core/lpv/lpv_model.h"
#include "core/lpv/plant_grid.h"
#include "core/linear/model_database.h"
#include "core/ocp/infeasibility_certificate.h"
#include "core/outer/plant_evaluation.h"
#include "core/wind/turbulence.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

StudyConfig ShortConfig() {
  StudyConfig c = testing::DefaultConfig();
  c.wind_cases.horizon_s = 120;
  c.solver.nodes = 481;
  return c;
}

PlantEvaluatorOptions Options(int threads, PlantModel model = PlantModel::kDirect) {
  PlantEvaluatorOptions o;
  o.threads = threads;
  o.plant_model = model;
  return o;
}

const PlantEvaluator& Evaluator() {
  static const PlantEvaluator ev(ShortConfig(), Options(2));
  return ev;
}

// The nominal plant, cold, 2 threads.
const PlantEvaluation& Nominal() {
  static const PlantEvaluation e = Evaluator().Evaluate(51.75, 12.5);
  return e;
}

bool Optimal(const SolveRecord& r) { return r.status == OcpStatus::kOptimal; }

TEST(PlantEvaluation, UnstableOrUntrimmableDesignIsInfeasibleWithoutSolves) {
  int calls = 0;
  PlantEvaluatorOptions o = Options(2);
  o.on_case_done = [&](int, const SolveRecord&) { ++calls; };
  const PlantEvaluator ev(ShortConfig(), o);
  struct Case {
    double cs, cd;
    const char* reason;
  } cases[] = {{36, 6, "statically_unstable"}, {78, 6, "trim_failed"}};
  for (const Case& c : cases) {
    const PlantEvaluation e = ev.Evaluate(c.cs, c.cd);
    EXPECT_FALSE(e.record.design_feasible) << c.cs << ", " << c.cd;
    EXPECT_EQ(e.record.reason.rfind(c.reason, 0), 0u) << e.record.reason;
    EXPECT_GT(e.record.reason.size(), std::string(c.reason).size() + 2) << e.record.reason;
    EXPECT_TRUE(e.record.solves.empty());
    EXPECT_TRUE(e.results.empty());
    EXPECT_FALSE(e.economics.has_value());
  }
  EXPECT_EQ(calls, 0);
  // A feasible design reports every case once.
  const PlantEvaluation f = ev.Evaluate(51.75, 12.5);
  EXPECT_TRUE(f.record.design_feasible);
  EXPECT_EQ(calls, 11);
}

TEST(PlantEvaluation, EveryOptimumIsReplayedAndUnderItsCeiling) {
  // The nominal plant's optima replayed on its own ROM: a verdict for every
  // optimal case ("none" for the others), the replayed power of the near-
  // and above-rated cases within the consistent tolerance, and every
  // optimum below the rotor's power ceiling.
  for (const SolveRecord& r : Nominal().record.solves) {
    EXPECT_GT(r.power_ceiling_W, 0.0) << r.wind_case;
    if (!Optimal(r)) {
      EXPECT_EQ(r.replay_verdict, "none") << r.wind_case;
      EXPECT_TRUE(std::isnan(r.replay_avg_power_W)) << r.wind_case;
      continue;
    }
    EXPECT_NE(r.replay_verdict, "none") << r.wind_case;
    EXPECT_LT(r.avg_power_W, r.power_ceiling_W) << r.wind_case;
    if (r.wind_mean_mps >= 10) {
      EXPECT_EQ(r.replay_verdict, "consistent") << r.wind_case;
      EXPECT_NEAR(r.replay_avg_power_W, r.avg_power_W, 0.02 * r.avg_power_W) << r.wind_case;
    }
  }
}

TEST(PlantEvaluation, RecordsDoNotDependOnTheThreadCount) {
  const PlantEvaluator one(ShortConfig(), Options(1));
  const PlantEvaluation a = one.Evaluate(51.75, 12.5);
  const PlantEvaluation& b = Nominal();
  ASSERT_EQ(a.record.solves.size(), 11u);
  ASSERT_EQ(b.record.solves.size(), 11u);
  std::set<OcpStatus> statuses;
  for (size_t k = 0; k < 11; ++k) {
    const SolveRecord &x = a.record.solves[k], &y = b.record.solves[k];
    EXPECT_EQ(x.wind_case, static_cast<int>(k) + 1);
    EXPECT_EQ(y.wind_case, static_cast<int>(k) + 1);
    EXPECT_DOUBLE_EQ(x.wind_mean_mps, 4.0 + 2.0 * k);
    EXPECT_EQ(x.status, y.status) << k;
    EXPECT_EQ(x.avg_power_W, y.avg_power_W) << k;
    EXPECT_EQ(x.objective, y.objective) << k;
    EXPECT_EQ(x.iterations, y.iterations) << k;
    EXPECT_EQ(x.replay_verdict, y.replay_verdict) << k;
    EXPECT_TRUE(x.replay_avg_power_W == y.replay_avg_power_W ||
                (std::isnan(x.replay_avg_power_W) && std::isnan(y.replay_avg_power_W)))
        << k;
    EXPECT_EQ(x.power_ceiling_W, y.power_ceiling_W) << k;
    statuses.insert(x.status);
  }
  // Both verdicts occur, so the comparison covers both.
  EXPECT_TRUE(statuses.count(OcpStatus::kOptimal));
  EXPECT_TRUE(statuses.count(OcpStatus::kInfeasible));
  EXPECT_EQ(a.economics->lcoe_per_MWh, b.economics->lcoe_per_MWh);
}

TEST(PlantEvaluation, WarmStartsChangeNoVerdictOrPower) {
  const PlantEvaluator& ev = Evaluator();
  for (auto [cs, cd] : {std::pair{52.45, 12.8}, std::pair{50.5, 13.5}}) {
    const PlantEvaluation warm = ev.Evaluate(cs, cd, &Nominal());
    const PlantEvaluation cold = ev.Evaluate(cs, cd);
    int warm_solves = 0;
    for (size_t k = 0; k < 11; ++k) {
      const SolveRecord &w = warm.record.solves[k], &c = cold.record.solves[k];
      EXPECT_EQ(cold.starts[k], CaseStart::kCold);
      EXPECT_EQ(w.status, c.status) << cs << ", " << cd << " case " << k + 1;
      if (Optimal(w) && Optimal(c)) {
        EXPECT_NEAR(w.avg_power_W / c.avg_power_W, 1, 1e-6) << k + 1;
      }
      warm_solves += warm.starts[k] == CaseStart::kWarm;
    }
    EXPECT_GE(warm_solves, 5) << "the warm path was not taken";
    EXPECT_NEAR(warm.economics->lcoe_per_MWh / cold.economics->lcoe_per_MWh, 1, 1e-6);
  }
}

// The certificate from the nominal plant's infeasible multipliers, at
// plants near it: where it certifies, the cold solve there is infeasible
// too; it certifies at least once.
TEST(PlantEvaluation, CertifiedInfeasibleAgreesWithColdVerdicts) {
  const PlantEvaluator& ev = Evaluator();
  int certified = 0, checked = 0;
  for (auto [cs, cd] : {std::pair{52.45, 12.8}, std::pair{51.0, 12.2}, std::pair{53.0, 13.0},
                        std::pair{50.5, 13.5}}) {
    const PlantEvaluation warm = ev.Evaluate(cs, cd, &Nominal());
    for (size_t k = 0; k < 11; ++k) {
      if (warm.starts[k] != CaseStart::kCertified) continue;
      ++certified;
      EXPECT_EQ(warm.record.solves[k].status, OcpStatus::kInfeasible);
      const PlantEvaluation cold = ev.Evaluate(cs, cd);
      EXPECT_EQ(cold.record.solves[k].status, OcpStatus::kInfeasible) << cs << ", " << cd << " case " << k + 1;
      ++checked;
    }
  }
  EXPECT_GE(certified, 1);
  EXPECT_EQ(checked, certified);
}

// Weak duality: on a feasible problem no multipliers certify infeasibility,
// whether they are another problem's infeasible multipliers, the problem's
// own KKT multipliers or random ones.
TEST(InfeasibilityCertificate, NeverCertifiesAFeasibleProblem) {
  const StudyConfig c = ShortConfig();
  const LpvModel lpv = LpvModel::Build(
      *DesignModelSet(BuildDesign(c, LoadRotorPerformance(c), 51.75, 12.5), "rom"));
  const OcpOptions oo = OcpOptionsFromConfig(c);
  const PlantEvaluation& nominal = Nominal();
  const OcpResult* infeasible = nullptr;
  for (const OcpResult& r : nominal.results) {
    if (r.summary.status == OcpStatus::kInfeasible) infeasible = &r;
  }
  ASSERT_NE(infeasible, nullptr);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  int tried = 0;
  for (int k : {1, 4, 8}) {
    ASSERT_EQ(nominal.results[k].summary.status, OcpStatus::kOptimal) << k + 1;
    const OcpProblem p(lpv, Evaluator().winds()[k], oo);
    EXPECT_FALSE(CertifyInfeasible(p, infeasible->lambda_defect).infeasible);
    EXPECT_FALSE(CertifyInfeasible(p, nominal.results[k].lambda_defect,
                                   OutputBoundMultipliers(p, nominal.results[k].lambda_hinge))
                     .infeasible);
    const size_t num_nu = p.nodes() * p.num_outputs_bounded();
    ASSERT_GT(num_nu, 0u);
    for (int t = 0; t < 20; ++t) {
      std::vector<double> lam(infeasible->lambda_defect.size()), nu(num_nu);
      for (double& v : lam) v = normal(rng);
      // Half the draws with output-bound multipliers |N(0, s)|, s = 1 or 100.
      const double s = t % 4 == 1 ? 1.0 : 100.0;
      for (double& v : nu) v = t % 2 ? s * std::abs(normal(rng)) : 0.0;
      const InfeasibilityCertificate cert = CertifyInfeasible(p, lam, nu);
      EXPECT_FALSE(cert.infeasible) << "case " << k + 1 << " Phi " << cert.phi;
      EXPECT_LE(cert.phi, 1e-9 * cert.magnitude);
      ++tried;
    }
    // The least-violation certificate, from the infeasible case's point and
    // from a random one.
    EXPECT_FALSE(CertifyByLeastViolation(p, infeasible->z, infeasible->lambda_defect, 150, nullptr).infeasible);
    std::vector<double> z(infeasible->z.size());
    for (double& v : z) v = normal(rng);
    EXPECT_FALSE(CertifyByLeastViolation(p, z, {}, 150, nullptr).infeasible);
  }
  EXPECT_EQ(tried, 60);
}

// A speed bound far below the operating speed from the first node on is
// impossible; the certificate from the cold solve's multipliers proves it.
TEST(InfeasibilityCertificate, CertifiesAnImpossibleSpeedBound) {
  const StudyConfig c = ShortConfig();
  const LpvModel lpv = LpvModel::Build(
      *DesignModelSet(BuildDesign(c, LoadRotorPerformance(c), 51.75, 12.5), "rom"));
  OcpOptions oo = OcpOptionsFromConfig(c, std::nullopt, 0.4);
  oo.bounds_start_s = 0;
  const OcpProblem p(lpv, Evaluator().winds()[6], oo);  // 16 m/s, ~0.79 rad/s
  const OcpResult r = SolveWithCeres(p);
  ASSERT_EQ(r.summary.status, OcpStatus::kInfeasible);
  const InfeasibilityCertificate cert = CertifyInfeasible(p, r.lambda_defect);
  EXPECT_TRUE(cert.infeasible) << "Phi " << cert.phi << ", magnitude " << cert.magnitude;
  EXPECT_FALSE(CertifyInfeasible(p, std::vector<double>(3, 1.0)).infeasible);  // wrong size
  EXPECT_FALSE(CertifyInfeasible(p, r.lambda_defect, std::vector<double>(3, 1.0)).infeasible);
  // The least-violation certificate proves it from z = 0, without multipliers.
  int iterations = -1;
  const InfeasibilityCertificate lv =
      CertifyByLeastViolation(p, std::vector<double>(r.z.size(), 0.0), {}, 150, &iterations);
  EXPECT_TRUE(lv.infeasible) << "Phi " << lv.phi << ", magnitude " << lv.magnitude;
  EXPECT_GT(iterations, 0);
  EXPECT_FALSE(CertifyByLeastViolation(p, std::vector<double>(3, 0.0), {}, 150, nullptr).infeasible);
}

TEST(PlantEvaluation, LcoeIsThatOfItsOwnRecords) {
  const PlantEvaluation& e = Nominal();
  const StudyConfig c = ShortConfig();
  const CapitalCostModel capital = CapitalCostModel::FromConfig(c);
  std::vector<CaseResult> cases;
  int zero = 0;
  for (const SolveRecord& r : e.record.solves) {
    cases.push_back({r.wind_mean_mps, Optimal(r) ? r.avg_power_W : 0.0, Optimal(r)});
    zero += !Optimal(r);
  }
  const PlantEconomics ref = ComputePlantEconomics(
      c.cost, c.schedule.rated_power_W,
      capital.ScaledPerKw(51.75, 12.5, ConfiguredCostFactors(c.cost)), cases);
  ASSERT_TRUE(e.economics.has_value());
  EXPECT_DOUBLE_EQ(e.economics->lcoe_per_MWh, ref.lcoe_per_MWh);
  EXPECT_DOUBLE_EQ(e.economics->aep_MWh, ref.aep_MWh);
  EXPECT_DOUBLE_EQ(e.economics->capex_per_kW, ref.capex_per_kW);
  EXPECT_EQ(e.economics->infeasible_cases, zero);
  EXPECT_GE(zero, 1);
}

// At a node of the plant grid, bilinear interpolation takes that node's
// models with weight exactly 1 (the others are not used), so the grid and
// direct plant models give the same LPV model bit for bit, and the solves
// the same results; 1e-9 leaves room for nothing but rounding.
TEST(PlantEvaluation, GridModelAgreesWithDirectAtAGridNode) {
  const PlantEvaluator grid(ShortConfig(), Options(2, PlantModel::kGrid));
  const PlantEvaluation g = grid.Evaluate(57, 15);
  const PlantEvaluation d = Evaluator().Evaluate(57, 15);
  ASSERT_TRUE(g.record.design_feasible) << g.record.reason;
  for (size_t k = 0; k < 11; ++k) {
    EXPECT_EQ(g.record.solves[k].status, d.record.solves[k].status) << k + 1;
    EXPECT_NEAR(g.record.solves[k].avg_power_W / d.record.solves[k].avg_power_W, 1, 1e-9);
  }
  EXPECT_NEAR(g.economics->lcoe_per_MWh / d.economics->lcoe_per_MWh, 1, 1e-9);
  EXPECT_TRUE(testing::ThrowsWith([&] { grid.Evaluate(80, 15); },
                                  "outside the plant grid [36, 78] x [6, 24] m"));
  // The direct model needs no grid, but the capital cost is calibrated on
  // the grid's box: outside it the plant is refused, named, before a solve.
  EXPECT_TRUE(testing::ThrowsWith([&] { Evaluator().Evaluate(80, 15); },
                                  "plant design c_s=80 m, c_d=15 m is outside the capital cost "
                                  "model's box"));
}

TEST(PlantEvaluation, NearestEvaluatedSkipsInfeasibleDesigns) {
  const PlantGridConfig& g = testing::DefaultConfig().plant_grid;
  std::vector<PlantEvaluation> done(3);
  done[0].record.key = {40, 10};
  done[0].results.resize(1);
  done[1].record.key = {50, 12};
  done[1].results.resize(1);
  done[2].record.key = {51, 12};
  done[2].record.design_feasible = false;
  EXPECT_EQ(NearestEvaluated(done, g, 51, 12), &done[1]);
  EXPECT_EQ(NearestEvaluated(done, g, 41, 9), &done[0]);
  EXPECT_EQ(NearestEvaluated({}, g, 41, 9), nullptr);
  EXPECT_TRUE(testing::ThrowsWith([&] { PlantEvaluator(ShortConfig(), Options(0)); },
                                  "threads must be at least 1"));
}

}  // namespace
}  // namespace fowtccd

