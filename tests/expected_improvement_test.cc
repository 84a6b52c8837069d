#include "surrogate/expected_improvement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "surrogate/kriging.h"
#include "surrogate/sobol.h"

namespace fowtccd {
namespace {

// Phi and phi from tables: Phi(1) = 0.8413447461, phi(0) = 0.3989422804,
// phi(1) = 0.2419707245, Phi(-2) = 0.0227501319, phi(2) = 0.0539909665.
TEST(ExpectedImprovement, EqualsTheClosedFormAtHandPickedValues) {
  // f* = mu: z = 0, EI = sigma phi(0).
  EXPECT_NEAR(ExpectedImprovement(1, 1, 2), 2 * 0.3989422804, 1e-10);
  // f* - mu = 1, sigma = 1: z = 1, EI = Phi(1) + phi(1).
  EXPECT_NEAR(ExpectedImprovement(2, 1, 1), 0.8413447461 + 0.2419707245, 1e-10);
  // f* - mu = -1, sigma = 0.5: z = -2, EI = -Phi(-2) + 0.5 phi(2).
  EXPECT_NEAR(ExpectedImprovement(0, 1, 0.5), -0.0227501319 + 0.5 * 0.0539909665, 1e-10);
  // sigma = 0: max(f* - mu, 0).
  EXPECT_EQ(ExpectedImprovement(1, 2, 0), 0.0);
  EXPECT_EQ(ExpectedImprovement(2, 1.5, 0), 0.5);
  // Far below the incumbent: no improvement, and never negative.
  EXPECT_GE(ExpectedImprovement(0, 50, 1), 0.0);
  EXPECT_LT(ExpectedImprovement(0, 50, 1), 1e-300);
}

double Branin(const Eigen::VectorXd& x) {
  const double a = 1, b = 5.1 / (4 * M_PI * M_PI), c = 5 / M_PI, r = 6, s = 10,
               t = 1 / (8 * M_PI);
  return a * std::pow(x(1) - b * x(0) * x(0) + c * x(0) - r, 2) +
         s * (1 - t) * std::cos(x(0)) + s;
}
constexpr double kBraninMin = 0.397887357729738;
const Eigen::Vector2d kLo(-5, 0), kHi(10, 15);

Eigen::MatrixXd Design(int n) {
  Eigen::MatrixXd X = SobolPoints(1, n, 2);
  for (int i = 0; i < n; ++i) {
    X.row(i) = (kLo.array() + (kHi - kLo).array() * X.row(i).transpose().array()).transpose();
  }
  return X;
}

TEST(ExpectedImprovement, VanishesAtSampledPoints) {
  const Eigen::MatrixXd X = Design(12);
  Eigen::VectorXd f(X.rows());
  for (int i = 0; i < X.rows(); ++i) f(i) = Branin(X.row(i).transpose());
  KrigingOptions o;
  o.nugget = 0;
  o.lower = kLo;
  o.upper = kHi;
  o.length_scales = Eigen::Vector2d(0.3, 0.4);
  Kriging k(o);
  k.Fit(X, f);
  ASSERT_EQ(k.report().nugget, 0.0);
  const double sd = std::sqrt(k.process_variance());
  for (int i = 0; i < X.rows(); ++i) {
    const SurrogatePrediction p = k.Predict(X.row(i).transpose());
    EXPECT_LE(ExpectedImprovement(f.minCoeff(), p.mean, std::sqrt(p.variance)), 1e-6 * sd);
  }
}

// The maximizer beats a 201 x 201 grid of the same merit and honours the
// known constraint.
TEST(ExpectedImprovement, MaximizerBeatsAFineGridAndKeepsOutOfTheExcludedSet) {
  const Eigen::MatrixXd X = Design(10);
  Eigen::VectorXd f(X.rows());
  for (int i = 0; i < X.rows(); ++i) f(i) = Branin(X.row(i).transpose());
  KrigingOptions o;
  o.lower = kLo;
  o.upper = kHi;
  Kriging k(o);
  k.Fit(X, f);
  InfillOptions io;
  io.admissible = [](const Eigen::VectorXd& x) { return x(0) < 5; };
  const InfillPoint p = MaximizeExpectedImprovement(k, f.minCoeff(), kLo, kHi, io);
  EXPECT_LT(p.x(0), 5.0);
  double grid = 0;
  for (int i = 0; i <= 200; ++i) {
    for (int j = 0; j <= 200; ++j) {
      const Eigen::Vector2d x(-5 + 15.0 * i / 200, 15.0 * j / 200);
      if (x(0) >= 5) continue;
      const SurrogatePrediction q = k.Predict(x);
      grid = std::max(grid, ExpectedImprovement(f.minCoeff(), q.mean, std::sqrt(q.variance)));
    }
  }
  EXPECT_GE(p.merit, grid * (1 - 1e-9));
  EXPECT_NEAR(p.ei, ExpectedImprovement(f.minCoeff(), p.mean, p.sd), 1e-12);
}

// Kriging believer: q distinct points; the first is the one-point
// maximizer; the fantasized refit keeps the length scales.
TEST(ExpectedImprovement, BatchesByBelieverAndConstantLiar) {
  const Eigen::MatrixXd X = Design(10);
  Eigen::VectorXd f(X.rows());
  for (int i = 0; i < X.rows(); ++i) f(i) = Branin(X.row(i).transpose());
  KrigingOptions o;
  o.lower = kLo;
  o.upper = kHi;
  Kriging k(o);
  k.Fit(X, f);
  const InfillOptions io;
  const InfillPoint one = MaximizeExpectedImprovement(k, f.minCoeff(), kLo, kHi, io);
  for (BatchLie lie : {BatchLie::kBeliever, BatchLie::kMinimum, BatchLie::kMean,
                       BatchLie::kMaximum}) {
    const std::vector<InfillPoint> b = ProposeBatch(k, X, f, 4, kLo, kHi, io, lie);
    ASSERT_EQ(b.size(), 4u);
    EXPECT_NEAR((b[0].x - one.x).norm(), 0.0, 1e-12);
    for (size_t i = 0; i < b.size(); ++i) {
      EXPECT_GT(k.DistanceToNearestSite(b[i].x), io.min_site_distance);
      for (size_t j = 0; j < i; ++j) EXPECT_GT((b[i].x - b[j].x).norm(), 1e-3);
    }
  }
  Eigen::MatrixXd X1(X.rows() + 1, 2);
  X1 << X, one.x.transpose();
  Eigen::VectorXd f1(f.size() + 1);
  f1 << f, one.mean;
  const auto fantasy = k.RefitWithSameHyperparameters(X1, f1);
  const auto* fk = dynamic_cast<const Kriging*>(fantasy.get());
  ASSERT_NE(fk, nullptr);
  EXPECT_EQ((fk->length_scales() - k.length_scales()).norm(), 0.0);
  EXPECT_NEAR(fk->Predict(one.x).mean, one.mean, 1e-6 * (1 + std::abs(one.mean)));
}

// Efficient global optimization on Branin from 10 Sobol points, one
// evaluation per iteration, infeasible evaluations (feasible(x) false)
// excluded from the objective's fit and modelled by a kriging classifier of
// +1 (infeasible) / -1 (feasible) labels whose probability of feasibility
// multiplies EI. Returns the best feasible value after `budget` evaluations.
struct EgoResult {
  double best = 1e300;
  Eigen::VectorXd x;
  int evaluations = 0, infeasible = 0, to_tolerance = -1;
};
EgoResult Ego(int budget, const std::function<bool(const Eigen::VectorXd&)>& feasible) {
  Eigen::MatrixXd X = Design(10);
  std::vector<Eigen::VectorXd> all;
  std::vector<double> value;
  std::vector<bool> ok;
  EgoResult r;
  auto evaluate = [&](const Eigen::VectorXd& x) {
    all.push_back(x);
    ok.push_back(feasible(x));
    value.push_back(Branin(x));
    if (!ok.back()) ++r.infeasible;
    if (ok.back() && value.back() < r.best) {
      r.best = value.back();
      r.x = x;
    }
    ++r.evaluations;
    if (r.to_tolerance < 0 && r.best <= kBraninMin * (1 + 1e-3)) r.to_tolerance = r.evaluations;
  };
  for (int i = 0; i < X.rows(); ++i) evaluate(X.row(i).transpose());
  KrigingOptions o;
  o.lower = kLo;
  o.upper = kHi;
  o.starts = 5;
  while (r.evaluations < budget && r.to_tolerance < 0) {
    int nf = 0;
    for (bool b : ok) nf += b;
    Eigen::MatrixXd Xf(nf, 2), Xa(all.size(), 2);
    Eigen::VectorXd ff(nf), label(all.size());
    for (size_t i = 0, j = 0; i < all.size(); ++i) {
      Xa.row(i) = all[i].transpose();
      label(i) = ok[i] ? -1 : 1;
      if (ok[i]) {
        Xf.row(j) = all[i].transpose();
        ff(j++) = value[i];
      }
    }
    Kriging model(o);
    model.Fit(Xf, ff);
    Kriging classifier(o);
    InfillOptions io;
    if (nf < int(all.size())) {
      classifier.Fit(Xa, label);
      io.constraints.push_back(&classifier);
    }
    evaluate(MaximizeExpectedImprovement(model, ff.minCoeff(), kLo, kHi, io).x);
  }
  return r;
}

TEST(Ego, FindsTheBraninMinimumWithinFortyEvaluations) {
  const EgoResult r = Ego(40, [](const Eigen::VectorXd&) { return true; });
  RecordProperty("evaluations_to_1e-3", r.to_tolerance);
  EXPECT_LE(r.best, kBraninMin * (1 + 1e-3)) << "best " << r.best << " after "
                                              << r.evaluations;
  EXPECT_LE(r.evaluations, 40);
}

// The corner x1 > 6, x2 < 6 (holding the third of Branin's three minima,
// (9.42, 2.48)) is infeasible: found only by evaluating. The two other
// minima are feasible; the search reaches one without spending most of its
// budget in the corner, where the objective kriging never gets data.
TEST(Ego, HandlesAnInfeasibleCornerAsAConstraint) {
  auto feasible = [](const Eigen::VectorXd& x) { return !(x(0) > 6 && x(1) < 6); };
  const EgoResult r = Ego(40, feasible);
  RecordProperty("evaluations_to_1e-3", r.to_tolerance);
  RecordProperty("infeasible_evaluations", r.infeasible);
  EXPECT_LE(r.best, kBraninMin * (1 + 1e-3)) << "best " << r.best << " after "
                                              << r.evaluations;
  EXPECT_TRUE(feasible(r.x));
  EXPECT_LE(3 * r.infeasible, r.evaluations) << r.infeasible << " infeasible";
}

}  // namespace
}  // namespace fowtccd
