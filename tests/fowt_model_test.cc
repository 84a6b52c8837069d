// The nonlinear model's equations against hand-written ones.
#include "core/model/fowt_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/test_util.h"

namespace fowtccd {
namespace {

std::shared_ptr<const RotorPerformance> ZeroRotor() {
  Eigen::MatrixXd z = Eigen::MatrixXd::Zero(2, 2);
  return std::make_shared<RotorPerformance>(std::vector<double>{1, 20},
                                            std::vector<double>{-10, 40}, z, z);
}

// With Cp = Ct = 0 only structure, gravity and the drivetrain remain: the
// accelerations follow from the 2 x 2 mass matrix by hand.
TEST(FowtModel, StructuralEquationsByHand) {
  const FowtModel m(testing::DefaultConfig(), ZeroRotor(), 51.75, 12.5);
  const FowtParameters& p = m.params();
  const double x[5] = {0.01, 0.02, 0.1, 0.05, 0.6};
  const double u[2] = {1e6, 0.0};
  double xdot[5], y[kNumOutputs];
  // Wind w = z_d * rate + phi_d * tower_vel: no relative wind on the tower.
  const double w0 = p.tower_drag_height * 0.01 + p.tower_drag_mode * 0.1;
  m.Evaluate(x, u, w0, xdot, y);
  const double r1 = p.overhang_moment - p.bq * 0.01 * 0.01 - p.c55 * 0.02 -
                    p.k12 * 0.05;
  const double r2 = p.mode_slope_top * p.overhang_moment - p.c22 * 0.1 -
                    p.k22 * 0.05 - p.k12 * 0.02;
  const double det = p.m11 * p.m22 - p.m12 * p.m12;
  const double acc1 = (p.m22 * r1 - p.m12 * r2) / det;
  const double acc2 = (p.m11 * r2 - p.m12 * r1) / det;
  EXPECT_NEAR(xdot[kPitchRate], acc1, 1e-14);
  EXPECT_DOUBLE_EQ(xdot[kPitch], 0.01);
  EXPECT_NEAR(xdot[kTowerVel], acc2, 1e-12);
  EXPECT_DOUBLE_EQ(xdot[kTowerDefl], 0.1);
  EXPECT_NEAR(xdot[kGenSpeed], -1e6 / p.drivetrain_inertia, 1e-15);
  EXPECT_DOUBLE_EQ(y[kOutGenPower], p.gen_efficiency * 1e6 * 0.6);
  EXPECT_DOUBLE_EQ(y[kOutTwrBsMxt], 1e6);
  // Shear: gravity component minus inertial loads of tower + RNA.
  EXPECT_NEAR(y[kOutTwrBsFxt],
              p.gravity * std::sin(0.02) * p.top_mass -
                  acc1 * p.first_moment_swl - acc2 * p.modal_first_moment,
              1e-6);
  // Quadratic drag opposes the motion for either sign of the rate.
  const double xn[5] = {-0.01, 0.02, 0.1, 0.05, 0.6};
  double xdn[5];
  const double w1 = p.tower_drag_height * -0.01 + p.tower_drag_mode * 0.1;
  m.Evaluate(xn, u, w1, xdn, static_cast<double*>(nullptr));
  EXPECT_NEAR(xdot[kPitchRate] - xdn[kPitchRate],
              -2 * p.bq * 1e-4 * p.m22 / det, 1e-15);
  // Tower drag alone (no rotor loads), platform at rest in 12 m/s wind.
  const double xr[5] = {0, 0, 0, 0, 0.6};
  double xa[5], ya[kNumOutputs];
  m.Evaluate(xr, u, 12.0, xa, ya);
  const double fd = 0.5 * 1.225 * 0.5 * 1272.2 * 144;
  const double s1 = fd * p.tower_drag_height + p.overhang_moment;
  const double s2 = p.mode_slope_top * p.overhang_moment + fd * p.tower_drag_mode;
  const double a1 = (p.m22 * s1 - p.m12 * s2) / det;
  const double a2 = (p.m11 * s2 - p.m12 * s1) / det;
  EXPECT_NEAR(xa[kPitchRate], a1, 1e-14);
  EXPECT_NEAR(xa[kTowerVel], a2, 1e-12);
  EXPECT_NEAR(ya[kOutTwrBsFxt],
              fd - a1 * p.first_moment_swl - a2 * p.modal_first_moment, 1e-6);
}

TEST(FowtModel, AerodynamicsUseRelativeRotorNormalWind) {
  const StudyConfig& c = testing::DefaultConfig();
  const FowtModel m(c, LoadRotorPerformance(c), 51.75, 12.5);
  const FowtParameters& p = m.params();
  const double w = 11.0, pitch = 0.05, rate = 0.01, tvel = 0.2, omega = 0.7;
  const double x[5] = {rate, pitch, tvel, 0.0, omega};
  const double u[2] = {1.5e7, 0.03};
  double xdot[5], y[kNumOutputs];
  m.Evaluate(x, u, w, xdot, y);
  const double vn = (w - p.hub_height * rate - tvel) * std::cos(pitch + 6 * M_PI / 180);
  const double tsr = omega * p.rotor_radius / vn;
  const double q = 0.5 * 1.225 * M_PI * p.rotor_radius * p.rotor_radius * vn * vn;
  EXPECT_NEAR(y[kOutRotorWind], vn, 1e-12);
  EXPECT_NEAR(y[kOutTsr], tsr, 1e-12);
  EXPECT_NEAR(y[kOutRotorThrust], q * m.rotor().Ct(tsr, 0.03), 1e-6);
  EXPECT_NEAR(y[kOutRotorTorque], q * vn * m.rotor().Cp(tsr, 0.03) / omega, 1e-5);
  EXPECT_NEAR(xdot[kGenSpeed], (y[kOutRotorTorque] - 1.5e7) / p.drivetrain_inertia,
              1e-14);
}

TEST(FowtModel, StaticStabilityVerdicts) {
  const StudyConfig& c = testing::DefaultConfig();
  const auto rotor = LoadRotorPerformance(c);
  std::string why;
  EXPECT_TRUE(FowtModel(c, rotor, 51.75, 12.5).StaticallyStable(&why)) << why;
  EXPECT_FALSE(FowtModel(c, rotor, 36, 6).StaticallyStable(&why));
  EXPECT_NE(why.find("no static pitch stability: C55 = -"), std::string::npos)
      << why;
}

}  // namespace
}  // namespace fowtccd
