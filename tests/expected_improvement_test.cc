// Expected improvement (surrogate/expected_improvement.h): its closed form
// at hand-picked values, and zero at the sites of an interpolating kriging.
#include "surrogate/expected_improvement.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace fowtccd
