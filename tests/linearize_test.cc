// Linearization by Jets against central finite differences of the model.
#include "core/linear/linearize.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "tests/test_util.h"

namespace fowtccd {
namespace {

// Central differences of f and g in (x, [w, tau, beta]), relative step.
void FiniteDifferences(const FowtModel& m, const OperatingPoint& op,
                       Eigen::MatrixXd* A, Eigen::MatrixXd* B,
                       Eigen::MatrixXd* C, Eigen::MatrixXd* D) {
  A->resize(5, 5);
  B->resize(5, 3);
  C->resize(kNumOutputs, 5);
  D->resize(kNumOutputs, 3);
  auto eval = [&](const double* x, const double* u, double w, double* xd,
                  double* y) { m.Evaluate(x, u, w, xd, y); };
  for (int k = 0; k < 8; ++k) {
    double xp[5], xm[5], up[2], um[2];
    std::copy(op.x.begin(), op.x.end(), xp);
    std::copy(op.x.begin(), op.x.end(), xm);
    std::copy(op.u.begin(), op.u.end(), up);
    std::copy(op.u.begin(), op.u.end(), um);
    double wp = op.wind_mps, wm = op.wind_mps;
    const double base =
        k < 5 ? op.x[k] : (k == 5 ? op.wind_mps : op.u[k - 6]);
    const double h = 1e-6 * std::max(1.0, std::abs(base));
    if (k < 5) {
      xp[k] += h;
      xm[k] -= h;
    } else if (k == 5) {
      wp += h;
      wm -= h;
    } else {
      up[k - 6] += h;
      um[k - 6] -= h;
    }
    double fp[5], fm[5], yp[kNumOutputs], ym[kNumOutputs];
    eval(xp, up, wp, fp, yp);
    eval(xm, um, wm, fm, ym);
    for (int i = 0; i < 5; ++i) {
      const double d = (fp[i] - fm[i]) / (2 * h);
      if (k < 5) (*A)(i, k) = d; else (*B)(i, k - 5) = d;
    }
    for (int i = 0; i < kNumOutputs; ++i) {
      const double d = (yp[i] - ym[i]) / (2 * h);
      if (k < 5) (*C)(i, k) = d; else (*D)(i, k - 5) = d;
    }
  }
}

::testing::AssertionResult Close(const Eigen::MatrixXd& a,
                                 const Eigen::MatrixXd& b, double rel) {
  for (int i = 0; i < a.rows(); ++i) {
    for (int j = 0; j < a.cols(); ++j) {
      const double scale = std::max({1e-8, std::abs(a(i, j)), std::abs(b(i, j)),
                                     1e-7 * a.row(i).cwiseAbs().maxCoeff()});
      if (std::abs(a(i, j) - b(i, j)) > rel * scale) {
        return ::testing::AssertionFailure()
               << "entry (" << i << "," << j << "): AD " << a(i, j) << " FD "
               << b(i, j);
      }
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(Linearize, JacobiansMatchCentralDifferences) {
  const StudyConfig& c = testing::DefaultConfig();
  const auto rotor = LoadRotorPerformance(c);
  for (auto [cs, cd] : {std::pair{51.75, 12.5}, {72.0, 21.0}, {43.0, 15.0}}) {
    const FowtModel m(c, rotor, cs, cd);
    for (double w : {4.0, 9.0, 11.0, 16.0, 24.0}) {
      const TrimResult t = Trim(m, w);
      ASSERT_TRUE(t.ok) << t.message;
      // Perturb the state away from trim so rate-dependent terms count.
      OperatingPoint op = t.point;
      op.x[kPitchRate] = 0.003;
      op.x[kTowerVel] = -0.02;
      // Off the table's pitch nodes: there the interpolant is C1 but not C2,
      // and central differences (not the Jets) carry an O(h) error.
      op.u[kBladePitch] += 0.003;
      const LinearModel lm = Linearize(m, op);
      Eigen::MatrixXd A, B, C, D;
      FiniteDifferences(m, op, &A, &B, &C, &D);
      EXPECT_TRUE(Close(lm.A, A, 1e-5)) << "A at " << w;
      EXPECT_TRUE(Close(lm.B, B, 1e-5)) << "B at " << w;
      EXPECT_TRUE(Close(lm.C, C, 1e-5)) << "C at " << w;
      EXPECT_TRUE(Close(lm.D, D, 1e-5)) << "D at " << w;
    }
  }
}

TEST(Linearize, StructureAndOperatingPoint) {
  const StudyConfig& c = testing::DefaultConfig();
  const FowtModel m(c, LoadRotorPerformance(c), 51.75, 12.5);
  const TrimResult t = Trim(m, 14.0);
  ASSERT_TRUE(t.ok);
  const LinearModel lm = Linearize(m, t.point);
  EXPECT_DOUBLE_EQ(lm.A(kPitch, kPitchRate), 1.0);
  EXPECT_DOUBLE_EQ(lm.A(kTowerDefl, kTowerVel), 1.0);
  EXPECT_DOUBLE_EQ(lm.uop(0), 14.0);
  EXPECT_DOUBLE_EQ(lm.uop(1), t.point.u[0]);
  // Static gain with fixed controls: more wind, more thrust, more pitch.
  const Eigen::MatrixXd gain = -lm.A.fullPivLu().solve(lm.B);
  EXPECT_GT(gain(kPitch, 0), 0);
  EXPECT_LT(lm.B(kGenSpeed, 1), 0);         // more torque slows the rotor
  EXPECT_LT(lm.B(kGenSpeed, 2), 0);         // more pitch, less aero torque
  EXPECT_DOUBLE_EQ(lm.D(kOutTwrBsMxt, 1), 1.0);  // M_s = N tau_g
  const ModalSummary s = AnalyzeModes(lm.A);
  EXPECT_LT(s.max_real_part, 0);  // open-loop stable at 14 m/s
  EXPECT_GT(s.platform_pitch_damping_ratio, 0);
}

TEST(AnalyzeModes, KnownOscillators) {
  // Two decoupled damped oscillators and a real pole.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(5, 5);
  const double w1 = 0.2, z1 = 0.1, w2 = 3.0, z2 = 0.02;
  A(0, 0) = -2 * z1 * w1; A(0, 1) = -w1 * w1; A(1, 0) = 1;
  A(2, 2) = -2 * z2 * w2; A(2, 3) = -w2 * w2; A(3, 2) = 1;
  A(4, 4) = -0.1;
  const ModalSummary s = AnalyzeModes(A);
  EXPECT_NEAR(s.platform_pitch_natural_freq_hz, w1 / (2 * M_PI), 1e-12);
  EXPECT_NEAR(s.platform_pitch_freq_hz, w1 * std::sqrt(1 - z1 * z1) / (2 * M_PI),
              1e-12);
  EXPECT_NEAR(s.platform_pitch_damping_ratio, z1, 1e-12);
  EXPECT_NEAR(s.tower_fa_natural_freq_hz, w2 / (2 * M_PI), 1e-12);
  EXPECT_NEAR(s.tower_fa_damping_ratio, z2, 1e-12);
  EXPECT_NEAR(s.max_real_part, -z1 * w1, 1e-12);
}

}  // namespace
}  // namespace fowtccd
