// The outer loop's optimizer (core/outer/optimizer.h) on analytic problems:
// Branin, and a plant-like problem whose optimum sits on a feasibility edge
// (a case turns infeasible as the cheap numerator falls) with a known
// infeasible corner; determinism and reuse accounting; bad input.
#include "core/outer/optimizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "core/config/study_config.h"
#include "core/outer/internal/optimizer_steps.h"
#include "surrogate/kriging.h"
#include "surrogate/sobol.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

double Branin(const Eigen::VectorXd& x) {
  const double b = 5.1 / (4 * M_PI * M_PI), c = 5 / M_PI, t = 1 / (8 * M_PI);
  return std::pow(x(1) - b * x(0) * x(0) + c * x(0) - 6, 2) + 10 * (1 - t) * std::cos(x(0)) + 10;
}
constexpr double kBraninMin = 0.397887357729738;

// Evaluations until the best value is within `rel` of `optimum` (-1: never).
int EvaluationsTo(const OptimizerResult& r, double optimum, double rel) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < r.history.size(); ++i) {
    best = std::min(best, r.history[i].outcome.objective);
    if (best <= optimum * (1 + rel)) return i + 1;
  }
  return -1;
}

// The evaluate of a single-objective problem: f at each point, no cases.
std::function<std::vector<Outcome>(const std::vector<Eigen::VectorXd>&)> EvaluateEach(
    std::function<double(const Eigen::VectorXd&)> f) {
  return [f](const std::vector<Eigen::VectorXd>& xs) {
    std::vector<Outcome> out;
    for (const auto& x : xs) out.push_back({f(x), {}, {}, false});
    return out;
  };
}

TEST(Optimizer, FindsTheBraninMinimumWithinFortyEvaluations) {
  OptimizerProblem p;
  p.lower = Eigen::Vector2d(-5, 0);
  p.upper = Eigen::Vector2d(10, 15);
  int calls = 0;
  p.evaluate = EvaluateEach([&](const Eigen::VectorXd& x) {
    ++calls;
    return Branin(x);
  });
  OptimizerOptions o;
  o.model = OptimizerModel::kSingle;
  o.initial = LatinHypercube(p.lower, p.upper, 10, 1);
  o.budget = 40;
  const OptimizerResult r = RunOptimizer(p, o);
  RecordProperty("evaluations_to_1e-3", EvaluationsTo(r, kBraninMin, 1e-3));
  EXPECT_LE(r.objective, kBraninMin * (1 + 1e-3)) << "stop " << OptimizerStopName(r.stop);
  EXPECT_LE(int(r.history.size()), 40);
  EXPECT_EQ(calls, int(r.history.size()));
  EXPECT_NEAR(r.objective, Branin(r.x), 0);
}

// A plant-like problem on [36, 78] x [6, 24]: f = N / E with the numerator
// N = 1000 + (c_s - 36) + 5 (c_d - 6) (cost rising with both), three cases
// of weights (0.3, 0.5, 0.2) and smooth powers P_k = p_k (1 + 0.004
// sin(c_s / 9) + 0.003 c_d / 24); case 1 is feasible only above the edge
// c_d >= 15 + 6 ((78 - c_s) / 42)^2, case 2 everywhere, case 3 nowhere.
// The corner (c_s - 36) / 42 + (c_d - 6) / 18 < 0.35 is inadmissible (known
// constraint, like static instability). The optimum lies on the edge.
struct EdgeProblem {
  static constexpr double kW[3] = {0.3, 0.5, 0.2};
  static constexpr double kP[3] = {5.0, 12.0, 15.0};
  static double Numerator(const Eigen::VectorXd& x) {
    return 1000 + (x(0) - 36) + 5 * (x(1) - 6);
  }
  static double Edge(double cs) { return 15 + 6 * std::pow((78 - cs) / 42, 2); }
  static bool CaseFeasible(int k, const Eigen::VectorXd& x) {
    return k == 1 || (k == 0 && x(1) >= Edge(x(0)));
  }
  static double Power(int k, const Eigen::VectorXd& x) {
    return kP[k] * (1 + 0.004 * std::sin(x(0) / 9) + 0.003 * x(1) / 24);
  }
  static bool Admissible(const Eigen::VectorXd& x) {
    return (x(0) - 36) / 42 + (x(1) - 6) / 18 >= 0.35;
  }
  static Outcome Evaluate(const Eigen::VectorXd& x) {
    Outcome o;
    double e = 0;
    for (int k = 0; k < 3; ++k) {
      o.case_feasible.push_back(CaseFeasible(k, x));
      o.case_value.push_back(o.case_feasible.back() ? Power(k, x) : 0.0);
      e += kW[k] * o.case_value.back();
    }
    o.objective = e > 0 ? Numerator(x) / e : std::numeric_limits<double>::infinity();
    return o;
  }
  // The optimum, on the edge (above it N rises, below it case 1 is lost):
  // a fine scan of c_s along it.
  static double Optimum(Eigen::Vector2d* at) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 200000; ++i) {
      const double cs = 36 + 42.0 * i / 200000;
      const Eigen::Vector2d x(cs, Edge(cs));
      const double f = Evaluate(x).objective;
      if (Admissible(x) && f < best) {
        best = f;
        *at = x;
      }
    }
    return best;
  }
};

OptimizerProblem MakeEdgeProblem(int* calls, std::vector<Eigen::VectorXd>* evaluated) {
  OptimizerProblem p;
  p.lower = Eigen::Vector2d(36, 6);
  p.upper = Eigen::Vector2d(78, 24);
  p.admissible = EdgeProblem::Admissible;
  p.numerator = EdgeProblem::Numerator;
  p.case_weights = {EdgeProblem::kW[0], EdgeProblem::kW[1], EdgeProblem::kW[2]};
  p.evaluate = [=](const std::vector<Eigen::VectorXd>& xs) {
    std::vector<Outcome> out;
    for (const auto& x : xs) {
      out.push_back(EdgeProblem::Evaluate(x));
      evaluated->push_back(x);
    }
    *calls += xs.size();
    return out;
  };
  return p;
}

struct EdgeRun {
  OptimizerResult result;
  int to_1e3 = -1;
  double error = 0;
};

EdgeRun RunEdge(OptimizerModel model, OptimizerSurrogate surrogate, int batch,
                std::vector<Eigen::VectorXd>* evaluated) {
  int calls = 0;
  const OptimizerProblem p = MakeEdgeProblem(&calls, evaluated);
  OptimizerOptions o;
  o.model = model;
  o.surrogate = surrogate;
  o.batch = batch;
  o.initial = GridDesign(p.lower, p.upper, 4, 4);
  o.budget = 40;
  EdgeRun run;
  run.result = RunOptimizer(p, o);
  Eigen::Vector2d at;
  const double opt = EdgeProblem::Optimum(&at);
  run.to_1e3 = EvaluationsTo(run.result, opt, 1e-3);
  run.error = run.result.objective / opt - 1;
  EXPECT_EQ(calls, int(run.result.history.size()));
  std::printf("edge problem, %s model, %s, q=%d: %d evaluations, error %.2e, "
              "to 1e-3: %d, stop %s (optimum %.6f at %.3f, %.3f; found %.3f, %.3f)\n",
              model == OptimizerModel::kCases ? "cases" : "single",
              surrogate == OptimizerSurrogate::kKriging ? "kriging" : "rbf", batch,
              int(run.result.history.size()), run.error, run.to_1e3,
              OptimizerStopName(run.result.stop), opt, at(0), at(1),
              run.result.x.size() ? run.result.x(0) : 0.0,
              run.result.x.size() ? run.result.x(1) : 0.0);
  return run;
}

TEST(Optimizer, CasesModelLocatesTheCliffEdgeOptimum) {
  std::vector<Eigen::VectorXd> evaluated;
  const EdgeRun run = RunEdge(OptimizerModel::kCases, OptimizerSurrogate::kKriging, 1, &evaluated);
  RecordProperty("evaluations_to_1e-3", run.to_1e3);
  // docs/optimize.md's figure (1.3e-5): the edge brackets' work; EI alone
  // ends near 3.6e-4.
  EXPECT_LE(run.error, 1e-4);
  EXPECT_GE(run.error, 0.0);  // no evaluated point beats the optimum
  EXPECT_LE(int(run.result.history.size()), 40);
  // The known constraint: nothing inadmissible was evaluated, and the
  // initial grid's inadmissible points were dropped.
  for (const auto& x : evaluated) EXPECT_TRUE(EdgeProblem::Admissible(x)) << x.transpose();
  EXPECT_GT(run.result.inadmissible_initial, 0);
  EXPECT_TRUE(std::isfinite(run.result.loo_rmse));
}

TEST(Optimizer, CasesModelWithBatchesAndWithRbf) {
  std::vector<Eigen::VectorXd> evaluated;
  const EdgeRun q3 = RunEdge(OptimizerModel::kCases, OptimizerSurrogate::kKriging, 3, &evaluated);
  EXPECT_LE(q3.error, 1e-3);
  // RBF (no variance, its exploration term instead of EI): better than the
  // initial design, and the known constraint kept.
  const EdgeRun rbf = RunEdge(OptimizerModel::kCases, OptimizerSurrogate::kRbf, 1, &evaluated);
  double initial_best = std::numeric_limits<double>::infinity();
  for (const auto& h : rbf.result.history) {
    if (h.iteration == 0) initial_best = std::min(initial_best, h.outcome.objective);
  }
  EXPECT_LT(rbf.result.objective, initial_best);
  RecordProperty("rbf_final_error", std::to_string(rbf.error));
  for (const auto& x : evaluated) EXPECT_TRUE(EdgeProblem::Admissible(x)) << x.transpose();
}

// The naive model on the same problem, for docs/optimize.md's comparison
// (its figures are recorded, not asserted: it is the baseline).
TEST(Optimizer, SingleKrigingOfTheObjectiveOnTheEdgeProblem) {
  std::vector<Eigen::VectorXd> evaluated;
  const EdgeRun run = RunEdge(OptimizerModel::kSingle, OptimizerSurrogate::kKriging, 1, &evaluated);
  RecordProperty("evaluations_to_1e-3", run.to_1e3);
  RecordProperty("final_error", std::to_string(run.error));
  EXPECT_GE(run.error, 0.0);
  for (const auto& x : evaluated) EXPECT_TRUE(EdgeProblem::Admissible(x)) << x.transpose();
}

// Same problem, same answers: a second run asks for the same points, and an
// evaluate that serves them from a memo has every one counted as reused.
TEST(Optimizer, RerunAsksForTheSamePointsAndCountsReuse) {
  std::map<std::vector<double>, Outcome> memo;
  int computed = 0;
  OptimizerProblem p;
  int unused = 0;
  std::vector<Eigen::VectorXd> ev;
  p = MakeEdgeProblem(&unused, &ev);
  p.evaluate = [&](const std::vector<Eigen::VectorXd>& xs) {
    std::vector<Outcome> out;
    for (const auto& x : xs) {
      const std::vector<double> key(x.data(), x.data() + 2);
      auto it = memo.find(key);
      if (it == memo.end()) {
        ++computed;
        it = memo.emplace(key, EdgeProblem::Evaluate(x)).first;
        out.push_back(it->second);
      } else {
        out.push_back(it->second);
        out.back().reused = true;
      }
    }
    return out;
  };
  OptimizerOptions o;
  o.initial = GridDesign(p.lower, p.upper, 4, 4);
  o.budget = 24;
  const OptimizerResult a = RunOptimizer(p, o);
  const int first = computed;
  const OptimizerResult b = RunOptimizer(p, o);
  EXPECT_EQ(a.reused, 0);
  EXPECT_EQ(first, int(a.history.size()));
  EXPECT_EQ(computed, first);
  EXPECT_EQ(b.reused, int(b.history.size()));
  ASSERT_EQ(a.history.size(), b.history.size());
  for (size_t i = 0; i < a.history.size(); ++i) {
    EXPECT_EQ((a.history[i].x - b.history[i].x).norm(), 0.0) << i;
  }
  EXPECT_EQ(a.stop, b.stop);
}

// A smooth bowl: the loop stops by its tolerance (max EI < tol |f*|) well
// before the budget, at a point whose value is within 1e-3 of the minimum.
TEST(Optimizer, StopsByToleranceOnASmoothFunction) {
  OptimizerProblem p;
  p.lower = Eigen::Vector2d(0, 0);
  p.upper = Eigen::Vector2d(1, 1);
  const auto f = [](const Eigen::VectorXd& x) {
    return 1 + std::pow(x(0) - 0.3, 2) + 2 * std::pow(x(1) - 0.6, 2);
  };
  p.evaluate = EvaluateEach(f);
  OptimizerOptions o;
  o.model = OptimizerModel::kSingle;
  o.initial = GridDesign(p.lower, p.upper, 3, 3);
  o.budget = 60;
  o.tolerance = 1e-4;
  const OptimizerResult r = RunOptimizer(p, o);
  EXPECT_EQ(r.stop, OptimizerStop::kTolerance);
  EXPECT_LT(int(r.history.size()), o.budget);
  EXPECT_LT(r.max_ei, o.tolerance * std::abs(r.objective));
  EXPECT_LE(r.objective, 1 + 1e-3);
}

// Until three evaluations have a finite objective no surrogate can be
// fitted: the loop explores instead of stopping on the zero EI of a
// constant. Here only the quarter x > 0.5 has energy (a bowl, minimum 1 at
// (0.7, 0.7)), and the 2 x 2 initial design holds one finite point.
TEST(Optimizer, ExploresUntilThreeFiniteEvaluations) {
  OptimizerProblem p;
  p.lower = Eigen::Vector2d(0, 0);
  p.upper = Eigen::Vector2d(1, 1);
  p.evaluate = EvaluateEach([](const Eigen::VectorXd& x) {
    const bool energy = x(0) > 0.5 && x(1) > 0.5;
    return energy ? 1 + std::pow(x(0) - 0.7, 2) + std::pow(x(1) - 0.7, 2)
                  : std::numeric_limits<double>::infinity();
  });
  OptimizerOptions o;
  o.model = OptimizerModel::kSingle;
  o.initial = GridDesign(p.lower, p.upper, 2, 2);
  o.budget = 40;
  const OptimizerResult r = RunOptimizer(p, o);
  int finite = 0;
  for (const OptimizerSample& s : r.history) finite += std::isfinite(s.outcome.objective);
  EXPECT_GE(finite, 3) << "stop " << OptimizerStopName(r.stop) << " after " << r.history.size();
  EXPECT_LE(r.objective, 1 + 1e-3) << "stop " << OptimizerStopName(r.stop);
}

// The tolerance rule (header): at two consecutive searches max EI below
// tolerance |f*| and no bracket open.
TEST(OptimizerSteps, StopRuleNeedsTwoConsecutiveSearchesAndNoOpenBracket) {
  const double tol = 1e-4, fstar = 200;  // tolerance |f*| = 0.02
  {
    internal::StopRule rule(tol);
    EXPECT_FALSE(rule.Update(0.01, fstar, false));  // one search is not enough
    EXPECT_TRUE(rule.Update(0.01, fstar, false));
  }
  {
    internal::StopRule rule(tol);
    EXPECT_FALSE(rule.Update(0.01, fstar, false));
    EXPECT_FALSE(rule.Update(0.03, fstar, false));  // the count restarts
    EXPECT_FALSE(rule.Update(0.01, fstar, false));
    EXPECT_TRUE(rule.Update(0.01, -fstar, false));  // |f*|
  }
  {
    internal::StopRule rule(tol);
    for (int i = 0; i < 5; ++i) EXPECT_FALSE(rule.Update(0.0, fstar, true)) << i;
    EXPECT_FALSE(rule.Update(0.0, fstar, false));  // an open bracket restarts the count
    EXPECT_TRUE(rule.Update(0.0, fstar, false));
  }
}

// A cliff on the unit square: f = N / (P_1 Z_1 + P_2), N = 1 + x0 + 0.1 x1,
// P_1 = 1 feasible only for x0 >= 0.37, P_2 = 1 + 0.01 x1 everywhere; the
// optimum (1.37 / 2) on the edge. Both powers are smooth and well fitted,
// so EI soon falls below the tolerance while the edge is still bracketed
// coarsely: only the open brackets keep the loop going, and a run at
// tolerance 1e-3 must end within 1e-3 of the optimum (a stop that ignored
// them ends at 1.3e-3 here).
TEST(Optimizer, AnOpenBracketKeepsTheLoopFromStoppingByTolerance) {
  constexpr double kEdge = 0.37;
  OptimizerProblem p;
  p.lower = Eigen::Vector2d(0, 0);
  p.upper = Eigen::Vector2d(1, 1);
  p.numerator = [](const Eigen::VectorXd& x) { return 1 + x(0) + 0.1 * x(1); };
  p.case_weights = {1.0, 1.0};
  p.evaluate = [&](const std::vector<Eigen::VectorXd>& xs) {
    std::vector<Outcome> out;
    for (const auto& x : xs) {
      const bool on = x(0) >= kEdge;
      const double p2 = 1 + 0.01 * x(1);
      out.push_back({p.numerator(x) / ((on ? 1.0 : 0.0) + p2), {on, true}, {on ? 1.0 : 0.0, p2},
                     false});
    }
    return out;
  };
  OptimizerOptions o;
  o.initial = GridDesign(p.lower, p.upper, 4, 4);
  o.budget = 40;
  o.tolerance = 1e-3;
  const OptimizerResult r = RunOptimizer(p, o);
  const double optimum = (1 + kEdge) / 2;
  const double error = r.objective / optimum - 1;
  std::printf("cliff: %zu evaluations, stop %s, error %.2e\n", r.history.size(),
              OptimizerStopName(r.stop), error);
  EXPECT_GE(error, 0.0);
  EXPECT_LE(error, o.tolerance) << r.BriefReport();
}

// The edge brackets' selection and resolution rules (header) on six hand-made
// evaluations over the unit square: N = 1 + x0, two cases of weight 1, the
// incumbent x* = (0.5, 0.5) with both cases (f* = 0.75).
TEST(OptimizerSteps, EdgeBracketsSelectAndResolveByTheHeadersRules) {
  OptimizerProblem p;
  p.lower = Eigen::Vector2d(0, 0);
  p.upper = Eigen::Vector2d(1, 1);
  p.numerator = [](const Eigen::VectorXd& x) { return 1 + x(0); };
  p.case_weights = {1.0, 1.0};
  const auto sample = [&](double x0, double x1, bool on0, double p0, double p1) {
    const Eigen::Vector2d x(x0, x1);
    OptimizerSample s;
    s.x = x;
    s.outcome.case_feasible = {on0, true};
    s.outcome.case_value = {on0 ? p0 : 0.0, p1};
    s.outcome.objective = p.numerator(x) / ((on0 ? p0 : 0.0) + p1);
    return s;
  };
  const std::vector<OptimizerSample> samples = {
      sample(0.5, 0.5, true, 1, 1),     // 0: x*, f = 0.75
      sample(0.2, 0.5, false, 1, 1),    // 1: cheaper by 25 %, lost case 0: a bracket
      sample(0.45, 0.9, false, 1, 1),   // 2: cheaper by 3.4 % only
      sample(0.9, 0.5, false, 1, 1),    // 3: dearer
      sample(0.1, 0.1, true, 0.5, 0.5), // 4: cheaper and worse, but no case lost
      sample(0.3, 0.1, false, 1, 1)};   // 5: cheaper by 15 %, lost case 0, farther
  std::vector<Eigen::VectorXd> sites;
  for (const OptimizerSample& s : samples) sites.push_back(s.x);
  const UnitBox box = UnitBox::FromData(p.lower, p.upper, Eigen::MatrixXd(0, 2));
  auto plain = std::make_shared<internal::SurrogateInputs>();
  plain->box = box;
  OptimizerOptions o;
  o.tolerance = 0.05;
  const internal::IterationModel model(p, o, plain, plain, samples);
  const internal::EdgeContext c{p, o, model, box, samples, sites, 0};
  const std::vector<internal::EdgeBracket> brackets = internal::FindEdgeBrackets(c);
  ASSERT_EQ(brackets.size(), 2u);
  EXPECT_EQ(brackets[0].lost, 1);
  EXPECT_EQ(brackets[1].lost, 5);
  EXPECT_EQ(brackets[0].verdict_case, 0);
  EXPECT_NEAR(brackets[0].distance, 0.3, 1e-12);
  // Open: x_a = x* (the nearest plant with case 0), f(x_a) N(x_b) / N(x_a)
  // = 0.6 < f* (1 - 0.05): the proposal lies inside the segment [x*, x_1].
  internal::AdmissibleCache all(p.admissible);
  const std::optional<Eigen::VectorXd> x = internal::EdgeProposal(c, brackets, 0.75, &all);
  ASSERT_TRUE(x);
  EXPECT_EQ((*x)(1), 0.5);
  EXPECT_GT((*x)(0), 0.2 + 0.01 * 0.3 - 1e-12);
  EXPECT_LT((*x)(0), 0.5 - 0.01 * 0.3 + 1e-12);
  // At tolerance 0.22 only x_1 is selected (N falls by 25 % > 22 %), and its
  // bracket is resolved: 0.6 is not below f* (1 - 0.22) = 0.585.
  OptimizerOptions loose = o;
  loose.tolerance = 0.22;
  const internal::EdgeContext cl{p, loose, model, box, samples, sites, 0};
  const std::vector<internal::EdgeBracket> one = internal::FindEdgeBrackets(cl);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].lost, 1);
  EXPECT_FALSE(internal::EdgeProposal(cl, one, 0.75, &all));
}

// The refitted leave-one-out prediction the optimizer's loo_rmse uses
// equals Dubrule's closed form of the same kriging (hyperparameters held),
// and is not the full model's (which interpolates: residual ~ 0).
TEST(OptimizerSteps, LeaveOneOutEqualsTheClosedForm) {
  auto inputs = std::make_shared<internal::SurrogateInputs>();
  inputs->box = UnitBox::FromData(Eigen::Vector2d(-5, 0), Eigen::Vector2d(10, 15),
                                  Eigen::MatrixXd(0, 2));
  const Eigen::MatrixXd X = LatinHypercube(inputs->box.lower, inputs->box.upper, 14, 3);
  Eigen::VectorXd y(X.rows());
  for (int i = 0; i < X.rows(); ++i) y(i) = Branin(X.row(i).transpose());
  const internal::ScalarFit fit = internal::FitScalar(OptimizerSurrogate::kKriging, inputs, X, y);
  const auto* kriging = dynamic_cast<const Kriging*>(fit.model.get());
  ASSERT_NE(kriging, nullptr);
  ASSERT_EQ(kriging->sites().rows(), X.rows());  // no merged sites: same order
  const Eigen::VectorXd closed = kriging->LeaveOneOutResiduals();
  double scale = 0;
  for (int i = 0; i < X.rows(); ++i) {
    const double full = y(i) - fit.Predict(X.row(i).transpose()).mean;
    EXPECT_LT(std::abs(full), 1e-3 * std::abs(closed(i)) + 1e-8) << "the full model interpolates";
    scale = std::max(scale, std::abs(closed(i)));
  }
  ASSERT_GT(scale, 1e-2);
  for (int i = 0; i < X.rows(); ++i) {
    EXPECT_NEAR(y(i) - internal::LeaveOneOutMean(fit, i), closed(i), 1e-6 * scale) << i;
  }
}

// A fit that cannot be made (a linear-trend classifier on collinear sites)
// predicts the mean of its values with variance 0, and says so.
TEST(OptimizerSteps, AFailedFitIsTheMeanAndIsCounted) {
  auto inputs = std::make_shared<internal::SurrogateInputs>();
  inputs->box = UnitBox::FromData(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1),
                                  Eigen::MatrixXd(0, 2));
  Eigen::MatrixXd X(3, 2);
  X << 0.1, 0.1, 0.5, 0.5, 0.9, 0.9;
  const Eigen::Vector3d y(-0.4, 0.2, 0.5);
  const internal::ScalarFit line =
      internal::FitScalar(OptimizerSurrogate::kKriging, inputs, X, y, /*classifier=*/true);
  EXPECT_TRUE(line.fit_failed);
  EXPECT_EQ(line.model, nullptr);
  const SurrogatePrediction p = line.Predict(Eigen::Vector2d(0.2, 0.7));
  EXPECT_DOUBLE_EQ(p.mean, y.mean());
  EXPECT_EQ(p.variance, 0.0);
  Eigen::MatrixXd X4(4, 2);  // four sites spanning the plane
  X4 << 0.1, 0.1, 0.9, 0.1, 0.1, 0.9, 0.6, 0.7;
  EXPECT_FALSE(internal::FitScalar(OptimizerSurrogate::kKriging, inputs, X4,
                                   Eigen::Vector4d(-0.4, 0.2, 0.5, 0.1), true)
                   .fit_failed);
}

// I(m, s) = E[max(f* - N / E, 0)], E ~ N(m, s^2), against a fine midpoint
// rule over m +- 12 s, and its limits.
TEST(OptimizerSteps, CaseEnergyImprovementAgreesWithDirectQuadrature) {
  const auto direct = [](double fstar, double n, double m, double s) {
    const int kSteps = 400000;
    const double a = m - 12 * s, h = 24 * s / kSteps;
    double sum = 0;
    for (int i = 0; i < kSteps; ++i) {
      const double e = a + (i + 0.5) * h, z = (e - m) / s;
      if (e > 0) sum += std::max(fstar - n / e, 0.0) * std::exp(-0.5 * z * z);
    }
    return sum * h / (s * std::sqrt(2 * M_PI));
  };
  for (const auto& [fstar, m, s] : std::vector<std::tuple<double, double, double>>{
           {100, 10, 0.5}, {100, 10, 2}, {100, 9.5, 0.3}, {140, 7, 0.2}, {100, 12, 0.1}}) {
    const double n = 1000;
    const double ref = direct(fstar, n, m, s);
    EXPECT_NEAR(internal::CaseEnergyImprovement(fstar, n, m, s), ref, 1e-6 * fstar + 1e-6 * ref)
        << fstar << " " << m << " " << s;
  }
  EXPECT_DOUBLE_EQ(internal::CaseEnergyImprovement(100, 1000, 12.5, 0), 100 - 80);
  EXPECT_EQ(internal::CaseEnergyImprovement(100, 1000, 5, 0), 0.0);
  EXPECT_EQ(internal::CaseEnergyImprovement(100, 1000, 0, 0), 0.0);
}

// Regis & Shoemaker's score: weight 1 picks the least predicted value,
// weight 0 the candidate farthest from the taken sites; candidates at a
// taken site, with no finite prediction or inadmissible are never picked.
TEST(OptimizerSteps, RbfScoreWeighsValueAgainstDistance) {
  Eigen::MatrixXd cand(5, 1);
  cand << 0.0, 0.2, 0.5, 0.9, 1.0;
  const std::vector<Eigen::VectorXd> taken = {Eigen::VectorXd::Constant(1, 0.0)};
  const auto value = [](const Eigen::VectorXd& u) {
    return u(0) == 0.5 ? std::numeric_limits<double>::infinity() : std::abs(u(0) - 0.25);
  };
  const auto admissible = [](const Eigen::VectorXd& u) { return u(0) != 1.0; };
  const auto pick = [&](double w) {
    const std::optional<Eigen::VectorXd> u = internal::RbfScorePick(cand, taken, w, value, admissible);
    return u ? (*u)(0) : -1.0;
  };
  EXPECT_EQ(pick(1.0), 0.2);
  EXPECT_EQ(pick(0.0), 0.9);
  const auto none = [](const Eigen::VectorXd&) { return false; };
  EXPECT_FALSE(internal::RbfScorePick(cand, taken, 0.5, value, none));
}

// Exploration: the admissible candidate farthest from the taken sites.
TEST(OptimizerSteps, FarthestCandidateSkipsInadmissibleAndTaken) {
  Eigen::MatrixXd cand(4, 1);
  cand << 0.0, 0.4, 0.7, 1.0;
  const std::vector<Eigen::VectorXd> taken = {Eigen::VectorXd::Constant(1, 0.0)};
  const auto all = [](const Eigen::VectorXd&) { return true; };
  const auto not_one = [](const Eigen::VectorXd& u) { return u(0) != 1.0; };
  EXPECT_EQ((*internal::FarthestCandidate(cand, taken, all))(0), 1.0);
  EXPECT_EQ((*internal::FarthestCandidate(cand, taken, not_one))(0), 0.7);
  const std::vector<Eigen::VectorXd> every = {cand.row(0), cand.row(1), cand.row(2), cand.row(3)};
  EXPECT_FALSE(internal::FarthestCandidate(cand, every, all));
}

// Known features of x as extra inputs of the case powers: the power
// P = 1 - 0.5 h(x), h = exp(-10 (x0 + x1)), is steep in x near the origin but
// linear in the feature h, and f = N / P with N = 1 + x0 + x1 has its
// minimum g* along the line x0 + x1 = s* (found here by golden section).
// With h as a feature the final model predicts f over the box (away from
// the origin corner, where h is extrapolated) far better than in x alone,
// and the optimum is reached within 1e-4.
TEST(Optimizer, FeaturesMakeASteepPowerSmooth) {
  const auto h = [](const Eigen::VectorXd& x) { return std::exp(-10 * (x(0) + x(1))); };
  OptimizerProblem p;
  p.lower = Eigen::Vector2d(0, 0);
  p.upper = Eigen::Vector2d(1, 1);
  p.numerator = [](const Eigen::VectorXd& x) { return 1 + x(0) + x(1); };
  p.case_weights = {1.0};
  p.evaluate = [&](const std::vector<Eigen::VectorXd>& xs) {
    std::vector<Outcome> out;
    for (const auto& x : xs) {
      const double power = 1 - 0.5 * h(x);
      out.push_back({p.numerator(x) / power, {true}, {power}, false});
    }
    return out;
  };
  const auto g = [](double t) { return (1 + t) / (1 - 0.5 * std::exp(-10 * t)); };
  double a = 0, b = 1;
  for (int i = 0; i < 200; ++i) {
    const double m1 = a + 0.382 * (b - a), m2 = a + 0.618 * (b - a);
    (g(m1) < g(m2) ? b : a) = g(m1) < g(m2) ? m2 : m1;
  }
  const double gstar = g(0.5 * (a + b));
  OptimizerOptions o;
  o.initial = GridDesign(p.lower, p.upper, 4, 4);
  o.budget = 30;
  const OptimizerResult plain = RunOptimizer(p, o);
  p.features = [&](const Eigen::VectorXd& x) { return Eigen::VectorXd::Constant(1, h(x)); };
  const OptimizerResult featured = RunOptimizer(p, o);
  const auto rms = [&](const OptimizerResult& r) {
    const Eigen::MatrixXd u = SobolPoints(1, 400, 2);
    double sum = 0;
    int n = 0;
    for (int i = 0; i < u.rows(); ++i) {
      const Eigen::VectorXd x = u.row(i).transpose();
      if (x(0) + x(1) < 0.2) continue;
      sum += std::pow(r.predict(x) - p.numerator(x) / (1 - 0.5 * h(x)), 2);
      ++n;
    }
    return std::sqrt(sum / n);
  };
  const double e_plain = rms(plain), e_featured = rms(featured);
  std::printf("features: error %.2e (x alone %.2e), prediction RMSE %.2e (x alone %.2e)\n",
              featured.objective / gstar - 1, plain.objective / gstar - 1, e_featured, e_plain);
  EXPECT_LE(featured.objective, gstar * (1 + 1e-4));
  EXPECT_LT(e_featured, 0.1 * e_plain);
}

TEST(Optimizer, RejectsBadInput) {
  int calls = 0;
  std::vector<Eigen::VectorXd> ev;
  const OptimizerProblem p = MakeEdgeProblem(&calls, &ev);
  OptimizerOptions o;
  o.initial = GridDesign(p.lower, p.upper, 2, 2);
  auto with = [&](auto edit) {
    OptimizerOptions oo = o;
    OptimizerProblem pp = p;
    edit(pp, oo);
    return [pp, oo] { RunOptimizer(pp, oo); };
  };
  EXPECT_TRUE(testing::ThrowsWith(with([](auto&, auto& oo) { oo.budget = 0; }), "budget"));
  EXPECT_TRUE(testing::ThrowsWith(with([](auto&, auto& oo) { oo.batch = 0; }), "batch"));
  EXPECT_TRUE(testing::ThrowsWith(with([](auto&, auto& oo) { oo.tolerance = 0; }), "tolerance"));
  EXPECT_TRUE(testing::ThrowsWith(
      with([](auto& pp, auto&) { pp.upper = pp.lower; }), "lower < upper"));
  EXPECT_TRUE(testing::ThrowsWith(
      with([](auto&, auto& oo) { oo.initial(0, 0) = 100; }), "outside the box"));
  EXPECT_TRUE(testing::ThrowsWith(
      with([](auto& pp, auto&) { pp.admissible = [](const Eigen::VectorXd&) { return false; }; }),
      "no point of the initial design is admissible"));
  EXPECT_TRUE(testing::ThrowsWith(
      with([](auto& pp, auto&) { pp.case_weights.pop_back(); }), "cases, expected 2"));
  EXPECT_TRUE(testing::ThrowsWith(
      with([](auto& pp, auto&) { pp.case_weights[1] *= 1.01; }), "is not N / sum w_k P_k"));
  EXPECT_TRUE(testing::ThrowsWith(
      with([](auto&, auto& oo) {
        oo.initial = GridDesign(Eigen::Vector2d(36, 6), Eigen::Vector2d(78, 24), 3, 3);
        oo.budget = 5;
      }),
      "more than the budget"));
  EXPECT_TRUE(testing::ThrowsWith(
      with([](auto& pp, auto&) {
        const auto inner = pp.evaluate;
        pp.evaluate = [inner](const std::vector<Eigen::VectorXd>& xs) {
          std::vector<Outcome> out = inner(xs);
          out.back().objective = std::nan("");
          return out;
        };
      }),
      "NaN"));
  EXPECT_TRUE(testing::ThrowsWith([] { LatinHypercube(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), 1, 1); },
                                  "n >= 2"));
  EXPECT_TRUE(testing::ThrowsWith([] { ParseOptimizerSurrogate("gp"); }, "kriging or rbf"));
  EXPECT_TRUE(testing::ThrowsWith(with([](auto&, auto& oo) { oo.candidates = 0; }), "candidates"));
}

TEST(Optimizer, OptionsIsValidNamesTheField) {
  OptimizerOptions o;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));  // no initial design
  EXPECT_NE(why.find("initial"), std::string::npos) << why;
  o.initial = GridDesign(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), 2, 2);
  EXPECT_TRUE(o.IsValid(&why)) << why;
  for (const auto& [edit, field] :
       std::vector<std::pair<std::function<void(OptimizerOptions*)>, std::string>>{
           {[](OptimizerOptions* x) { x->budget = 0; }, "budget"},
           {[](OptimizerOptions* x) { x->batch = 0; }, "batch"},
           {[](OptimizerOptions* x) { x->tolerance = std::nan(""); }, "tolerance"},
           {[](OptimizerOptions* x) { x->refine = 0; }, "refine"},
           {[](OptimizerOptions* x) { x->max_local_evaluations = 0; }, "max_local_evaluations"}}) {
    OptimizerOptions bad = o;
    edit(&bad);
    EXPECT_FALSE(bad.IsValid(&why)) << field;
    EXPECT_NE(why.find(field), std::string::npos) << why;
  }
}

// A grid design's values are the sweep's (AxisGrid::Values) bit for bit,
// so that the store finds a swept plant again.
TEST(Optimizer, GridDesignHasTheSweepGridValues) {
  const Eigen::Vector2d lo(0.2, 1.0 / 3), hi(0.9, 2.9);
  const Eigen::MatrixXd g = GridDesign(lo, hi, 3, 41);
  const std::vector<double> a = AxisGrid{lo(0), hi(0), 3}.Values();
  const std::vector<double> b = AxisGrid{lo(1), hi(1), 41}.Values();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 41; ++j) {
      EXPECT_EQ(g(i * 41 + j, 0), a[i]);
      EXPECT_EQ(g(i * 41 + j, 1), b[j]);
    }
  }
}

TEST(Optimizer, DesignsLieInTheBox) {
  const Eigen::Vector2d lo(36, 6), hi(78, 24);
  const Eigen::MatrixXd g = GridDesign(lo, hi, 4, 4);
  ASSERT_EQ(g.rows(), 16);
  EXPECT_EQ(g(15, 0), 78.0);
  EXPECT_EQ(g(15, 1), 24.0);
  EXPECT_EQ(g(0, 0), 36.0);
  const Eigen::MatrixXd l = LatinHypercube(lo, hi, 8, 7);
  for (int k = 0; k < 2; ++k) {
    std::vector<int> strata;
    for (int i = 0; i < 8; ++i) {
      const double u = (l(i, k) - lo(k)) / (hi(k) - lo(k));
      EXPECT_GE(u, 0);
      EXPECT_LT(u, 1);
      strata.push_back(int(u * 8));
    }
    std::sort(strata.begin(), strata.end());
    for (int i = 0; i < 8; ++i) EXPECT_EQ(strata[i], i);  // one point per stratum
  }
  EXPECT_EQ((LatinHypercube(lo, hi, 8, 7) - l).norm(), 0.0);
}

}  // namespace
}  // namespace fowtccd
