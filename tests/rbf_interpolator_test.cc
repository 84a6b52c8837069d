#include "surrogate/rbf_interpolator.h"

#include <gtest/gtest.h>

#include <cmath>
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
  try {
    r.Fit(p, Eigen::Vector3d(1, 2, 3));
    ADD_FAILURE() << "collinear sites accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos);
  }
  EXPECT_FALSE(r.fitted());
  EXPECT_THROW(r.Evaluate(Eigen::Vector2d(0, 0)), std::logic_error);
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
