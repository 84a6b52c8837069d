#include "surrogate/kriging.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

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

// The conditioning guard raises tau from max(tau, 1e-12) by factors of 10
// and stops at the first value with rcond >= min_rcond. For n sites, R = C +
// tau I with C a PSD correlation matrix has ||R||_1 <= n + 1 and
// ||R^-1||_1 <= sqrt(n) / tau, so its rcond is at least min_rcond from
// tau0 = sqrt(n) (n + 1) min_rcond on (an rcond estimate is no smaller):
// the guard never ends above max(requested, 1e-12, 10 tau0).
double GuardNuggetBound(int n, double requested, double min_rcond) {
  return std::max({requested, 1e-12, 10 * std::sqrt(double(n)) * (n + 1) * min_rcond});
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

// Three sites x = 0, 1, 4 in the box [0, 4] (u = 0, 0.25, 1), f = 1, 2, 0.5;
// ordinary kriging, Matern 5/2, l = 0.5, no nugget. By hand, with
// k(r) = (1 + sqrt5 r + 5 r^2 / 3) exp(-sqrt5 r), r = |u - u'| / l:
//   R = [1 a b; a 1 c; b c 1], a = k(0.5), b = k(2), c = k(1.5),
//   R^-1 = adj(R) / det R with det R = 1 + 2abc - a^2 - b^2 - c^2 and
//   adj(R) = [1-c^2  bc-a  ac-b; bc-a  1-b^2  ab-c; ac-b  ab-c  1-a^2];
//   beta = 1'R^-1 f / 1'R^-1 1, e = f - beta 1, sigma^2 = e'R^-1 e / 3,
//   log L = -1/2 [3 log(2 pi sigma^2) + log det R + 3];
// at x (u = x / 4), r_i = k(|u - u_i| / l):
//   mean = beta + r'R^-1 e,
//   var  = sigma^2 [1 - r'R^-1 r + (1 - 1'R^-1 r)^2 / 1'R^-1 1].
// (numpy.linalg on the same formulas: beta = 0.8014573975, sigma^2 =
// 1.4432682410, log L = -4.1689158993, mean/var 1.9692813549/0.2397017872
// at x = 2 and 1.4358811554/0.0144447699 at x = 0.4.)
TEST(Kriging, Matern52MatchesThreePointCaseByHand) {
  const double s5 = std::sqrt(5.0), l = 0.5;
  auto k = [&](double du) {
    const double r = std::abs(du) / l;
    return (1 + s5 * r + 5 * r * r / 3) * std::exp(-s5 * r);
  };
  const double u[3] = {0, 0.25, 1}, f[3] = {1, 2, 0.5};
  const double a = k(u[0] - u[1]), b = k(u[0] - u[2]), c = k(u[1] - u[2]);
  const double det = 1 + 2 * a * b * c - a * a - b * b - c * c;
  const double Ri[3][3] = {{(1 - c * c) / det, (b * c - a) / det, (a * c - b) / det},
                           {(b * c - a) / det, (1 - b * b) / det, (a * b - c) / det},
                           {(a * c - b) / det, (a * b - c) / det, (1 - a * a) / det}};
  auto quad = [&](const double* x, const double* y) {  // x' R^-1 y
    double s = 0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) s += x[i] * Ri[i][j] * y[j];
    }
    return s;
  };
  const double one[3] = {1, 1, 1};
  const double beta = quad(one, f) / quad(one, one);
  const double e[3] = {f[0] - beta, f[1] - beta, f[2] - beta};
  const double s2 = quad(e, e) / 3;
  const double logl = -0.5 * (3 * std::log(2 * M_PI * s2) + std::log(det) + 3);

  KrigingOptions o;
  o.kernel = KrigingKernel::kMatern52;
  o.trend = KrigingTrend::kConstant;
  o.lower = Eigen::VectorXd::Constant(1, 0);
  o.upper = Eigen::VectorXd::Constant(1, 4);
  o.length_scales = Eigen::VectorXd::Constant(1, l);
  o.nugget = 0;
  Kriging kr(o);
  kr.Fit(Eigen::Vector3d(0, 1, 4), Eigen::Vector3d(f[0], f[1], f[2]));
  ASSERT_EQ(kr.report().nugget, 0.0) << kr.report().summary;
  EXPECT_NEAR(kr.process_variance(), s2, 1e-10);
  EXPECT_NEAR(kr.process_variance(), 1.4432682410, 1e-9);
  EXPECT_NEAR(kr.log_likelihood(), logl, 1e-10);
  EXPECT_NEAR(kr.log_likelihood(), -4.1689158993, 1e-9);
  EXPECT_NEAR(kr.LogLikelihood(Eigen::VectorXd::Constant(1, std::log(l)), 0.0, nullptr, false),
              logl, 1e-10);
  const double xs[2] = {2.0, 0.4}, means[2] = {1.9692813549, 1.4358811554},
               vars[2] = {0.2397017872, 0.0144447699};
  for (int t = 0; t < 2; ++t) {
    const double ux = xs[t] / 4;
    const double r[3] = {k(ux - u[0]), k(ux - u[1]), k(ux - u[2])};
    const double mean = beta + quad(r, e);
    const double w = 1 - quad(one, r);
    const double var = s2 * (1 - quad(r, r) + w * w / quad(one, one));
    const SurrogatePrediction p = kr.Predict(Eigen::VectorXd::Constant(1, xs[t]));
    EXPECT_NEAR(p.mean, mean, 1e-10) << "x = " << xs[t];
    EXPECT_NEAR(p.mean, means[t], 1e-9) << "x = " << xs[t];
    EXPECT_NEAR(p.variance, var, 1e-10) << "x = " << xs[t];
    EXPECT_NEAR(p.variance, vars[t], 1e-9) << "x = " << xs[t];
  }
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
// raised (none fitted) no further than the guard's bound, and the variance
// at every site within that of the data there (1e-9 sigma^2 for roundoff
// in 1 - r'R^-1 r).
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
      if (fit_nugget) {  // the ML estimate within its bounds
        EXPECT_GE(rep.nugget_requested, o.nugget * (1 - 1e-12)) << rep.summary;
        EXPECT_LE(rep.nugget_requested, o.nugget_max * (1 + 1e-12)) << rep.summary;
      } else {  // sites 1e-9 apart: R(tau = 0) is numerically singular
        EXPECT_TRUE(rep.nugget_raised) << rep.summary;
      }
      EXPECT_LE(rep.nugget, GuardNuggetBound(rep.sites, rep.nugget_requested, o.min_rcond))
          << rep.summary;
      EXPECT_GE(rep.rcond, o.min_rcond) << rep.summary;
      EXPECT_TRUE(std::isfinite(k.log_likelihood()));
      const Eigen::MatrixXd grid = SobolPoints(1, 200, 2);
      for (int i = 0; i < grid.rows(); ++i) {
        const SurrogatePrediction p =
            k.Predict(Eigen::Vector2d(2 * grid(i, 0), 3 * grid(i, 1)));
        ASSERT_TRUE(std::isfinite(p.mean) && std::isfinite(p.variance)) << rep.summary;
      }
      // At a site the data value is an unbiased predictor of the latent
      // function with error variance sigma^2 tau, so the kriging variance
      // (the least among such predictors) is no larger.
      for (int i = 0; i < Y.rows(); ++i) {
        const SurrogatePrediction p = k.Predict(Y.row(i).transpose());
        EXPECT_LE(p.variance, k.process_variance() * (k.nugget() + 1e-9)) << rep.summary;
      }
      EXPECT_TRUE(k.LeaveOneOutResiduals().allFinite());
      EXPECT_TRUE(k.LeaveOneOutVariances().allFinite());
    }
  }
}

// Eight sites of Wavy (X, f) and the same plus a copy of site 3 moved by
// 1e-12 (Y, g), valued Wavy there, or f_3 + 0.1 when `inconsistent`.
void WithNearCopyOfSite3(bool inconsistent, Eigen::MatrixXd* X, Eigen::VectorXd* f,
                         Eigen::MatrixXd* Y, Eigen::VectorXd* g) {
  Sample(8, X, f);
  Y->resize(9, 2);
  g->resize(9);
  *Y << *X, X->row(3) + Eigen::RowVector2d(1e-12, -1e-12);
  *g << *f, inconsistent ? (*f)(3) + 0.1 : Wavy(Y->row(8).transpose());
}

// Eight sites of Wavy plus a copy of site 3 moved by 1e-12 (value Wavy
// there): merged (default tolerance) or kept and handled by the nugget
// guard (tolerance 0), the predictions equal those without the copy.
TEST(Kriging, NearDuplicateWithConsistentValuePredictsAsWithoutIt) {
  Eigen::MatrixXd X, Y;
  Eigen::VectorXd f, g;
  WithNearCopyOfSite3(false, &X, &f, &Y, &g);
  const double scale = f.cwiseAbs().maxCoeff();
  const Eigen::MatrixXd held = SobolPoints(100, 25, 2);
  for (auto kern : {KrigingKernel::kSquaredExponential, KrigingKernel::kMatern52}) {
    for (double tol : {1e-12, 0.0}) {
      KrigingOptions o = Fixed(kern, KrigingTrend::kConstant, 0.3);
      o.duplicate_tolerance = tol;
      Kriging base(o), dup(o);
      base.Fit(X, f);
      dup.Fit(Y, g);
      ASSERT_EQ(base.report().nugget, 0.0) << base.report().summary;
      const SurrogateFitReport& rep = dup.report();
      if (tol > 0) {
        EXPECT_EQ(rep.merged_duplicates, 1) << rep.summary;
        EXPECT_EQ(rep.nugget, 0.0) << rep.summary;
      } else {
        EXPECT_EQ(rep.merged_duplicates, 0) << rep.summary;
        EXPECT_TRUE(rep.nugget_raised) << rep.summary;
        EXPECT_LE(rep.nugget, GuardNuggetBound(9, 0.0, o.min_rcond)) << rep.summary;
        EXPECT_GE(rep.rcond, o.min_rcond) << rep.summary;
      }
      for (int i = 0; i < held.rows(); ++i) {
        const Eigen::Vector2d x(2 * held(i, 0), 3 * held(i, 1));
        EXPECT_NEAR(dup.Predict(x).mean, base.Predict(x).mean, 1e-6 * scale)
            << rep.summary << " at " << x.transpose();
      }
    }
  }
}

// The copy of site 3 carries f_3 + 0.1: whether merged or kept with a
// nugget, the fit stands, and the mean there lies between the two values.
TEST(Kriging, NearDuplicateWithInconsistentValuesAveragesThem) {
  Eigen::MatrixXd X, Y;
  Eigen::VectorXd f, g;
  WithNearCopyOfSite3(true, &X, &f, &Y, &g);
  const Eigen::MatrixXd held = SobolPoints(100, 25, 2);
  for (auto kern : {KrigingKernel::kSquaredExponential, KrigingKernel::kMatern52}) {
    for (double tol : {1e-12, 0.0}) {
      KrigingOptions o = Fixed(kern, KrigingTrend::kConstant, 0.3);
      o.duplicate_tolerance = tol;
      Kriging k(o);
      ASSERT_NO_THROW(k.Fit(Y, g));
      const SurrogateFitReport& rep = k.report();
      EXPECT_LE(rep.nugget, GuardNuggetBound(9, 0.0, o.min_rcond)) << rep.summary;
      const SurrogatePrediction p = k.Predict(X.row(3).transpose());
      ASSERT_TRUE(std::isfinite(p.mean) && std::isfinite(p.variance)) << rep.summary;
      EXPECT_GE(p.mean, f(3)) << rep.summary;
      EXPECT_LE(p.mean, f(3) + 0.1) << rep.summary;
      if (tol > 0) {
        EXPECT_NEAR(p.mean, f(3) + 0.05, 1e-9) << rep.summary;
      }
      EXPECT_TRUE(std::isfinite(k.process_variance()) && std::isfinite(k.log_likelihood()));
      for (int i = 0; i < held.rows(); ++i) {
        const SurrogatePrediction q = k.Predict(Eigen::Vector2d(2 * held(i, 0), 3 * held(i, 1)));
        EXPECT_TRUE(std::isfinite(q.mean) && std::isfinite(q.variance)) << rep.summary;
      }
    }
    // Maximum likelihood on the merged data: the merged site carries the mean.
    KrigingOptions o;
    o.kernel = kern;
    Kriging ml(o);
    ASSERT_NO_THROW(ml.Fit(Y, g));
    const SurrogatePrediction p = ml.Predict(X.row(3).transpose());
    EXPECT_NEAR(p.mean, f(3) + 0.05, 1e-6) << ml.report().summary;
    EXPECT_TRUE(std::isfinite(p.variance));
  }
}

// Well-separated sites with fixed hyperparameters need no raise: the nugget
// reported is the one asked for, 0 included.
TEST(Kriging, NuggetNotRaisedOnWellSeparatedSites) {
  Eigen::MatrixXd X;
  Eigen::VectorXd f;
  Sample(12, &X, &f);
  for (auto kern : {KrigingKernel::kSquaredExponential, KrigingKernel::kMatern52}) {
    for (double tau : {0.0, 1e-10, 1e-6}) {
      KrigingOptions o = Fixed(kern, KrigingTrend::kConstant, 0.3);
      o.nugget = tau;
      Kriging k(o);
      k.Fit(X, f);
      EXPECT_EQ(k.report().nugget, tau) << k.report().summary;
      EXPECT_FALSE(k.report().nugget_raised) << k.report().summary;
      EXPECT_EQ(k.nugget(), tau);
    }
  }
}

TEST(Kriging, DegenerateDesigns) {
  // One site, or several copies of one: too few for the constant trend.
  for (int copies : {1, 4}) {
    Kriging k;
    const Eigen::MatrixXd X = Eigen::RowVector2d(0.3, 0.7).replicate(copies, 1);
    EXPECT_THROW(k.Fit(X, Eigen::VectorXd::Constant(copies, 2.0)), std::invalid_argument);
    EXPECT_FALSE(k.fitted());
    EXPECT_THROW(k.Predict(Eigen::Vector2d(0.3, 0.7)), std::logic_error);
  }
  Eigen::MatrixXd X;
  Eigen::VectorXd f;
  Sample(10, &X, &f);
  const Eigen::MatrixXd held = SobolPoints(50, 20, 2);
  // Constant data: the mean is that constant everywhere.
  for (auto kern : {KrigingKernel::kSquaredExponential, KrigingKernel::kMatern52}) {
    for (auto trend : {KrigingTrend::kConstant, KrigingTrend::kLinear}) {
      KrigingOptions o;
      o.kernel = kern;
      o.trend = trend;
      Kriging k(o);
      k.Fit(X, Eigen::VectorXd::Constant(X.rows(), 3.7));
      for (int i = 0; i < held.rows() + X.rows(); ++i) {
        const Eigen::Vector2d x = i < held.rows()
                                      ? Eigen::Vector2d(2 * held(i, 0), 3 * held(i, 1))
                                      : Eigen::Vector2d(X.row(i - held.rows()).transpose());
        const SurrogatePrediction p = k.Predict(x);
        EXPECT_NEAR(p.mean, 3.7, 1e-12) << k.report().summary;
        EXPECT_TRUE(std::isfinite(p.variance));
        EXPECT_GE(p.variance, 0.0);
      }
      EXPECT_TRUE(std::isfinite(k.log_likelihood()));
    }
  }
  // Collinear sites in 2-D (a diagonal, and a line along axis 0 where the
  // box has width 1 on axis 1): fine for the constant trend.
  for (int line = 0; line < 2; ++line) {
    Eigen::MatrixXd L(6, 2);
    Eigen::VectorXd h(6);
    for (int i = 0; i < 6; ++i) {
      const double t = 0.4 * i;
      L.row(i) << t, line == 0 ? 1 + 2 * t : 5.0;
      h(i) = std::sin(2 * t);
    }
    for (auto kern : {KrigingKernel::kSquaredExponential, KrigingKernel::kMatern52}) {
      KrigingOptions o;
      o.kernel = kern;
      o.length_scales = Eigen::Vector2d(0.3, 0.3);
      o.nugget = 0;
      Kriging fixed(o);
      fixed.Fit(L, h);
      ASSERT_EQ(fixed.report().nugget, 0.0) << fixed.report().summary;
      for (int i = 0; i < 6; ++i) {
        EXPECT_NEAR(fixed.Predict(L.row(i).transpose()).mean, h(i), 1e-9);
      }
      o.length_scales.resize(0);
      o.nugget = 1e-10;
      Kriging ml(o);
      ml.Fit(L, h);
      for (const Eigen::Vector2d& x :
           {Eigen::Vector2d(0.5, 2.0), Eigen::Vector2d(1.0, 5.0), Eigen::Vector2d(3.0, -1.0)}) {
        for (const Kriging* k : {&fixed, &ml}) {
          const SurrogatePrediction p = k->Predict(x);
          EXPECT_TRUE(std::isfinite(p.mean) && std::isfinite(p.variance)) << k->report().summary;
        }
      }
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

// Points 0..63 of the 10-D sequence times 64 (exact: the first 64 points
// are multiples of 1/64), from SciPy 1.10's
// scipy.stats.qmc.Sobol(10, scramble=False, bits=32).random(64), an
// independent implementation of the same Joe & Kuo new-joe-kuo-6.21201
// direction numbers. Row i is point i: row 0 is the zero point, which
// SobolPoints(0, ...) returns first as well.
constexpr int kSobolTimes64[64][10] = {
    { 0,  0,  0,  0,  0,  0,  0,  0,  0,  0}, {32, 32, 32, 32, 32, 32, 32, 32, 32, 32},
    {48, 16, 16, 16, 48, 48, 16, 48, 48, 48}, {16, 48, 48, 48, 16, 16, 48, 16, 16, 16},
    {24, 24, 40, 56, 24,  8, 24, 56, 56, 40}, {56, 56,  8, 24, 56, 40, 56, 24, 24,  8},
    {40,  8, 56, 40, 40, 56,  8,  8,  8, 24}, { 8, 40, 24,  8,  8, 24, 40, 40, 40, 56},
    {12, 20, 60, 28, 36, 20, 28, 60, 60, 20}, {44, 52, 28, 60,  4, 52, 60, 28, 28, 52},
    {60,  4, 44, 12, 20, 36, 12, 12, 12, 36}, {28, 36, 12, 44, 52,  4, 44, 44, 44,  4},
    {20, 12, 20, 36, 60, 28,  4,  4,  4, 60}, {52, 44, 52,  4, 28, 60, 36, 36, 36, 28},
    {36, 28,  4, 52, 12, 44, 20, 52, 52, 12}, { 4, 60, 36, 20, 44, 12, 52, 20, 20, 44},
    { 6, 30, 30, 42, 18, 62, 34, 54, 30, 10}, {38, 62, 62, 10, 50, 30,  2, 22, 62, 42},
    {54, 14, 14, 58, 34, 14, 50,  6, 46, 58}, {22, 46, 46, 26,  2, 46, 18, 38, 14, 26},
    {30,  6, 54, 18, 10, 54, 58, 14, 38, 34}, {62, 38, 22, 50, 42, 22, 26, 46,  6,  2},
    {46, 22, 38,  2, 58,  6, 42, 62, 22, 18}, {14, 54,  6, 34, 26, 38, 10, 30, 54, 50},
    {10, 10, 34, 54, 54, 42, 62, 10, 34, 30}, {42, 42,  2, 22, 22, 10, 30, 42,  2, 62},
    {58, 26, 50, 38,  6, 26, 46, 58, 18, 46}, {26, 58, 18,  6, 38, 58, 14, 26, 50, 14},
    {18, 18, 10, 14, 46, 34, 38, 50, 26, 54}, {50, 50, 42, 46, 14,  2,  6, 18, 58, 22},
    {34,  2, 26, 30, 30, 18, 54,  2, 42,  6}, { 2, 34, 58, 62, 62, 50, 22, 34, 10, 38},
    { 3, 17, 45, 35,  9, 59, 51, 43, 63,  3}, {35, 49, 13,  3, 41, 27, 19, 11, 31, 35},
    {51,  1, 61, 51, 57, 11, 35, 27, 15, 51}, {19, 33, 29, 19, 25, 43,  3, 59, 47, 19},
    {27,  9,  5, 27, 17, 51, 43, 19,  7, 43}, {59, 41, 37, 59, 49, 19, 11, 51, 39, 11},
    {43, 25, 21, 11, 33,  3, 59, 35, 55, 27}, {11, 57, 53, 43,  1, 35, 27,  3, 23, 59},
    {15,  5, 17, 63, 45, 47, 47, 23,  3, 23}, {47, 37, 49, 31, 13, 15, 15, 55, 35, 55},
    {63, 21,  1, 47, 29, 31, 63, 39, 51, 39}, {31, 53, 33, 15, 61, 63, 31,  7, 19,  7},
    {23, 29, 57,  7, 53, 39, 55, 47, 59, 63}, {55, 61, 25, 39, 21,  7, 23, 15, 27, 31},
    {39, 13, 41, 23,  5, 23, 39, 31, 11, 15}, { 7, 45,  9, 55, 37, 55,  7, 63, 43, 47},
    { 5, 15, 51,  9, 27,  5, 17, 29, 33,  9}, {37, 47, 19, 41, 59, 37, 49, 61,  1, 41},
    {53, 31, 35, 25, 43, 53,  1, 45, 17, 57}, {21, 63,  3, 57, 11, 21, 33, 13, 49, 25},
    {29, 23, 27, 49,  3, 13,  9, 37, 25, 33}, {61, 55, 59, 17, 35, 45, 41,  5, 57,  1},
    {45,  7, 11, 33, 51, 61, 25, 21, 41, 17}, {13, 39, 43,  1, 19, 29, 57, 53,  9, 49},
    { 9, 27, 15, 21, 63, 17, 13, 33, 29, 29}, {41, 59, 47, 53, 31, 49, 45,  1, 61, 61},
    {57, 11, 31,  5, 15, 33, 29, 17, 45, 45}, {25, 43, 63, 37, 47,  1, 61, 49, 13, 13},
    {17,  3, 39, 45, 39, 25, 21, 25, 37, 53}, {49, 35,  7, 13,  7, 57, 53, 57,  5, 21},
    {33, 19, 55, 61, 23, 41,  5, 41, 21,  5}, { 1, 51, 23, 29, 55,  9, 37,  9, 53, 37},
};

TEST(Sobol, MatchesJoeKuoReferencePoints) {
  for (int d = 1; d <= kSobolMaxDimension; ++d) {
    const Eigen::MatrixXd P = SobolPoints(0, 64, d);
    ASSERT_EQ(P.rows(), 64);
    ASSERT_EQ(P.cols(), d);
    for (int i = 0; i < 64; ++i) {
      for (int j = 0; j < d; ++j) {
        EXPECT_EQ(P(i, j), kSobolTimes64[i][j] / 64.0) << "point " << i << " axis " << j;
      }
    }
    const Eigen::MatrixXd Q = SobolPoints(5, 10, d);  // rows: points 5..14
    for (int i = 0; i < 10; ++i) {
      for (int j = 0; j < d; ++j) EXPECT_EQ(Q(i, j), kSobolTimes64[5 + i][j] / 64.0);
    }
  }
  // Far points (the recurrence of every direction number), as numerators
  // over 2^32, from SciPy likewise (fast_forward(i), then random(1)).
  const std::uint32_t index[3] = {1000u, 1048579u, 2147483651u};
  const std::uint32_t num[3][10] = {
      {943718400u, 415236096u, 2227175424u, 2906652672u, 1203765248u, 3896508416u,
       197132288u, 3862953984u, 2151677952u, 297795584u},
      {1073747968u, 3087038464u, 1845000192u, 358397952u, 3853580288u, 2743138304u,
       169805824u, 1442027520u, 3856340992u, 3284629504u},
      {1073741827u, 2505397589u, 2332081083u, 2953248817u, 3489820135u, 2154655085u,
       2150677521u, 200685251u, 1279197875u, 2070778323u}};
  for (int t = 0; t < 3; ++t) {
    const Eigen::MatrixXd P = SobolPoints(index[t], 1, kSobolMaxDimension);
    for (int j = 0; j < kSobolMaxDimension; ++j) {
      EXPECT_EQ(P(0, j), num[t][j] / 4294967296.0) << "point " << index[t] << " axis " << j;
    }
  }
  EXPECT_THROW(SobolPoints(0, 4, 0), std::invalid_argument);
  EXPECT_THROW(SobolPoints(0, 4, kSobolMaxDimension + 1), std::invalid_argument);
}

}  // namespace
}  // namespace fowtccd
