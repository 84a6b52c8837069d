#include "surrogate/rbf_interpolator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fowtccd {
namespace {

Eigen::MatrixXd Grid(int n) {
  Eigen::MatrixXd p(n * n, 2);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) p.row(i * n + j) << 36 + 7.0 * i, 6 + 3.0 * j;
  }
  return p;
}

TEST(RbfInterpolator, InterpolatesDataAndReproducesLinearFunctions) {
  const Eigen::MatrixXd p = Grid(5);
  Eigen::VectorXd lin(p.rows()), curved(p.rows());
  for (int i = 0; i < p.rows(); ++i) {
    lin(i) = 2.0 + 0.5 * p(i, 0) - 3.0 * p(i, 1);
    curved(i) = std::sin(p(i, 0) / 10) * std::cos(p(i, 1) / 5);
  }
  const Eigen::Vector2d scale(42, 18);
  RbfInterpolator a, b;
  std::string err;
  ASSERT_TRUE(a.Fit(p, lin, scale, &err)) << err;
  ASSERT_TRUE(b.Fit(p, curved, scale, &err)) << err;
  for (int i = 0; i < p.rows(); ++i) {
    EXPECT_NEAR(b.Evaluate(p.row(i).transpose()), curved(i), 1e-9);
  }
  for (double x : {37.0, 50.5, 77.0}) {
    for (double y : {6.5, 13.3, 23.9}) {
      EXPECT_NEAR(a.Evaluate(Eigen::Vector2d(x, y)), 2 + 0.5 * x - 3 * y, 1e-8);
    }
  }
}

TEST(RbfInterpolator, RejectsDegenerateSites) {
  Eigen::MatrixXd p(3, 2);
  p << 0, 0, 1, 1, 2, 2;  // collinear
  RbfInterpolator r;
  std::string err;
  EXPECT_FALSE(r.Fit(p, Eigen::Vector3d(1, 2, 3), Eigen::Vector2d(1, 1), &err));
  EXPECT_NE(err.find("singular"), std::string::npos);
}

}  // namespace
}  // namespace fowtccd
