#include "surrogate/kriging.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "surrogate/sobol.h"

namespace fowtccd {
namespace {

double Wavy(const Eigen::VectorXd& x) {
  return std::sin(3 * x(0)) * std::cos(2 * x(1)) + 0.5 * x(0) * x(1);
}

// n Sobol points scaled to [0, 2] x [0, 3] and their Wavy values.
void Sample(int n, Eigen::MatrixXd* X, Eigen::VectorXd* f) {
  *X = SobolPoints(1, n, 2);
  X->col(0) *= 2;
  X->col(1) *= 3;
  f->resize(n);
  for (int i = 0; i < n; ++i) (*f)(i) = Wavy(X->row(i).transpose());
}

KrigingOptions Fixed(KrigingKernel k, KrigingTrend t, double l) {
  KrigingOptions o;
  o.kernel = k;
  o.trend = t;
  o.lower = Eigen::Vector2d(0, 0);
  o.upper = Eigen::Vector2d(2, 3);
  o.length_scales = Eigen::Vector2d(l, 1.3 * l);
  o.nugget = 0;
  return o;
}

// Two sites x = 10, 14 in the box [10, 14] (u = 0, 1), f = 1, 3; ordinary
// kriging, squared exponential, l = 1, no nugget. By hand:
//   rho = c(0, 1) = e^-1/2 = 0.60653066, R = [1 rho; rho 1], F = (1, 1)'.
//   beta = 1'R^-1 f / 1'R^-1 1 = 2 (symmetry); e = (-1, 1) is an eigenvector
//   of R with eigenvalue 1 - rho, so alpha = e / (1 - rho) and
//   sigma^2 = e'alpha / 2 = 1 / (1 - rho) = 2.54149408.
//   log L = -1/2 [2 log(2 pi sigma^2) + log(1 - rho^2) + 2] = -3.54129162.
// At x = 11 (u = 0.25): r = (e^-1/32, e^-9/32) = (0.96923323, 0.75483960),
//   mean = beta + r'alpha = 2 + (r2 - r1) / (1 - rho) = 1.45511985,
//   with R^-1 = [1 -rho; -rho 1] / (1 - rho^2), 1'R^-1 1 = 2 / (1 + rho):
//   var = sigma^2 [1 - (r1^2 + r2^2 - 2 rho r1 r2) / (1 - rho^2)
//                  + (1 - (r1 + r2) / (1 + rho))^2 (1 + rho) / 2]
//       = 0.05282007.
TEST(Kriging, MatchesTwoPointCaseByHand) {
  KrigingOptions o;
  o.kernel = KrigingKernel::kSquaredExponential;
  o.lower = Eigen::VectorXd::Constant(1, 10);
  o.upper = Eigen::VectorXd::Constant(1, 14);
  o.length_scales = Eigen::VectorXd::Constant(1, 1.0);
  o.nugget = 0;
  Kriging k(o);
  k.Fit(Eigen::Vector2d(10, 14), Eigen::Vector2d(1, 3));
  const double rho = std::exp(-0.5), r1 = std::exp(-1.0 / 32), r2 = std::exp(-9.0 / 32);
  const double s2 = 1 / (1 - rho);
  const double var = s2 * (1 - (r1 * r1 + r2 * r2 - 2 * rho * r1 * r2) / (1 - rho * rho) +
                           std::pow(1 - (r1 + r2) / (1 + rho), 2) * (1 + rho) / 2);
  EXPECT_NEAR(k.process_variance(), s2, 1e-12);
  EXPECT_NEAR(k.process_variance(), 2.54149408, 1e-8);
  EXPECT_NEAR(k.log_likelihood(), -3.54129162, 1e-8);
  const SurrogatePrediction p = k.Predict(Eigen::VectorXd::Constant(1, 11));
  EXPECT_NEAR(p.mean, 2 + (r2 - r1) / (1 - rho), 1e-12);
  EXPECT_NEAR(p.mean, 1.45511985, 1e-8);
  EXPECT_NEAR(p.variance, var, 1e-12);
  EXPECT_NEAR(p.variance, 0.05282007, 1e-8);
  EXPECT_EQ(k.report().nugget, 0.0);
}

TEST(Kriging, InterpolatesItsDataWithoutNugget) {
  Eigen::MatrixXd X;
  Eigen::VectorXd f;
  Sample(14, &X, &f);
  for (auto kern : {KrigingKernel::kSquaredExponential, KrigingKernel::kMatern52}) {
    for (auto trend : {KrigingTrend::kConstant, KrigingTrend::kLinear}) {
      Kriging k(Fixed(kern, trend, 0.3));
      k.Fit(X, f);
      ASSERT_EQ(k.report().nugget, 0.0) << k.report().summary;
      for (int i = 0; i < X.rows(); ++i) {
        const SurrogatePrediction p = k.Predict(X.row(i).transpose());
        EXPECT_NEAR(p.mean, f(i), 1e-9);
        EXPECT_NEAR(p.variance, 0.0, 1e-9 * k.process_variance());
      }
    }
  }
}

// Dubrule's closed form against n refits without each site, hyperparameters
// held: residuals agree, and so do the variances once each is divided by
// its own fit's sigma^2 (the closed form keeps the full fit's sigma^2).
TEST(Kriging, LeaveOneOutClosedFormEqualsRefits) {
  Eigen::MatrixXd X;
  Eigen::VectorXd f;
  Sample(13, &X, &f);
  for (auto trend : {KrigingTrend::kConstant, KrigingTrend::kLinear}) {
    for (auto kern : {KrigingKernel::kSquaredExponential, KrigingKernel::kMatern52}) {
      const KrigingOptions o = Fixed(kern, trend, 0.35);
      Kriging full(o);
      full.Fit(X, f);
      ASSERT_EQ(full.report().nugget, 0.0);
      const Eigen::VectorXd res = full.LeaveOneOutResiduals();
      const Eigen::VectorXd var = full.LeaveOneOutVariances();
      const int n = X.rows();
      for (int i = 0; i < n; ++i) {
        Eigen::MatrixXd Xi(n - 1, 2);
        Eigen::VectorXd fi(n - 1);
        for (int j = 0, r = 0; j < n; ++j) {
          if (j == i) continue;
          Xi.row(r) = X.row(j);
          fi(r++) = f(j);
        }
        Kriging part(o);
        part.Fit(Xi, fi);
        const SurrogatePrediction p = part.Predict(X.row(i).transpose());
        EXPECT_NEAR(res(i), f(i) - p.mean, 1e-8 * (1 + std::abs(res(i))));
        EXPECT_NEAR(var(i) / full.process_variance(), p.variance / part.process_variance(),
                    1e-8 * (1 + var(i) / full.process_variance()));
      }
    }
  }
}

TEST(Kriging, LikelihoodGradientMatchesDifferences) {
  Eigen::MatrixXd X;
  Eigen::VectorXd f;
  Sample(12, &X, &f);
  for (auto kern : {KrigingKernel::kSquaredExponential, KrigingKernel::kMatern52}) {
    for (auto trend : {KrigingTrend::kConstant, KrigingTrend::kLinear}) {
      Kriging k(Fixed(kern, trend, 0.4));
      k.Fit(X, f);
      const Eigen::Vector2d lls(std::log(0.25), std::log(0.6));
      const double tau = 1e-3;
      Eigen::VectorXd g;
      k.LogLikelihood(lls, tau, &g, true);
      ASSERT_EQ(g.size(), 3);
      const double h = 1e-5;
      for (int j = 0; j < 2; ++j) {
        Eigen::Vector2d a = lls, b = lls;
        a(j) += h;
        b(j) -= h;
        const double fd = (k.LogLikelihood(a, tau, nullptr, false) -
                           k.LogLikelihood(b, tau, nullptr, false)) / (2 * h);
        EXPECT_NEAR(g(j), fd, 1e-6 * (1 + std::abs(fd)));
      }
      const double fd = (k.LogLikelihood(lls, tau * std::exp(h), nullptr, false) -
                         k.LogLikelihood(lls, tau * std::exp(-h), nullptr, false)) / (2 * h);
      EXPECT_NEAR(g(2), fd, 1e-6 * (1 + std::abs(fd)));
    }
  }
}

// The multistart ML estimate is at least as likely as every point of a grid
// over the length-scale bounds.
TEST(Kriging, MaximumLikelihoodBeatsAGridOfLengthScales) {
  Eigen::MatrixXd X;
  Eigen::VectorXd f;
  Sample(16, &X, &f);
  KrigingOptions o;
  o.lower = Eigen::Vector2d(0, 0);
  o.upper = Eigen::Vector2d(2, 3);
  o.nugget = 1e-8;
  Kriging k(o);
  k.Fit(X, f);
  double grid_best = -1e300;
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 20; ++j) {
      const Eigen::Vector2d lls(std::log(1e-2) + i * std::log(1e3) / 20,
                                std::log(1e-2) + j * std::log(1e3) / 20);
      grid_best = std::max(grid_best, k.LogLikelihood(lls, 1e-8, nullptr, false));
    }
  }
  EXPECT_GE(k.log_likelihood(), grid_best - 1e-6) << k.report().summary;
  EXPECT_TRUE((k.length_scales().array() >= 1e-2 - 1e-12).all());
  EXPECT_TRUE((k.length_scales().array() <= 10 + 1e-9).all());
}

// Samples clustering at the optimum (what EGO produces), a near-duplicate
// and exact duplicates: finite predictions, duplicates merged, the nugget
// raised and reported.
TEST(Kriging, SurvivesDuplicatesAndClusters) {
  Eigen::MatrixXd X;
  Eigen::VectorXd f;
  Sample(10, &X, &f);
  const int extra = 12;
  Eigen::MatrixXd Y(X.rows() + extra, 2);
  Eigen::VectorXd g(X.rows() + extra);
  Y.topRows(X.rows()) = X;
  g.head(X.rows()) = f;
  int r = X.rows();
  Y.row(r) = X.row(3);  // exact duplicate, same value
  g(r++) = f(3);
  Y.row(r) = X.row(5);  // exact duplicate, another value
  g(r++) = f(5) + 0.1;
  for (int i = 0; i < extra - 2; ++i) {  // a cluster of 1e-9 .. 1e-6 offsets
    Y.row(r) = X.row(0) + Eigen::RowVector2d(1e-9 * (i + 1), -1e-7 * i);
    g(r) = Wavy(Y.row(r).transpose());
    ++r;
  }
  for (auto kern : {KrigingKernel::kSquaredExponential, KrigingKernel::kMatern52}) {
    for (bool fit_nugget : {false, true}) {
      KrigingOptions o;
      o.kernel = kern;
      o.nugget = fit_nugget ? 1e-10 : 0.0;
      o.fit_nugget = fit_nugget;
      Kriging k(o);
      k.Fit(Y, g);
      const SurrogateFitReport& rep = k.report();
      EXPECT_EQ(rep.merged_duplicates, 2);
      EXPECT_EQ(rep.sites, Y.rows() - 2);
      EXPECT_GT(rep.nugget, 0.0) << rep.summary;
      EXPECT_GE(rep.rcond, o.min_rcond) << rep.summary;
      EXPECT_TRUE(std::isfinite(k.log_likelihood()));
      const Eigen::MatrixXd grid = SobolPoints(1, 200, 2);
      for (int i = 0; i < grid.rows(); ++i) {
        const SurrogatePrediction p =
            k.Predict(Eigen::Vector2d(2 * grid(i, 0), 3 * grid(i, 1)));
        ASSERT_TRUE(std::isfinite(p.mean) && std::isfinite(p.variance)) << rep.summary;
        EXPECT_GE(p.variance, 0.0);
      }
      EXPECT_TRUE(k.LeaveOneOutResiduals().allFinite());
      EXPECT_TRUE(k.LeaveOneOutVariances().allFinite());
    }
  }
}

TEST(Kriging, ReportsMisuse) {
  Kriging k;
  EXPECT_FALSE(k.fitted());
  EXPECT_THROW(k.Predict(Eigen::Vector2d(0, 0)), std::logic_error);
  EXPECT_THROW(k.Fit(Eigen::MatrixXd(3, 2), Eigen::VectorXd(2)), std::invalid_argument);
  Eigen::MatrixXd X(3, 2);
  X << 0, 0, 1, 1, 2, std::nan("");
  EXPECT_THROW(k.Fit(X, Eigen::Vector3d(1, 2, 3)), std::invalid_argument);
  X << 0, 0, 1, 1, 2, 2;  // collinear: no linear trend in 2-D
  KrigingOptions o;
  o.trend = KrigingTrend::kLinear;
  o.length_scales = Eigen::Vector2d(0.5, 0.5);
  Kriging lin(o);
  EXPECT_THROW(lin.Fit(X, Eigen::Vector3d(1, 2, 3)), std::invalid_argument);
  EXPECT_FALSE(lin.fitted());
  EXPECT_THROW(lin.Predict(Eigen::Vector2d(0, 0)), std::logic_error);
}

TEST(Sobol, StratifiesEveryAxisAndElementaryBoxesOfTheFirstTwo) {
  const int m = 8, n = 1 << m;
  const Eigen::MatrixXd P = SobolPoints(0, n, kSobolMaxDimension);
  for (int j = 0; j < P.cols(); ++j) {
    std::vector<int> hits(n, 0);
    for (int i = 0; i < n; ++i) ++hits[int(P(i, j) * n)];
    for (int c = 0; c < n; ++c) EXPECT_EQ(hits[c], 1) << "axis " << j;
  }
  for (int a = 0; a <= m; ++a) {  // boxes 2^-a x 2^-(m-a)
    std::vector<int> hits(n, 0);
    for (int i = 0; i < n; ++i) {
      ++hits[int(P(i, 0) * (1 << a)) * (1 << (m - a)) + int(P(i, 1) * (1 << (m - a)))];
    }
    for (int c = 0; c < n; ++c) EXPECT_EQ(hits[c], 1) << "a = " << a;
  }
}

}  // namespace
}  // namespace fowtccd
