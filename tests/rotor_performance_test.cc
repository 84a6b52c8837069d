// Rotor performance tables: reader, interpolant, extrapolation, Jets, and the
// accuracy of the shipped resampled table against the ROSCO original.
#include "core/model/rotor_performance.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/model/jet_scalar.h"
#include "core/util/paths.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

constexpr double kDeg = M_PI / 180.0;

const RotorPerformance& Shipped() {
  static const RotorPerformance r = RotorPerformance::ReadRosco(
      DataDir() + "/iea15_rotor_performance.txt");
  return r;
}

// A table whose values are a known bilinear function: the interpolant must
// reproduce it exactly everywhere (Hermite with FD slopes is exact on
// functions linear in each variable), including the linear extrapolation.
RotorPerformance Bilinear() {
  std::vector<double> tsr = {2, 3, 5, 6, 8};
  std::vector<double> pitch = {-2, 0, 1, 4};
  Eigen::MatrixXd cp(5, 4), ct(5, 4);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 4; ++j) {
      cp(i, j) = 0.1 + 0.02 * tsr[i] - 0.01 * pitch[j] + 0.003 * tsr[i] * pitch[j];
      ct(i, j) = 0.5 + 0.05 * tsr[i];
    }
  }
  return RotorPerformance(tsr, pitch, cp, ct);
}

TEST(RotorPerformance, ReproducesBilinearFunctionExactly) {
  const RotorPerformance r = Bilinear();
  for (double t : {1.0, 2.0, 2.7, 4.1, 6.0, 7.9, 9.5}) {
    for (double p : {-3.0, -2.0, 0.5, 3.3, 4.0, 6.0}) {
      const double want = 0.1 + 0.02 * t - 0.01 * p + 0.003 * t * p;
      EXPECT_NEAR(r.Cp(t, p * kDeg), want, 1e-13) << t << " " << p;
      EXPECT_NEAR(r.Ct(t, p * kDeg), 0.5 + 0.05 * t, 1e-13);
    }
  }
}

TEST(RotorPerformance, ExactAtNodesOfShippedTable) {
  const RotorPerformance& r = Shipped();
  for (size_t i = 0; i < r.tsr().size(); i += 3) {
    for (size_t j = 0; j < r.pitch_deg().size(); j += 4) {
      EXPECT_NEAR(r.Cp(r.tsr()[i], r.pitch_deg()[j] * kDeg), r.cp_table()(i, j),
                  1e-14);
      EXPECT_NEAR(r.Ct(r.tsr()[i], r.pitch_deg()[j] * kDeg), r.ct_table()(i, j),
                  1e-14);
    }
  }
}

TEST(RotorPerformance, ContinuousAndC1AcrossCellsAndTheEdge) {
  const RotorPerformance& r = Shipped();
  const double p = 3.1 * kDeg;
  // Across an interior TSR node and across the table's upper TSR edge.
  for (double node : {r.tsr()[7], r.tsr().back()}) {
    const double e = 1e-7;
    EXPECT_NEAR(r.Cp(node - e, p), r.Cp(node + e, p), 1e-8);
    const double h = 1e-4;
    const double left = (r.Cp(node, p) - r.Cp(node - h, p)) / h;
    const double right = (r.Cp(node + h, p) - r.Cp(node, p)) / h;
    EXPECT_NEAR(left, right, 1e-3);
  }
  EXPECT_FALSE(r.InTable(14.6, 0.0));
  EXPECT_TRUE(r.InTable(9.0, 0.05));
}

TEST(RotorPerformance, JetDerivativesMatchCentralDifferences) {
  using J = ceres::Jet<double, 2>;
  const RotorPerformance& r = Shipped();
  for (double t : {4.3, 8.9, 13.2, 16.0}) {
    for (double pd : {0.4, 7.7, 21.0}) {
      const double p = pd * kDeg;
      const J v = r.Cp(J(t, 0), J(p, 1));
      const double h = 1e-6;
      const double dt = (r.Cp(t + h, p) - r.Cp(t - h, p)) / (2 * h);
      const double dp = (r.Cp(t, p + h) - r.Cp(t, p - h)) / (2 * h);
      EXPECT_NEAR(v.a, r.Cp(t, p), 1e-15);
      EXPECT_NEAR(v.v[0], dt, 1e-6 * std::max(1.0, std::abs(dt)));
      EXPECT_NEAR(v.v[1], dp, 1e-6 * std::max(1.0, std::abs(dp)));
    }
  }
}

TEST(RotorPerformance, OptimalTsrAndCpMaxPitch) {
  const RotorPerformance& r = Shipped();
  const double lopt = r.OptimalTsr(0.0);
  EXPECT_GT(lopt, 8.0);  // FACTS: peak Cp near TSR 8.5-9 at 0 deg
  EXPECT_LT(lopt, 9.5);
  EXPECT_GT(r.Cp(lopt, 0.0), 0.46);
  // beta*(lambda) maximizes Cp: nearby pitches do no better.
  for (double t : {6.0, 10.0, 13.0}) {
    const double b = r.CpMaxPitch(t);
    EXPECT_GE(r.Cp(t, b) + 1e-12, r.Cp(t, b + 0.01));
    EXPECT_GE(r.Cp(t, b) + 1e-12, r.Cp(t, b - 0.01));
  }
  EXPECT_GT(r.CpMaxPitch(14.0), r.CpMaxPitch(10.0));  // more pitch at high TSR
}

TEST(RotorPerformance, ShippedTableMatchesRoscoWithinStatedAccuracy) {
  FOWTCCD_REQUIRE_SHARED(path, "iea15/Cp_Ct_Cq.IEA15MW.txt");
  const RotorPerformance src = RotorPerformance::ReadRosco(path);
  ASSERT_EQ(src.tsr().size(), 26u);
  ASSERT_EQ(src.pitch_deg().size(), 36u);
  const RotorPerformance& r = Shipped();
  double dcp = 0, dct = 0;
  for (size_t i = 0; i < src.tsr().size(); ++i) {
    for (size_t j = 0; j < src.pitch_deg().size(); ++j) {
      const double t = src.tsr()[i], p = src.pitch_deg()[j];
      if (t < 4 || t > 12 || p < 0 || p > 25) continue;
      dcp = std::max(dcp, std::abs(r.Cp(t, p * kDeg) - src.cp_table()(i, j)));
      dct = std::max(dct, std::abs(r.Ct(t, p * kDeg) - src.ct_table()(i, j)));
    }
  }
  EXPECT_LE(dcp, 0.01);  // issue #2 tolerance
  EXPECT_LE(dct, 0.02);
  RecordProperty("max_abs_dCp", std::to_string(dcp));
  RecordProperty("max_abs_dCt", std::to_string(dct));
  // Off-node too: midpoints of the source grid.
  for (double t = 4.25; t < 12; t += 0.5) {
    for (double p = 0.5; p < 25; p += 1.0) {
      EXPECT_NEAR(r.Cp(t, p * kDeg), src.Cp(t, p * kDeg), 0.01);
      EXPECT_NEAR(r.Ct(t, p * kDeg), src.Ct(t, p * kDeg), 0.02);
    }
  }
}

TEST(RotorPerformance, RoscoTextRoundTrip) {
  const RotorPerformance& r = Shipped();
  const std::string path = testing::TempDir("rotor") + "/t.txt";
  testing::WriteFile(path, r.ToRosco({"round trip"}));
  const RotorPerformance back = RotorPerformance::ReadRosco(path);
  ASSERT_EQ(back.tsr(), r.tsr());
  EXPECT_LE((back.cp_table() - r.cp_table()).cwiseAbs().maxCoeff(), 5e-7);
  EXPECT_LE((back.ct_table() - r.ct_table()).cwiseAbs().maxCoeff(), 5e-7);
}

// Malformed files: each error names the file and the line.
class RotorTableErrors : public ::testing::Test {
 protected:
  std::string Write(const std::string& text) {
    const std::string path = testing::TempDir("rotor") + "/bad.txt";
    testing::WriteFile(path, text);
    return path;
  }
  std::string Table(const std::string& cp_row2) {
    return "# Pitch angle vector, 2 entries\n0 1\n# TSR vector, 2 entries\n"
           "4 5\n# Wind speed\n10\n\n# Power coefficient\n\n0.1 0.2\n" +
           cp_row2 + "\n\n# Thrust coefficient\n\n0.5 0.6\n0.7 0.8\n";
  }
};

TEST_F(RotorTableErrors, Good) {
  const RotorPerformance r = RotorPerformance::ReadRosco(Write(Table("0.3 0.4")));
  EXPECT_DOUBLE_EQ(r.Cp(5.0, 1.0 * kDeg), 0.4);
}

TEST_F(RotorTableErrors, WrongColumnCount) {
  const std::string p = Write(Table("0.3 0.4 0.5"));
  EXPECT_TRUE(testing::ThrowsWith([&] { RotorPerformance::ReadRosco(p); },
                                  p + ":11: Power coefficient row: expected 2 "
                                      "values (one per pitch), found 3"));
}

TEST_F(RotorTableErrors, MissingRow) {
  const std::string p = Write(Table(""));
  EXPECT_TRUE(testing::ThrowsWith([&] { RotorPerformance::ReadRosco(p); },
                                  "expected 2 rows (one per TSR), found 1"));
}

TEST_F(RotorTableErrors, NotANumber) {
  const std::string p = Write(Table("0.3 abc"));
  EXPECT_TRUE(testing::ThrowsWith([&] { RotorPerformance::ReadRosco(p); },
                                  p + ":11: expected a number, got 'abc'"));
  const std::string q = Write(Table("0.3 nan"));
  EXPECT_TRUE(testing::ThrowsWith([&] { RotorPerformance::ReadRosco(q); },
                                  q + ":11: non-finite value 'nan'"));
}

TEST_F(RotorTableErrors, NonIncreasingGridAndMissingSection) {
  const std::string p = Write(
      "# Pitch angle vector\n1 0\n# TSR vector\n4 5\n# Power coefficient\n");
  EXPECT_TRUE(testing::ThrowsWith([&] { RotorPerformance::ReadRosco(p); },
                                  p + ":2: pitch angle vector must be strictly "
                                      "increasing"));
  const std::string q = Write("# Pitch angle vector\n0 1\n# TSR vector\n4 5\n");
  EXPECT_TRUE(testing::ThrowsWith([&] { RotorPerformance::ReadRosco(q); },
                                  "missing section '# Power coefficient'"));
  EXPECT_TRUE(testing::ThrowsWith(
      [] { RotorPerformance::ReadRosco("/nonexistent.txt"); }, "cannot open"));
}

}  // namespace
}  // namespace fowtccd
