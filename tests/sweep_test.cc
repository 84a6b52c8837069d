// Tests of the outer-loop sweep (core/outer/sweep.h) and its progress line
// (core/outer/progress.h): grid values and serpentine order, resume without
// lost or duplicated plants, concurrent workers, nearest-neighbour warm
// starts, and the progress line under an injected clock.
#include "core/outer/sweep.h"

#include <gtest/gtest.h>

#include <chrono>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "core/outer/progress.h"
#include "core/outer/results_store.h"
#include "core/outer/warm_starts.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

using testing::ThrowsWith;

const std::string kSettings = R"({"solver":"fake","nodes":3})";

using KeyTuple = std::tuple<double, double, double, double>;
KeyTuple T(const PlantKey& k) {
  return {k.cs_m, k.cd_m, k.theta_max_deg, k.omega_max_radps};
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A grid whose values are inexact binary fractions.
PlantGrid TestGrid() {
  PlantGrid g;
  g.cs = {40.1, 61.3, 5};
  g.cd = {9.7, 14.2, 7};
  return g;
}

// A deterministic plant evaluation: every value is a function of the key.
EvaluatedPlant FakeEvaluation(const PlantKey& k) {
  EvaluatedPlant e;
  e.record.key = k;
  const int h = static_cast<int>(std::lround(k.cs_m * 7 + k.cd_m * 13 +
                                             k.theta_max_deg * 3)) % 11;
  e.record.design_feasible = h != 4;
  if (!e.record.design_feasible) e.record.reason = "statically unstable";
  int infeasible = 0;
  for (int c = 1; e.record.design_feasible && c <= 3; ++c) {
    SolveRecord s;
    s.wind_case = c;
    s.wind_mean_mps = 4.0 + 2 * c;
    s.status = (h + c) % 5 == 0 ? OcpStatus::kInfeasible : OcpStatus::kOptimal;
    infeasible += s.status != OcpStatus::kOptimal;
    s.avg_power_W = 1e6 * k.cs_m / k.cd_m + c;
    s.objective = -s.avg_power_W / 3;
    s.iterations = 10 + h + c;
    s.solve_time_s = 0.01 * c;
    e.record.solves.push_back(s);
  }
  e.record.elapsed_s = k.cs_m / 1000;
  e.summary.aep_MWh = 6e4 + k.cs_m;
  e.summary.capex_per_kW = 3.9e3 + k.cd_m;
  e.summary.lcoe_per_MWh = 90 + k.theta_max_deg;
  e.summary.infeasible_cases = infeasible;
  e.warm_start = std::make_shared<const PlantKey>(k);
  return e;
}

::testing::AssertionResult SamePlants(const std::vector<PlantRecord>& a,
                                      const std::vector<PlantRecord>& b) {
  if (a.size() != b.size()) {
    return ::testing::AssertionFailure()
           << a.size() << " plants against " << b.size();
  }
  for (size_t i = 0; i < a.size(); ++i) {
    const PlantRecord& x = a[i];
    const PlantRecord& y = b[i];
    bool same = T(x.key) == T(y.key) && x.design_feasible == y.design_feasible &&
                x.reason == y.reason && SameBits(x.elapsed_s, y.elapsed_s) &&
                x.solves.size() == y.solves.size();
    for (size_t c = 0; same && c < x.solves.size(); ++c) {
      const SolveRecord& u = x.solves[c];
      const SolveRecord& v = y.solves[c];
      same = u.wind_case == v.wind_case && u.status == v.status &&
             SameBits(u.wind_mean_mps, v.wind_mean_mps) &&
             SameBits(u.avg_power_W, v.avg_power_W) &&
             SameBits(u.objective, v.objective) &&
             u.iterations == v.iterations &&
             SameBits(u.solve_time_s, v.solve_time_s);
    }
    if (!same) return ::testing::AssertionFailure() << "plant " << i << " differs";
  }
  return ::testing::AssertionSuccess();
}

std::set<KeyTuple> KeySet(const std::vector<PlantKey>& keys) {
  std::set<KeyTuple> s;
  for (const PlantKey& k : keys) s.insert(T(k));
  return s;
}

std::set<KeyTuple> StoredKeys(const ResultsStore& store) {
  std::set<KeyTuple> s;
  for (const PlantRecord& r : store.Plants(store.hash())) s.insert(T(r.key));
  return s;
}

std::string StorePath(const std::string& tag) {
  return testing::TempDir(tag) + "/results.sqlite";
}

// ---- Grid and order ----

TEST(SweepOrder, GridValuesExactAtBothEndsAndRepeatable) {
  for (const AxisSpec& a : {AxisSpec{40.1, 61.3, 5}, AxisSpec{0.2, 0.9, 3},
                            AxisSpec{9.7, 14.2, 7}, AxisSpec{1.0 / 3, 2.9, 41}}) {
    const std::vector<double> v = AxisValues(a, "c_s");
    ASSERT_EQ(v.size(), static_cast<size_t>(a.count));
    EXPECT_TRUE(SameBits(v.front(), a.min));
    EXPECT_TRUE(SameBits(v.back(), a.max));
    for (size_t i = 1; i < v.size(); ++i) EXPECT_GT(v[i], v[i - 1]);
    const std::vector<double> w = AxisValues(a, "c_s");
    for (size_t i = 0; i < v.size(); ++i) EXPECT_TRUE(SameBits(v[i], w[i]));
  }
  // The arithmetic alone misses max by an ulp here; the grid must not.
  EXPECT_NE(0.2 + (0.9 - 0.2) * 2 / 2, 0.9);
  EXPECT_EQ(AxisValues({5.0, 5.0, 1}, "c_d"), std::vector<double>{5.0});

  const std::vector<PlantKey> a = SweepOrder(TestGrid(), {3, 4.5}, {0.79});
  const std::vector<PlantKey> b = SweepOrder(TestGrid(), {3, 4.5}, {0.79});
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(SameBits(a[i].cs_m, b[i].cs_m) && SameBits(a[i].cd_m, b[i].cd_m));
  }
}

TEST(SweepOrder, SerpentineCoversEachPointOncePerLimitWithNeighbourSteps) {
  const PlantGrid g = TestGrid();
  const std::vector<double> cs = AxisValues(g.cs, "c_s");
  const std::vector<double> cd = AxisValues(g.cd, "c_d");
  const std::vector<double> thetas = {3, 4.5, 6};
  const std::vector<double> omegas = {0.79, 0.85};
  const std::vector<PlantKey> order = SweepOrder(g, thetas, omegas);
  const size_t block = cs.size() * cd.size();
  ASSERT_EQ(order.size(), block * thetas.size() * omegas.size());
  auto index = [](const std::vector<double>& v, double x) {
    const auto it = std::find(v.begin(), v.end(), x);
    EXPECT_NE(it, v.end()) << x << " is not a grid value";
    return static_cast<int>(it - v.begin());
  };
  std::map<std::pair<double, double>, std::set<std::pair<int, int>>> seen;
  for (size_t n = 0; n < order.size(); ++n) {
    const PlantKey& k = order[n];
    const std::pair<int, int> ij{index(cs, k.cs_m), index(cd, k.cd_m)};
    EXPECT_TRUE((seen[{k.theta_max_deg, k.omega_max_radps}].insert(ij).second))
        << "plant " << n << " repeated";
    if (n % block != 0) {
      const PlantKey& p = order[n - 1];
      EXPECT_EQ(p.theta_max_deg, k.theta_max_deg);
      EXPECT_EQ(p.omega_max_radps, k.omega_max_radps);
      const int step = std::abs(index(cs, p.cs_m) - ij.first) +
                       std::abs(index(cd, p.cd_m) - ij.second);
      EXPECT_EQ(step, 1) << "plants " << n - 1 << " and " << n;
    }
  }
  ASSERT_EQ(seen.size(), thetas.size() * omegas.size());
  for (const auto& [limits, points] : seen) EXPECT_EQ(points.size(), block);
  // The header's direction: every block starts at (c_s min, c_d min), c_d
  // ascending along even c_s rows (i = 0, 2, ...), descending along odd ones.
  for (size_t start = 0; start < order.size(); start += block) {
    for (size_t i = 0; i < cs.size(); ++i) {
      for (size_t n = 0; n < cd.size(); ++n) {
        const PlantKey& k = order[start + i * cd.size() + n];
        EXPECT_EQ(index(cs, k.cs_m), static_cast<int>(i));
        EXPECT_EQ(index(cd, k.cd_m), static_cast<int>(i % 2 == 0 ? n : cd.size() - 1 - n))
            << "row " << i << ", step " << n;
      }
    }
  }
}

TEST(SweepOrder, BadGridOrLimitsAreInputErrors) {
  PlantGrid g = TestGrid();
  g.cs.count = 0;
  EXPECT_TRUE(ThrowsWith([&] { SweepOrder(g, {3}, {0.79}); }, "c_s"));
  g = TestGrid();
  g.cd = {14.2, 9.7, 4};
  EXPECT_TRUE(ThrowsWith([&] { SweepOrder(g, {3}, {0.79}); }, "c_d"));
  g = TestGrid();
  EXPECT_TRUE(ThrowsWith([&] { SweepOrder(g, {3, 3}, {0.79}); }, "twice"));
  EXPECT_TRUE(ThrowsWith([&] { SweepOrder(g, {}, {0.79}); }, "theta_max"));
  EXPECT_TRUE(ThrowsWith([&] { SweepOrder(g, {3}, {-1}); }, "omega_max"));
  // More plants than a sweep may hold: refused before anything is allocated.
  g.cs.count = 10000;
  g.cd.count = 10000;
  EXPECT_TRUE(ThrowsWith([&] { SweepOrder(g, {3}, {0.79}); },
                         "a sweep holds at most 1e+06 plant evaluations (grid x limits), "
                         "asked for 1e+08"));
  g.cs.count = 1000;
  g.cd.count = 1000;
  EXPECT_TRUE(ThrowsWith([&] { SweepOrder(g, {3, 4}, {0.79}); }, "asked for 2e+06"));
  EXPECT_EQ(SweepOrder(g, {3}, {0.79}).size(), 1000000u);
}

// ---- RunSweep ----

TEST(RunSweep, StoresEveryPlantOnceAndASecondRunReusesAll) {
  const std::vector<PlantKey> order = SweepOrder(TestGrid(), {3, 4.5}, {0.79});
  ResultsStore store = ResultsStore::Open(StorePath("sweep_once"), kSettings);
  int calls = 0;
  Evaluate eval = [&](const PlantKey& k, const EvaluatedPlant*) {
    ++calls;
    return FakeEvaluation(k);
  };
  const SweepSummary s = RunSweep(order, &store, store.hash(), eval, {1}, nullptr);
  EXPECT_EQ(calls, static_cast<int>(order.size()));
  EXPECT_EQ(s.plants, static_cast<int>(order.size()));
  EXPECT_EQ(s.evaluated, s.plants);
  EXPECT_EQ(s.reused, 0);
  EXPECT_EQ(store.CountPlants(store.hash()), s.plants);
  EXPECT_EQ(StoredKeys(store), KeySet(order));
  int designs = 0, cases = 0;
  for (const PlantKey& k : order) {
    const EvaluatedPlant e = FakeEvaluation(k);
    designs += !e.record.design_feasible;
    cases += e.summary.infeasible_cases;
  }
  EXPECT_GT(designs, 0);
  EXPECT_GT(cases, 0);
  EXPECT_EQ(s.infeasible_designs, designs);
  EXPECT_EQ(s.infeasible_cases, cases);

  Evaluate never = [&](const PlantKey&, const EvaluatedPlant*) -> EvaluatedPlant {
    ADD_FAILURE() << "a stored plant was evaluated again";
    throw std::runtime_error("evaluated again");
  };
  for (int workers : {1, 3}) {
    const SweepSummary r =
        RunSweep(order, &store, store.hash(), never, {workers}, nullptr);
    EXPECT_EQ(r.evaluated, 0);
    EXPECT_EQ(r.reused, s.plants);
    EXPECT_EQ(r.infeasible_designs, designs);
    EXPECT_EQ(r.infeasible_cases, cases);
  }
  EXPECT_EQ(store.CountPlants(store.hash()), s.plants);
}

TEST(RunSweep, RepeatedPlantIsAnInputError) {
  std::vector<PlantKey> order = SweepOrder(TestGrid(), {3}, {0.79});
  order.push_back(order[3]);
  ResultsStore store = ResultsStore::Open(StorePath("sweep_dup"), kSettings);
  Evaluate eval = [](const PlantKey& k, const EvaluatedPlant*) {
    return FakeEvaluation(k);
  };
  EXPECT_TRUE(ThrowsWith(
      [&] { RunSweep(order, &store, store.hash(), eval, {1}, nullptr); },
      "listed twice"));
  EXPECT_EQ(store.CountPlants(store.hash()), 0);
}

// The sweep reports every plant to the progress line: its final line counts
// all plants, the reused ones and the infeasible ones of both kinds.
TEST(RunSweep, ReportsReusedAndEvaluatedPlantsToProgress) {
  const std::vector<PlantKey> order = SweepOrder(TestGrid(), {3, 4.5}, {0.79});
  Evaluate eval = [](const PlantKey& k, const EvaluatedPlant*) {
    return FakeEvaluation(k);
  };
  const std::vector<PlantKey> part(order.begin(), order.begin() + 12);
  for (int workers : {1, 3}) {
    std::ostringstream out;
    Progress progress(&out, 1e9);
    ResultsStore s = ResultsStore::Open(
        StorePath("sweep_progress" + std::to_string(workers)), kSettings);
    RunSweep(part, &s, s.hash(), eval, {1}, nullptr);
    const SweepSummary r =
        RunSweep(order, &s, s.hash(), eval, {workers}, &progress);
    EXPECT_EQ(progress.total(), static_cast<int>(order.size()));
    EXPECT_EQ(progress.reused(), 12);
    EXPECT_EQ(progress.evaluated(), r.evaluated);
    const std::string tail =
        "ETA 0s, " + std::to_string(r.infeasible_designs) +
        " infeasible designs, " + std::to_string(r.infeasible_cases) +
        " infeasible cases, 12 reused\n";
    const std::string head = "plants " + std::to_string(order.size()) + "/" +
                             std::to_string(order.size()) + " (100.0 %), ";
    EXPECT_EQ(out.str().substr(0, head.size()), head) << out.str();
    EXPECT_EQ(out.str().substr(out.str().size() - tail.size()), tail);
  }
}

TEST(RunSweep, WrongKeyFromTheEvaluatorStoresNothing) {
  const std::vector<PlantKey> order = SweepOrder(TestGrid(), {3}, {0.79});
  for (int workers : {1, 3}) {
    ResultsStore store = ResultsStore::Open(
        StorePath("sweep_wrongkey" + std::to_string(workers)), kSettings);
    Evaluate eval = [](const PlantKey& k, const EvaluatedPlant*) {
      PlantKey other = k;
      other.cs_m = std::nextafter(k.cs_m, 1e9);
      return FakeEvaluation(other);
    };
    EXPECT_THROW(RunSweep(order, &store, store.hash(), eval, {workers}, nullptr),
                 std::logic_error);
    EXPECT_EQ(store.CountPlants(store.hash()), 0);
  }
  ResultsStore store = ResultsStore::Open(StorePath("sweep_w0"), kSettings);
  EXPECT_TRUE(ThrowsWith(
      [&] {
        RunSweep(order, &store, store.hash(),
                 [](const PlantKey& k, const EvaluatedPlant*) {
                   return FakeEvaluation(k);
                 },
                 {0}, nullptr);
      },
      "workers"));
}

// A crash after k plants, then a rerun: exactly the full set, each once,
// equal to an uninterrupted run into a fresh store.
TEST(RunSweep, ResumeAfterCrashFinishesWithoutLostOrRepeatedPlants) {
  const std::vector<PlantKey> order = SweepOrder(TestGrid(), {3, 4.5}, {0.79});
  ResultsStore fresh = ResultsStore::Open(StorePath("sweep_fresh"), kSettings);
  Evaluate good = [](const PlantKey& k, const EvaluatedPlant*) {
    return FakeEvaluation(k);
  };
  RunSweep(order, &fresh, fresh.hash(), good, {1}, nullptr);
  const std::vector<PlantRecord> expected = fresh.Plants(fresh.hash());
  ASSERT_EQ(expected.size(), order.size());

  for (int workers : {1, 3}) {
    const std::string path = StorePath("sweep_crash" + std::to_string(workers));
    std::set<KeyTuple> evaluated_before;
    for (int k : {7, 19, 40}) {
      std::mutex mu;
      int calls = 0;
      Evaluate crashing = [&](const PlantKey& key, const EvaluatedPlant*) {
        {
          std::lock_guard<std::mutex> lock(mu);
          if (++calls > k) throw std::runtime_error("simulated crash");
        }
        return FakeEvaluation(key);
      };
      ResultsStore store = ResultsStore::Open(path, kSettings);
      const int before = store.CountPlants(store.hash());
      EXPECT_THROW(RunSweep(order, &store, store.hash(), crashing, {workers},
                            nullptr),
                   std::runtime_error);
      // Every plant whose evaluation returned is stored; none is lost.
      EXPECT_EQ(store.CountPlants(store.hash()), before + k)
          << "workers " << workers;
    }
    ResultsStore store = ResultsStore::Open(path, kSettings);
    const std::set<KeyTuple> stored = StoredKeys(store);
    std::mutex mu;
    int calls = 0;
    Evaluate resumed = [&](const PlantKey& key, const EvaluatedPlant*) {
      std::lock_guard<std::mutex> lock(mu);
      ++calls;
      EXPECT_EQ(stored.count(T(key)), 0u) << "a stored plant was redone";
      return FakeEvaluation(key);
    };
    const SweepSummary s =
        RunSweep(order, &store, store.hash(), resumed, {workers}, nullptr);
    EXPECT_EQ(s.reused, 7 + 19 + 40);
    EXPECT_EQ(calls, static_cast<int>(order.size()) - s.reused);
    EXPECT_EQ(s.evaluated, calls);
    EXPECT_TRUE(SamePlants(store.Plants(store.hash()), expected))
        << "workers " << workers;
  }
}

TEST(RunSweep, OneOrThreeWorkersStoreTheSamePlants) {
  const std::vector<PlantKey> order = SweepOrder(TestGrid(), {3, 4.5}, {0.79});
  Evaluate eval = [](const PlantKey& k, const EvaluatedPlant*) {
    return FakeEvaluation(k);
  };
  ResultsStore one = ResultsStore::Open(StorePath("sweep_w1"), kSettings);
  ResultsStore three = ResultsStore::Open(StorePath("sweep_w3"), kSettings);
  const SweepSummary a = RunSweep(order, &one, one.hash(), eval, {1}, nullptr);
  const SweepSummary b = RunSweep(order, &three, three.hash(), eval, {3}, nullptr);
  EXPECT_EQ(a.evaluated, b.evaluated);
  EXPECT_EQ(a.infeasible_designs, b.infeasible_designs);
  EXPECT_EQ(a.infeasible_cases, b.infeasible_cases);
  EXPECT_TRUE(SamePlants(one.Plants(one.hash()), three.Plants(three.hash())));
  for (const PlantKey& k : order) {
    const std::optional<PlantSummary> x = one.FindSummary(one.hash(), k);
    const std::optional<PlantSummary> y = three.FindSummary(three.hash(), k);
    ASSERT_TRUE(x && y);
    EXPECT_EQ(x->infeasible_cases, y->infeasible_cases);
    EXPECT_TRUE(SameBits(x->lcoe_per_MWh, y->lcoe_per_MWh));
  }
}

// The squared normalized distance, computed independently of NearestDone.
double Dist2(const PlantKey& a, const PlantKey& b, const PlantGrid& g) {
  const double x = (a.cs_m - b.cs_m) / (g.cs.max - g.cs.min);
  const double y = (a.cd_m - b.cd_m) / (g.cd.max - g.cd.min);
  return x * x + y * y;
}

// With one worker, in a shuffled order and after a partial earlier run, the
// neighbour is the evaluator's own result for a plant evaluated earlier in
// this run, of the same limits, at minimal distance among them.
TEST(RunSweep, NeighbourIsTheNearestPlantFinishedInThisRun) {
  const PlantGrid g = TestGrid();
  std::vector<PlantKey> order = SweepOrder(g, {3, 4.5}, {0.79});
  std::mt19937 rng(12);
  std::shuffle(order.begin(), order.end(), rng);
  ResultsStore store = ResultsStore::Open(StorePath("sweep_nb"), kSettings);
  Evaluate good = [](const PlantKey& k, const EvaluatedPlant*) {
    return FakeEvaluation(k);
  };
  const std::vector<PlantKey> first(order.begin() + 20, order.begin() + 31);
  RunSweep(first, &store, store.hash(), good, {1}, nullptr);

  std::vector<PlantKey> done;  // evaluated in this run, in order
  int with_neighbour = 0;
  Evaluate check = [&](const PlantKey& k, const EvaluatedPlant* nb) {
    double best = INFINITY;
    for (const PlantKey& d : done) {
      if (d.theta_max_deg == k.theta_max_deg) best = std::min(best, Dist2(k, d, g));
    }
    if (std::isinf(best)) {
      EXPECT_EQ(nb, nullptr);
    } else if (nb == nullptr) {
      ADD_FAILURE() << "no neighbour although one was finished";
    } else {
      ++with_neighbour;
      const auto* payload = static_cast<const PlantKey*>(nb->warm_start.get());
      EXPECT_EQ(T(*payload), T(nb->record.key)) << "payload not handed back";
      EXPECT_EQ(KeySet(done).count(T(nb->record.key)), 1u);
      EXPECT_EQ(nb->record.key.theta_max_deg, k.theta_max_deg);
      EXPECT_EQ(Dist2(k, nb->record.key, g), best);
    }
    done.push_back(k);
    return FakeEvaluation(k);
  };
  const SweepSummary s = RunSweep(order, &store, store.hash(), check, {1}, nullptr);
  EXPECT_EQ(s.reused, 11);
  EXPECT_GT(with_neighbour, static_cast<int>(order.size()) / 2);
}

// With three workers the neighbour is a plant whose evaluation had returned
// before, of the same limits.
TEST(RunSweep, ConcurrentNeighbourIsAFinishedPlant) {
  const std::vector<PlantKey> order = SweepOrder(TestGrid(), {3, 4.5}, {0.79});
  ResultsStore store = ResultsStore::Open(StorePath("sweep_nb3"), kSettings);
  std::mutex mu;
  std::set<KeyTuple> finished;
  std::atomic<int> with_neighbour{0};
  Evaluate check = [&](const PlantKey& k, const EvaluatedPlant* nb) {
    if (nb != nullptr) {
      ++with_neighbour;
      std::lock_guard<std::mutex> lock(mu);
      EXPECT_EQ(finished.count(T(nb->record.key)), 1u);
      EXPECT_EQ(nb->record.key.theta_max_deg, k.theta_max_deg);
    }
    EvaluatedPlant e = FakeEvaluation(k);
    std::lock_guard<std::mutex> lock(mu);
    finished.insert(T(k));
    return e;
  };
  RunSweep(order, &store, store.hash(), check, {3}, nullptr);
  EXPECT_EQ(store.CountPlants(store.hash()), static_cast<int>(order.size()));
  EXPECT_GT(with_neighbour.load(), static_cast<int>(order.size()) / 2);
}

// A payload that counts its live copies.
struct Tracked {
  explicit Tracked(const PlantKey& k) : key(k) {
    const int n = ++live;
    for (int p = peak.load(); n > p && !peak.compare_exchange_weak(p, n);) {
    }
  }
  ~Tracked() { --live; }
  PlantKey key;
  static std::atomic<int> live, peak;
};
std::atomic<int> Tracked::live{0}, Tracked::peak{0};

// Payloads live while some plant can still use them: every neighbour comes
// with its own payload, and at most about two grid rows (2 x 7 here, plus
// two per extra worker) are held at once instead of all 70; none after.
TEST(RunSweep, WarmStartPayloadsAreKeptOnlyWhileUsable) {
  const PlantGrid g = TestGrid();
  const std::vector<PlantKey> order = SweepOrder(g, {3, 4.5}, {0.79});
  for (int workers : {1, 3}) {
    ResultsStore store = ResultsStore::Open(
        StorePath("sweep_payload" + std::to_string(workers)), kSettings);
    Tracked::peak = 0;
    std::atomic<int> with_neighbour{0};
    Evaluate eval = [&](const PlantKey& k, const EvaluatedPlant* nb) {
      if (nb != nullptr) {
        ++with_neighbour;
        const auto* t = static_cast<const Tracked*>(nb->warm_start.get());
        EXPECT_NE(t, nullptr) << "the neighbour's payload was dropped";
        if (t != nullptr) {
          EXPECT_EQ(T(t->key), T(nb->record.key));
        }
      }
      EvaluatedPlant e = FakeEvaluation(k);
      e.warm_start = std::make_shared<const Tracked>(k);
      return e;
    };
    RunSweep(order, &store, store.hash(), eval, {workers}, nullptr);
    EXPECT_EQ(Tracked::live.load(), 0);
    EXPECT_GE(with_neighbour.load(), static_cast<int>(order.size()) - 2 * workers);
    EXPECT_LE(Tracked::peak.load(), 2 * g.cd.count + 2 * (workers - 1))
        << "workers " << workers;
  }
}

// Two processes sharing one queue (as under MPI), each with its own
// WarmStarts over the same pending list and told of the plants the other
// took: every neighbour is the nearest plant that process itself finished
// (NearestDone over its own plants), and a process keeps a payload exactly
// while some plant not handed out as far as it knows (it learns of the
// other's plants when handed a later one) has it as that nearest.
TEST(WarmStarts, EachProcessUsesAndKeepsOnlyItsOwnNearestPlants) {
  const std::vector<PlantKey> order = SweepOrder(TestGrid(), {3, 4.5}, {0.79});
  std::vector<size_t> pending;
  for (size_t i = 0; i < order.size(); ++i) {
    if (i % 9 != 4) pending.push_back(i);  // some plants "reused"
  }
  struct Process {
    std::vector<std::unique_ptr<EvaluatedPlant>> results;
    std::unique_ptr<WarmStarts> warm;
    std::vector<bool> own;
    size_t seen = 0;  // positions below were handed out
  };
  std::vector<Process> procs(2);
  for (Process& p : procs) {
    p.results.resize(order.size());
    p.warm = std::make_unique<WarmStarts>(order, pending, &p.results);
    p.own.assign(order.size(), false);
  }
  std::mt19937 rng(7);
  int with_neighbour = 0;
  for (size_t n = 0; n < pending.size(); ++n) {
    Process& p = procs[rng() % 2];
    for (size_t m = p.seen; m < n; ++m) p.warm->Taken(pending[m]);
    p.seen = n + 1;
    const size_t i = pending[n];
    const EvaluatedPlant* nb = p.warm->Start(i);
    const std::optional<size_t> want = NearestDone(order, p.own, i);
    ASSERT_EQ(nb != nullptr, want.has_value()) << "plant " << i;
    if (nb != nullptr) {
      ++with_neighbour;
      EXPECT_EQ(T(nb->record.key), T(order[*want]));
      ASSERT_NE(nb->warm_start, nullptr) << "the neighbour's payload was dropped";
    }
    p.results[i] = std::make_unique<EvaluatedPlant>(FakeEvaluation(order[i]));
    p.own[i] = true;
    p.warm->Returned(i);
    // Kept iff a plant not handed out in q's view has it as q's nearest.
    for (const Process& q : procs) {
      std::set<size_t> needed;
      for (size_t m = q.seen; m < pending.size(); ++m) {
        if (const auto f = NearestDone(order, q.own, pending[m])) needed.insert(*f);
      }
      for (size_t f = 0; f < order.size(); ++f) {
        if (!q.own[f]) continue;
        EXPECT_EQ(q.results[f]->warm_start != nullptr, needed.count(f) == 1)
            << "plant " << f << " after position " << n;
      }
    }
  }
  EXPECT_GT(with_neighbour, static_cast<int>(pending.size()) / 2);
}

TEST(NearestDone, NormalizedDistanceSameLimitsTiesToEarliest) {
  // c_s spans 10, c_d spans 1: one c_d unit weighs like ten c_s units.
  const std::vector<PlantKey> order = {
      {0, 0, 3, 1}, {10, 1, 3, 1}, {2, 0, 3, 1},  {0, 0.3, 3, 1},
      {0, 0.1, 4, 1}, {8, 0, 3, 1}, {0, 0.2, 3, 2}};
  std::vector<bool> done(order.size(), false);
  EXPECT_FALSE(NearestDone(order, done, 0));
  done[1] = done[3] = done[4] = done[5] = done[6] = true;
  // From (0, 0): plant 3 at 0.3 beats plant 5 at 0.8; plants 4 and 6 have
  // other limits.
  EXPECT_EQ(NearestDone(order, done, 0), std::optional<size_t>(3));
  done[2] = true;  // (2, 0) at 0.2
  EXPECT_EQ(NearestDone(order, done, 0), std::optional<size_t>(2));
  // Ties go to the earliest: from (5, 0) plants 2 and 5 are both 0.3 away.
  std::vector<PlantKey> tie = order;
  tie[0] = {5, 0, 3, 1};
  EXPECT_EQ(NearestDone(tie, done, 0), std::optional<size_t>(2));
}

// ---- Progress ----

TEST(Progress, DurationFormat) {
  EXPECT_EQ(FormatDuration(9.4), "9s");
  EXPECT_EQ(FormatDuration(59.6), "1m00s");
  EXPECT_EQ(FormatDuration(27 * 60 + 40), "27m40s");
  EXPECT_EQ(FormatDuration(3 * 3600 + 5 * 60 + 12), "3h05m12s");
  EXPECT_EQ(FormatDuration(-1), "?");
}

TEST(Progress, LineRateAndEtaFromEvaluatedPlantsUnderAnInjectedClock) {
  double now = 100;
  std::ostringstream out;
  Progress p(&out, 5.0, [&] { return now; });
  p.Start(3600);
  for (int i = 0; i < 17; ++i) p.AddReused(true, 0);
  EXPECT_EQ(out.str(), "");  // no line before the interval
  EXPECT_EQ(p.Line(),
            "plants 17/3600 (0.5 %), 0 plants/s, ETA ?, 0 infeasible designs, "
            "0 infeasible cases, 17 reused");
  // 106 evaluated in 50 s: 2.12 plants/s, 3477 left: 1640 s = 27m20s.
  for (int i = 0; i < 106; ++i) {
    now = 100 + 50.0 * (i + 1) / 106;
    p.AddEvaluated(i % 10 != 3, i % 5 == 0 ? 2 : 0);
  }
  const std::string line =
      "plants 123/3600 (3.4 %), 2.12 plants/s, ETA 27m20s, 11 infeasible "
      "designs, 44 infeasible cases, 17 reused";
  EXPECT_EQ(p.Line(), line);
  // A line once 5 s have passed since the last: a plant every 50/106 s, so
  // every 11th plant (10 steps are 4.7 s, 11 are 5.2 s): 9 lines.
  std::istringstream lines(out.str());
  int n = 0;
  for (std::string l; std::getline(lines, l);) ++n;
  EXPECT_EQ(n, 9);
  p.Finish();
  EXPECT_EQ(out.str().substr(out.str().size() - line.size() - 1), line + "\n");
  EXPECT_EQ(p.done(), 123);
}

}  // namespace
}  // namespace fowtccd
