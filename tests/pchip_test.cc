// PCHIP against a closed-form case and scipy's PchipInterpolator.
#include "core/lpv/pchip.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/test_util.h"

namespace fowtccd {
namespace {

Eigen::MatrixXd Column(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), v.size());
}

// (0,0), (1,1), (2,4): secants 1, 3; interior slope (3+3)/(3/1+3/3) = 1.5;
// left edge ((2+1)*1 - 1*3)/2 = 0; right edge ((2+1)*3 - 1*1)/2 = 4.
TEST(Pchip, ClosedFormThreePoints) {
  const Pchip p({0, 1, 2}, Column({0, 1, 4}), Extrapolation::kPolynomial);
  EXPECT_NEAR(p.slopes()(0, 0), 0.0, 1e-15);
  EXPECT_NEAR(p.slopes()(1, 0), 1.5, 1e-15);
  EXPECT_NEAR(p.slopes()(2, 0), 4.0, 1e-15);
  // Hermite at t = 1/2 of [0, 1]: 0.5*0 + 0.125*0 + 0.5*1 - 0.125*1.5.
  EXPECT_NEAR(p(0.5)(0), 0.3125, 1e-15);
  Eigen::VectorXd v(1), d;
  p.Evaluate(1.5, v, &d);
  // [1, 2], t = 1/2: 0.5*1 + 0.125*1.5 + 0.5*4 - 0.125*4 = 2.1875.
  EXPECT_NEAR(v(0), 2.1875, 1e-15);
  // derivative: g00*1 + g10*1.5 + g01*4 + g11*4 with t = 1/2, h = 1.
  EXPECT_NEAR(d(0), -1.5 * 1 - 0.25 * 1.5 + 1.5 * 4 - 0.25 * 4, 1e-14);
}

// Reference values from scipy.interpolate.PchipInterpolator (scipy 1.10,
// Debian 12 python3-scipy), extrapolate=True:
//   x = [3,4,5,6,7.5,9,10,12], y = [0.2,0.5,0.45,0.9,1.7,1.7,1.2,-0.3]
TEST(Pchip, MatchesScipyToTwelveDigits) {
  const std::vector<double> x = {3, 4, 5, 6, 7.5, 9, 10, 12};
  const Pchip p(x, Column({0.2, 0.5, 0.45, 0.9, 1.7, 1.7, 1.2, -0.3}),
                Extrapolation::kPolynomial);
  const double slopes[] = {0.475, 0.0, 0.0, 0.4853932584269663, 0.0, 0.0,
                           -0.5869565217391305, -0.9166666666666666};
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(p.slopes()(k, 0), slopes[k], 1e-12);
  const double q[] = {2.5, 3, 3.3, 4.7, 5.5, 6.0, 7.0, 8.2, 9.0, 9.9, 11.1, 12, 12.8};
  const double v[] = {-0.034374999999999975, 0.2, 0.3346249999999999, 0.4608,
                      0.6143258426966292, 0.9, 1.5465251768622554, 1.7, 1.7,
                      1.2615434782608692, 0.4566929347826089,
                      -0.30000000000000004, -1.0882898550724647};
  const double d[] = {0.4312499999999999, 0.475, 0.41125000000000006,
                      -0.06299999999999997, 0.5536516853932585,
                      0.4853932584269663, 0.5493133583021224, 0.0, 0.0,
                      -0.6397826086956522, -0.765606884057971,
                      -0.9166666666666666, -1.0546376811594202};
  for (int k = 0; k < 13; ++k) {
    Eigen::VectorXd val(1), der;
    p.Evaluate(q[k], val, &der);
    EXPECT_NEAR(val(0), v[k], 1e-12) << q[k];
    EXPECT_NEAR(der(0), d[k], 1e-12) << q[k];
  }
}

TEST(Pchip, ExactAtNodesShapePreservingAndManyChannels) {
  const std::vector<double> x = {3, 5, 6, 9, 14};
  Eigen::MatrixXd y(5, 3);
  y << 0, 1, 5, 1, 1, 4, 2, 1, 3, 2.5, 1, -1, 10, 1, -2;  // increasing, const, decr
  const Pchip p(x, y);
  for (int k = 0; k < 5; ++k) {
    EXPECT_TRUE(p(x[k]).isApprox(y.row(k).transpose(), 1e-15));
  }
  double prev = -1;
  for (double w = 3; w <= 14; w += 0.01) {
    const Eigen::VectorXd v = p(w);
    EXPECT_GE(v(0), prev - 1e-14);  // monotone data stay monotone
    EXPECT_NEAR(v(1), 1.0, 1e-15);   // constants stay constant
    prev = v(0);
  }
}

TEST(Pchip, ExtrapolationPolicies) {
  const std::vector<double> x = {0, 1, 2};
  const Eigen::MatrixXd y = Column({0, 1, 4});
  EXPECT_NEAR(Pchip(x, y, Extrapolation::kLinear)(3.0)(0), 4 + 4 * 1.0, 1e-14);
  EXPECT_NEAR(Pchip(x, y, Extrapolation::kClamp)(3.0)(0), 4.0, 1e-15);
  EXPECT_NEAR(Pchip(x, y, Extrapolation::kLinear)(-1.0)(0), 0.0, 1e-15);
  EXPECT_TRUE(testing::ThrowsWith(
      [&] { Pchip(x, y, Extrapolation::kError)(2.5); },
      "outside the LPV model's range [0, 2]"));
  EXPECT_EQ(ParseExtrapolation("pchip"), Extrapolation::kPolynomial);
  EXPECT_TRUE(testing::ThrowsWith([] { ParseExtrapolation("spline"); },
                                  "expected one of {linear, pchip, clamp, error}"));
}

TEST(Pchip, RejectsBadNodes) {
  EXPECT_TRUE(testing::ThrowsWith([] { Pchip({0, 0, 1}, Column({1, 2, 3})); },
                                  "strictly increasing"));
  EXPECT_TRUE(testing::ThrowsWith([] { Pchip({0}, Column({1})); }, "two nodes"));
  EXPECT_TRUE(testing::ThrowsWith(
      [] { Pchip({0, 1}, Column({1, std::nan("")})); }, "non-finite"));
}

}  // namespace
}  // namespace fowtccd
