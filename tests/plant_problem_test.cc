// The outer loop's plant problem and policy (core/outer/plant_problem.h,
// core/outer/outer_loop_policy.h) on synthetic stored plants: N / sum w_k
// Z_k P_k is the plant's LCOE from EvaluatePlantEconomics, the store-backed
// evaluation computes each plant once and flags reuse, and the policy's
// rules (earnings, folder, settings text).
#include "core/outer/plant_problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/economics/capital_cost.h"
#include "core/economics/lcoe.h"
#include "core/model/fowt_model.h"
#include "core/outer/outer_loop_policy.h"
#include "core/outer/results_store.h"
#include "core/util/paths.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

const StudyConfig& Config() { return testing::DefaultConfig(); }

// A stored plant at (cs, cd) with every case's status and power a function
// of (cs, cd, case): every third case (shifted by `seed`) infeasible or
// failed, the others optimal with powers of a few MW.
PlantRecord Synthetic(double cs, double cd, int seed, double theta, double omega) {
  PlantRecord r;
  r.key = {cs, cd, theta, omega};
  const std::vector<double>& means = Config().wind_cases.mean_speeds_mps;
  for (size_t k = 0; k < means.size(); ++k) {
    SolveRecord v;
    v.wind_case = int(k) + 1;
    v.wind_mean_mps = means[k];
    const int m = (int(k) + seed) % 3;
    v.status = m == 0 ? (k % 2 ? OcpStatus::kFailed : OcpStatus::kInfeasible) : OcpStatus::kOptimal;
    v.avg_power_W = 1e6 * (1 + 0.7 * k) * (1 + 0.01 * (cs - 36) - 0.02 * (cd - 6));
    r.solves.push_back(v);
  }
  return r;
}

struct Fixture {
  std::string dir = testing::TempDir("plant_problem");
  ResultsStore store = ResultsStore::Open(dir + "/results.sqlite", "plant problem test\n");
  std::vector<std::vector<PlantKey>> calls;  // what StorePlants was asked
  double theta = Config().constraints.platform_pitch_max_deg;
  double omega = Config().constraints.gen_speed_max_radps;
  PlantProblem plants{Config(), Config(), LoadRotorPerformance(Config()), &store, theta, omega,
                      [this](const std::vector<PlantKey>& keys) {
                        calls.push_back(keys);
                        for (const PlantKey& k : keys) {
                          if (store.HasPlant(store.hash(), k)) continue;
                          PlantRecord r = Synthetic(k.cs_m, k.cd_m, int(k.cs_m), theta, omega);
                          if (k.cd_m > 23) {  // an infeasible design: no solves
                            r.design_feasible = false;
                            r.reason = "statically unstable";
                            r.solves.clear();
                          }
                          store.PutPlant(store.hash(), r, PlantSummary{});
                        }
                      }};
};

// The identity the optimizer's cases model rests on (and checks to 1e-9):
// f = N(x) / sum_k w_k Z_k P_k is the LCOE of the plant's own cases.
TEST(PlantProblem, NumeratorOverWeightedPowersIsTheLcoe) {
  Fixture f;
  const OptimizerProblem& p = f.plants.problem();
  const CapitalCostModel capital = CapitalCostModel::FromConfig(Config());
  ASSERT_EQ(p.case_weights.size(), Config().wind_cases.mean_speeds_mps.size());
  for (const auto& [cs, cd, seed] :
       std::vector<std::tuple<double, double, int>>{{36, 6, 0}, {50.3, 13.1, 1}, {78, 24, 2},
                                                    {61.7, 9.9, 4}}) {
    const PlantRecord r = Synthetic(cs, cd, seed, f.theta, f.omega);
    const Outcome o = f.plants.OutcomeOf(r);
    const Eigen::Vector2d x(cs, cd);
    double e = 0;
    for (size_t k = 0; k < r.solves.size(); ++k) {
      EXPECT_EQ(o.case_feasible[k], r.solves[k].status == OcpStatus::kOptimal) << k;
      if (o.case_feasible[k]) e += p.case_weights[k] * o.case_value[k];
    }
    const double lcoe = EvaluatePlantEconomics(Config(), capital, cs, cd, CaseResults(r)).lcoe_per_MWh;
    EXPECT_NEAR(o.objective, lcoe, 1e-12 * lcoe);
    EXPECT_NEAR(p.numerator(x) / e, lcoe, 1e-10 * lcoe) << cs << ", " << cd;
  }
  PlantRecord bad = Synthetic(40, 10, 0, f.theta, f.omega);
  bad.design_feasible = false;
  bad.solves.clear();
  const Outcome none = f.plants.OutcomeOf(bad);
  EXPECT_TRUE(std::isinf(none.objective));
  for (bool z : none.case_feasible) EXPECT_FALSE(z);
}

// Through the store: a batch's plants are computed once (StorePlants asked
// for the batch, the store then holds them) and flagged reused afterwards;
// the economics of every evaluated feasible design are kept.
TEST(PlantProblem, EvaluatesThroughTheStoreAndCountsReuse) {
  Fixture f;
  const OptimizerProblem& p = f.plants.problem();
  const std::vector<Eigen::VectorXd> xs = {Eigen::Vector2d(40, 10), Eigen::Vector2d(70, 23.5)};
  const std::vector<Outcome> first = p.evaluate(xs);
  ASSERT_EQ(first.size(), 2u);
  EXPECT_FALSE(first[0].reused);
  EXPECT_FALSE(first[1].reused);
  EXPECT_TRUE(std::isfinite(first[0].objective));
  EXPECT_TRUE(std::isinf(first[1].objective));  // the infeasible design
  const int solves = f.plants.inner_solves();
  EXPECT_EQ(solves, int(Config().wind_cases.mean_speeds_mps.size()));
  ASSERT_NE(f.plants.EvaluatedEconomics(40, 10), nullptr);
  EXPECT_EQ(f.plants.EvaluatedEconomics(40, 10)->lcoe_per_MWh, first[0].objective);
  EXPECT_EQ(f.plants.EvaluatedEconomics(70, 23.5), nullptr);

  const std::vector<Outcome> again = p.evaluate({xs[0]});
  EXPECT_TRUE(again[0].reused);
  EXPECT_EQ(again[0].objective, first[0].objective);
  EXPECT_EQ(f.plants.inner_solves(), solves);  // nothing new solved
  ASSERT_EQ(f.calls.size(), 2u);
  EXPECT_EQ(f.calls[0].size(), 2u);
  EXPECT_EQ(f.calls[0][1].theta_max_deg, f.theta);
  EXPECT_EQ(f.calls[0][1].omega_max_radps, f.omega);
  EXPECT_EQ(f.store.CountPlants(f.store.hash()), 2);

  // --initial=store's design: the stored plants at these limits, sorted.
  const Eigen::MatrixXd stored = StoredDesigns(f.store, f.theta, f.omega, p.lower, p.upper);
  ASSERT_EQ(stored.rows(), 2);
  EXPECT_EQ(stored(0, 0), 40);
  EXPECT_EQ(stored(1, 1), 23.5);
  EXPECT_EQ(StoredDesigns(f.store, f.theta + 1, f.omega, p.lower, p.upper).rows(), 0);
}

// The known constraint and the feature on the box: the nominal design is
// admissible, and log(1 / C_55) is finite everywhere and falls as the
// columns spread (C_55 grows with c_s).
TEST(PlantProblem, NominalDesignAdmissibleAndFeatureFinite) {
  Fixture f;
  const OptimizerProblem& p = f.plants.problem();
  EXPECT_TRUE(p.admissible(Eigen::Vector2d(Config().platform.nominal_column_spacing_m,
                                           Config().platform.nominal_column_diameter_m)));
  double previous = std::numeric_limits<double>::infinity();
  for (double cs : {36.0, 50.0, 64.0, 78.0}) {
    const double phi = p.features(Eigen::Vector2d(cs, 12))(0);
    EXPECT_TRUE(std::isfinite(phi)) << cs;
    EXPECT_LT(phi, previous) << cs;
    previous = phi;
  }
}

// The earnings rule: a case that is not optimal earns nothing.
TEST(OuterLoopPolicy, NotOptimalEarnsNothing) {
  const PlantRecord r = Synthetic(50, 12, 0, 6, 0.8);
  const std::vector<CaseResult> cases = CaseResults(r);
  ASSERT_EQ(cases.size(), r.solves.size());
  for (size_t k = 0; k < cases.size(); ++k) {
    const bool optimal = r.solves[k].status == OcpStatus::kOptimal;
    EXPECT_EQ(cases[k].feasible, optimal);
    EXPECT_EQ(cases[k].avg_power_W, optimal ? r.solves[k].avg_power_W : 0.0);
    EXPECT_EQ(cases[k].mean_wind_mps, r.solves[k].wind_mean_mps);
  }
}

TEST(OuterLoopPolicy, FolderHoldsOnlyOuterLoopFiles) {
  for (const char* own : {"results.sqlite", "results.sqlite-wal", ".history.csv.tmp",
                          ".lcoe.csv.tmp-a1B2c3", ".fowtccd.lock", "summary.json",
                          "lcoe_map.png", "stored_plants.csv"}) {
    EXPECT_TRUE(IsOuterLoopFile(own)) << own;
  }
  for (const char* other : {"notes.txt", "results.sqlite.bak", "history.csv~",
                            ".lcoe.csv.tmp-toolong"}) {
    EXPECT_FALSE(IsOuterLoopFile(other)) << other;
  }
  const std::string dir = testing::TempDir("outer_loop_folder");
  {
    const FolderLock lock = PrepareOuterLoopFolder(dir + "/new");
    EXPECT_TRUE(std::filesystem::is_directory(dir + "/new"));
    // One writer: a second preparation while the lock is held is refused.
    EXPECT_TRUE(testing::ThrowsWith([&] { (void)PrepareOuterLoopFolder(dir + "/new"); },
                                    dir + "/new is in use by another fowtccd run (pid "));
  }
  // A killed run's temporaries are removed once the lock is taken.
  testing::WriteFile(dir + "/new/.summary.json.tmp-x1Y2z3", "partial");
  testing::WriteFile(dir + "/new/.history.csv.tmp", "partial");
  testing::WriteFile(dir + "/new/summary.json", "kept");
  (void)PrepareOuterLoopFolder(dir + "/new");
  EXPECT_FALSE(std::filesystem::exists(dir + "/new/.summary.json.tmp-x1Y2z3"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/new/.history.csv.tmp"));
  EXPECT_EQ(testing::ReadFile(dir + "/new/summary.json"), "kept");
  testing::WriteFile(dir + "/new/notes.txt", "mine");
  EXPECT_TRUE(testing::ThrowsWith([&] { (void)PrepareOuterLoopFolder(dir + "/new"); },
                                  dir + "/new holds notes.txt"));
}

TEST(OuterLoopPolicy, SettingsTextNamesWhatChangesASolve) {
  const std::string text = OuterLoopSettingsText(DefaultConfigPath(), Config());
  EXPECT_NE(text.find("\nplant_model=direct\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nnodes=" + std::to_string(Config().solver.nodes) + "\n"),
            std::string::npos);
  EXPECT_NE(text.find("\nresults_version=" + std::to_string(kResultsVersion) + "\n"),
            std::string::npos);
}

}  // namespace
}  // namespace fowtccd
