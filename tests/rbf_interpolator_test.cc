#include "surrogate/rbf_interpolator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace fowtccd {
namespace {

Eigen::MatrixXd Grid(int n) {
  Eigen::MatrixXd p(n * n, 2);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) p.row(i * n + j) << 36 + 7.0 * i, 6 + 3.0 * j;
  }
  return p;
}

RbfOptions Options(RbfKernel k) {
  RbfOptions o;
  o.kernel = k;
  o.lower = Eigen::Vector2d(36, 6);
  o.upper = Eigen::Vector2d(78, 24);
  return o;
}

TEST(RbfInterpolator, InterpolatesDataAndReproducesLinearFunctions) {
  const Eigen::MatrixXd p = Grid(5);
  Eigen::VectorXd lin(p.rows()), curved(p.rows());
  for (int i = 0; i < p.rows(); ++i) {
    lin(i) = 2.0 + 0.5 * p(i, 0) - 3.0 * p(i, 1);
    curved(i) = std::sin(p(i, 0) / 10) * std::cos(p(i, 1) / 5);
  }
  for (RbfKernel k : {RbfKernel::kThinPlateSpline, RbfKernel::kCubic}) {
    RbfInterpolator a(Options(k)), b(Options(k));
    a.Fit(p, lin);
    b.Fit(p, curved);
    EXPECT_FALSE(a.has_variance());
    EXPECT_EQ(b.report().nugget, 0.0) << b.report().summary;
    for (int i = 0; i < p.rows(); ++i) {
      EXPECT_NEAR(b.Evaluate(p.row(i).transpose()), curved(i), 1e-9);
      EXPECT_EQ(b.Predict(p.row(i).transpose()).variance, 0.0);
    }
    for (double x : {37.0, 50.5, 77.0}) {
      for (double y : {6.5, 13.3, 23.9}) {
        EXPECT_NEAR(a.Evaluate(Eigen::Vector2d(x, y)), 2 + 0.5 * x - 3 * y, 1e-8);
      }
    }
  }
}

TEST(RbfInterpolator, RejectsDegenerateSitesAndEvaluateBeforeFit) {
  Eigen::MatrixXd p(3, 2);
  p << 0, 0, 1, 1, 2, 2;  // collinear
  RbfInterpolator r;
  EXPECT_THROW(r.Evaluate(Eigen::Vector2d(0, 0)), std::logic_error);
  EXPECT_THROW(r.Predict(Eigen::Vector2d(0, 0)), std::logic_error);
  EXPECT_THROW(r.Fit(p, Eigen::Vector3d(1, 2, 3)), std::invalid_argument);
  EXPECT_FALSE(r.fitted());
  EXPECT_THROW(r.Evaluate(Eigen::Vector2d(0, 0)), std::logic_error);
  // Fewer than d + 1 = 3 distinct sites: one site, or copies of one.
  for (int copies : {1, 2, 4}) {
    const Eigen::MatrixXd q = Eigen::RowVector2d(40, 10).replicate(copies, 1);
    for (RbfKernel k : {RbfKernel::kThinPlateSpline, RbfKernel::kCubic}) {
      RbfInterpolator s(Options(k));
      EXPECT_THROW(s.Fit(q, Eigen::VectorXd::Constant(copies, 1.0)), std::invalid_argument);
      EXPECT_FALSE(s.fitted());
      EXPECT_THROW(s.Predict(Eigen::Vector2d(40, 10)), std::logic_error);
    }
  }
}

// Scattered sites (x, y) in [36, 78] x [6, 24], the box from the data;
// mt19937 words scaled by 2^-32 (the same on every platform).
Eigen::MatrixXd Scattered(int n, std::mt19937* gen) {
  Eigen::MatrixXd p(n, 2);
  for (int i = 0; i < n; ++i) {
    p(i, 0) = 36 + 42 * ((*gen)() / 4294967296.0);
    p(i, 1) = 6 + 18 * ((*gen)() / 4294967296.0);
  }
  return p;
}

// The linear tail makes s exact on affine functions, whichever kernel:
// the weights w vanish and the tail is the function itself.
TEST(RbfInterpolator, BothKernelsReproduceAffineFunctionsAtScatteredPoints) {
  std::mt19937 gen(7);
  const Eigen::MatrixXd sites = Scattered(30, &gen);
  const Eigen::MatrixXd at = Scattered(50, &gen);
  const double coef[3][3] = {{2.0, 0.5, -3.0}, {-40.0, 0.01, 0.02}, {0.0, -1.5, 7.0}};
  for (RbfKernel k : {RbfKernel::kThinPlateSpline, RbfKernel::kCubic}) {
    for (const auto& c : coef) {
      auto affine = [&](const Eigen::VectorXd& x) { return c[0] + c[1] * x(0) + c[2] * x(1); };
      Eigen::VectorXd f(sites.rows());
      for (int i = 0; i < sites.rows(); ++i) f(i) = affine(sites.row(i).transpose());
      RbfOptions o;
      o.kernel = k;
      RbfInterpolator r(o);
      r.Fit(sites, f);
      ASSERT_EQ(r.report().nugget, 0.0) << r.report().summary;
      const double scale = f.cwiseAbs().maxCoeff();
      for (int i = 0; i < at.rows(); ++i) {
        const Eigen::VectorXd x = at.row(i).transpose();
        EXPECT_NEAR(r.Evaluate(x), affine(x), 1e-10 * scale) << r.report().summary;
      }
    }
  }
}

// A copy of a site moved by 1e-12 with its own (consistent) value, merged
// (default tolerance) or kept and handled by the smoothing guard (tolerance
// 0): the interpolant equals the one without the copy.
TEST(RbfInterpolator, NearDuplicateWithConsistentValueInterpolatesAsWithoutIt) {
  auto curved = [](const Eigen::VectorXd& x) {
    return std::sin(x(0) / 10) * std::cos(x(1) / 5) + x(1) / 20;
  };
  const Eigen::MatrixXd p = Grid(4);
  Eigen::MatrixXd q(p.rows() + 1, 2);
  q << p, p.row(6) + Eigen::RowVector2d(1e-12, -1e-12);
  Eigen::VectorXd fp(p.rows()), fq(q.rows());
  for (int i = 0; i < q.rows(); ++i) {
    fq(i) = curved(q.row(i).transpose());
    if (i < p.rows()) fp(i) = fq(i);
  }
  const double scale = fp.cwiseAbs().maxCoeff();
  std::mt19937 gen(11);
  const Eigen::MatrixXd at = Scattered(40, &gen);
  for (RbfKernel k : {RbfKernel::kThinPlateSpline, RbfKernel::kCubic}) {
    for (double tol : {1e-12, 0.0}) {
      RbfOptions o = Options(k);
      o.duplicate_tolerance = tol;
      RbfInterpolator base(o), dup(o);
      base.Fit(p, fp);
      dup.Fit(q, fq);
      ASSERT_EQ(base.report().nugget, 0.0) << base.report().summary;
      EXPECT_EQ(dup.report().merged_duplicates, tol > 0 ? 1 : 0) << dup.report().summary;
      for (int i = 0; i < at.rows(); ++i) {
        const Eigen::VectorXd x = at.row(i).transpose();
        EXPECT_NEAR(dup.Evaluate(x), base.Evaluate(x), 1e-6 * scale) << dup.report().summary;
      }
    }
  }
}

TEST(RbfInterpolator, ConstantDataGiveThatConstantEverywhere) {
  std::mt19937 gen(3);
  const Eigen::MatrixXd sites = Scattered(12, &gen);
  const Eigen::MatrixXd at = Scattered(30, &gen);
  for (RbfKernel k : {RbfKernel::kThinPlateSpline, RbfKernel::kCubic}) {
    RbfInterpolator r(Options(k));
    r.Fit(sites, Eigen::VectorXd::Constant(sites.rows(), -2.5));
    for (int i = 0; i < at.rows(); ++i) {
      EXPECT_NEAR(r.Evaluate(at.row(i).transpose()), -2.5, 1e-12) << r.report().summary;
    }
  }
}

TEST(RbfInterpolator, MergesDuplicatesAndSmoothsNearDuplicates) {
  Eigen::MatrixXd p = Grid(4);
  Eigen::MatrixXd q(p.rows() + 2, 2);
  q << p, p.row(5), p.row(7) + Eigen::RowVector2d(1e-10, 0);
  Eigen::VectorXd f(q.rows());
  for (int i = 0; i < q.rows(); ++i) f(i) = std::sin(q(i, 0) / 10) + q(i, 1) / 20;
  for (RbfKernel k : {RbfKernel::kThinPlateSpline, RbfKernel::kCubic}) {
    RbfInterpolator r(Options(k));
    r.Fit(q, f);
    EXPECT_EQ(r.report().merged_duplicates, 1) << r.report().summary;
    EXPECT_TRUE(r.report().nugget_raised) << r.report().summary;
    for (double x : {36.0, 50.0, 77.0}) {
      for (double y : {6.0, 15.0, 24.0}) EXPECT_TRUE(std::isfinite(r.Evaluate(Eigen::Vector2d(x, y))));
    }
    EXPECT_NEAR(r.DistanceToNearestSite(p.row(5).transpose()), 0.0, 1e-15);
  }
}

}  // namespace
}  // namespace fowtccd
