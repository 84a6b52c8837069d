// The generator-torque feedback of OpenFAST/WEIS linearizations: its
// estimate and removal (core/linear/torque_feedback.h) on a manufactured
// model, on fowtccd's open-loop ROM, on SS2py.mat and on the ROSCO `.lin`
// set, and the power optima of the opened SS2py model.
#include "core/linear/torque_feedback.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "apps/common/lpv_source.h"
#include "core/io/matlab_lpv.h"
#include "core/io/openfast_lin.h"
#include "core/lpv/lpv_model.h"
#include "core/model/fowt_model.h"
#include "core/ocp/ceres_solver.h"
#include "core/ocp/ocp_problem.h"
#include "core/wind/turbulence.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

// An open-loop model built from the drivetrain equation with gearbox ratio
// N: states [x0, x1, gen speed], inputs [wind, torque, pitch], outputs
// [aero torque, power-like (depends on the torque input), other]. The speed
// row is s' = (N/J)(Q - N tau) with Q = C_Q x + D_Q u; every other entry is
// random.
LinearModelSet OpenLoopModel(double n, double inertia, int num_points) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  LinearModelSet s;
  s.source = "manufactured";
  s.state_names = {"x0", "x1", kSpeedStateName};
  s.input_names = {"wind_mps", kTorqueInputName, "blade_pitch_rad"};
  s.output_names = {kAeroTorqueOutputName, "gen_power_W", "other"};
  const double c = n / inertia;
  for (int k = 0; k < num_points; ++k) {
    LinearPoint p;
    p.wind_mps = 4.0 + k;
    p.A = Eigen::MatrixXd::NullaryExpr(3, 3, [&] { return u(rng); });
    p.B = Eigen::MatrixXd::NullaryExpr(3, 3, [&] { return u(rng); });
    p.C = Eigen::MatrixXd::NullaryExpr(3, 3, [&] { return u(rng); });
    p.D = Eigen::MatrixXd::NullaryExpr(3, 3, [&] { return u(rng); });
    p.C.row(0) *= 1e7;  // N m
    p.D.row(0) *= 1e6;
    p.D(0, 1) = 0;  // the aerodynamic torque does not see the generator's
    p.A.row(2) = c * p.C.row(0);
    p.B.row(2) = c * p.D.row(0);
    p.B(2, 1) = -c * n;
    p.xop = Eigen::VectorXd::Zero(3);
    p.uop = Eigen::VectorXd::Zero(3);
    p.yop = Eigen::VectorXd::Zero(3);
    s.points.push_back(p);
  }
  s.Validate();
  return s;
}

TEST(TorqueFeedback, InjectedFeedbackIsRecoveredAndRemovedExactly) {
  const double n = 2.0, inertia = 3.2e8;
  const LinearModelSet open = OpenLoopModel(n, inertia, 4);
  const std::vector<double> k = {1.4e7, 3.9e7, 4.3e8, 0.0};  // N m s/rad
  LinearModelSet closed = open;
  AddTorqueFeedback(k, &closed);
  // Closed loop: A_cl = A_ol + b k e_s^T, so the speed column moved.
  EXPECT_GT((closed.points[0].A - open.points[0].A).norm(), 1e-3);

  TorqueFeedbackOptions o;
  o.gearbox_ratio = n;
  const TorqueFeedbackReport r = EstimateTorqueFeedback(closed, o);
  ASSERT_EQ(r.points.size(), 4u);
  for (size_t i = 0; i < k.size(); ++i) {
    EXPECT_NEAR(r.points[i].gain_Nm_s_per_rad, k[i], 1e-9 * 4.3e8) << i;
    EXPECT_LT(r.points[i].drivetrain_mismatch, 1e-12) << i;
    EXPECT_DOUBLE_EQ(r.points[i].wind_mps, open.points[i].wind_mps);
  }
  // The open loop of the open-loop model is itself.
  for (const auto& p : EstimateTorqueFeedback(open, o).points) {
    EXPECT_NEAR(p.gain_Nm_s_per_rad, 0.0, 1e-9 * 4.3e8);
  }

  LinearModelSet reopened = closed;
  const TorqueFeedbackReport removed = RemoveTorqueFeedback(o, &reopened);
  EXPECT_EQ(removed.gains_Nm_s_per_rad().size(), 4u);
  for (size_t i = 0; i < k.size(); ++i) {
    const LinearPoint &a = reopened.points[i], &b = open.points[i];
    // Exact up to the rounding of the term added and taken away, k b and
    // k d (the entries are O(1) here, k up to 4.3e8).
    const double ulps = 64 * std::numeric_limits<double>::epsilon();
    const double added_a = std::abs(k[i]) * b.B.col(1).cwiseAbs().maxCoeff();
    const double added_c = std::abs(k[i]) * b.D.col(1).cwiseAbs().maxCoeff();
    EXPECT_LE((a.A - b.A).cwiseAbs().maxCoeff(), ulps * (1 + added_a)) << i;
    EXPECT_LE((a.C - b.C).cwiseAbs().maxCoeff(), ulps * (1e7 + added_c)) << i;
    EXPECT_EQ(a.B, b.B) << i;
    EXPECT_EQ(a.D, b.D) << i;
  }
  EXPECT_NE(removed.BriefReport().find("430 MN m s/rad at 6 m/s"), std::string::npos)
      << removed.BriefReport();
}

TEST(TorqueFeedback, WrongGearboxRatioOrTorqueUnitIsNamed) {
  LinearModelSet closed = OpenLoopModel(2.0, 3.2e8, 2);
  AddTorqueFeedback({1e7, 2e7}, &closed);
  TorqueFeedbackOptions o;
  o.gearbox_ratio = 1.0;  // the model's is 2
  EXPECT_TRUE(testing::ThrowsWith([&] { (void)EstimateTorqueFeedback(closed, o); },
                                  "manufactured: model at 4 m/s: the speed row is not the "
                                  "drivetrain"));
  // The aerodynamic torque in kN m where N m is expected.
  LinearModelSet kilo = closed;
  for (auto& p : kilo.points) p.C.row(0) /= 1e3, p.D.row(0) /= 1e3;
  o.gearbox_ratio = 2.0;
  EXPECT_TRUE(testing::ThrowsWith([&] { (void)EstimateTorqueFeedback(kilo, o); },
                                  "a wrong gearbox ratio or torque unit?"));
  o.gearbox_ratio = 0;
  EXPECT_THROW((void)EstimateTorqueFeedback(closed, o), std::invalid_argument);
  EXPECT_THROW(AddTorqueFeedback({1.0}, &closed), std::invalid_argument);
  LinearModelSet no_speed = closed;
  no_speed.state_names[2] = "rotor_speed";
  EXPECT_TRUE(testing::ThrowsWith([&] { AddTorqueFeedback({1.0, 1.0}, &no_speed); },
                                  "manufactured: torque feedback needs state 'gen_speed_radps'"));
}

TEST(TorqueFeedback, MissingAeroTorqueOutputIsNamed) {
  LinearModelSet s = OpenLoopModel(1.0, 3.2e8, 2);
  s.output_names[0] = "rotor_torque_shaft";
  EXPECT_TRUE(testing::ThrowsWith([&] { (void)EstimateTorqueFeedback(s, {}); },
                                  "manufactured: no aerodynamic rotor torque output "
                                  "'rotor_torque_Nm' (OpenFAST 'AD RtAeroMxh', N-m)"));
}

TEST(TorqueFeedback, RomIsOpenLoop) {
  // fowtccd's ROM books the torque as an input (J s' = N (Q - N tau)): the
  // estimate finds no feedback at any wind, an independent check of the
  // formula k = A[s, s] / b_s + C_Q[s] / N on exact Jacobians.
  const LinearModelSet& rom = testing::NominalRomLpv().training();
  TorqueFeedbackOptions o;
  o.gearbox_ratio = testing::DefaultConfig().drivetrain.gearbox_ratio;
  const TorqueFeedbackReport r = EstimateTorqueFeedback(rom, o);
  ASSERT_EQ(r.points.size(), rom.points.size());
  const int is = rom.StateIndex(kSpeedStateName), it = rom.InputIndex(kTorqueInputName);
  for (size_t i = 0; i < r.points.size(); ++i) {
    const LinearPoint& p = rom.points[i];
    const double law = 2 * p.uop(it) / p.xop(is);  // the size of a real one
    EXPECT_LT(std::abs(r.points[i].gain_Nm_s_per_rad), 1e-9 * law) << p.wind_mps;
    EXPECT_LT(r.points[i].drivetrain_mismatch, 1e-9) << p.wind_mps;
  }
}

// k / (2 tau_o / omega_o) at every point, the simple variable-speed law's
// gain (ServoDyn VSContrl 1 below rated: tau = K omega^2).
std::vector<double> RelativeToSimpleLaw(const LinearModelSet& s, const TorqueFeedbackReport& r) {
  const int is = s.StateIndex(kSpeedStateName), it = s.InputIndex(kTorqueInputName);
  std::vector<double> out;
  for (size_t i = 0; i < s.points.size(); ++i) {
    const LinearPoint& p = s.points[i];
    out.push_back(r.points[i].gain_Nm_s_per_rad / (2 * p.uop(it) / p.xop(is)));
  }
  return out;
}

TEST(TorqueFeedback, Ss2pyHoldsServoDynsSimpleLawBelowRated) {
  FOWTCCD_REQUIRE_SHARED(path, "weis-lpv/SS2py.mat");
  const LinearModelSet s = ReadWeisMat(path);
  ASSERT_GE(s.OutputIndex(kAeroTorqueOutputName), 0);
  const TorqueFeedbackReport r = EstimateTorqueFeedback(s, {});
  const std::vector<double> rel = RelativeToSimpleLaw(s, r);
  int below = 0, above = 0;
  for (size_t i = 0; i < s.points.size(); ++i) {
    const double w = s.points[i].wind_mps;
    EXPECT_LT(r.points[i].drivetrain_mismatch, 2e-3) << w;
    if (w < 11.0) {
      EXPECT_NEAR(rel[i], 1.0, 1e-3) << w << " m/s";
      ++below;
    } else if (w >= 11.5) {  // rated: constant torque, no feedback
      EXPECT_LT(std::abs(rel[i]), 1e-3) << w << " m/s";
      ++above;
    }
  }
  EXPECT_EQ(below, 29);
  EXPECT_EQ(above, 22);
}

TEST(TorqueFeedback, RoscoLinSetHoldsTheTorqueLaw) {
  FOWTCCD_REQUIRE_SHARED(dir, "openfast-lin/iea15-umainesemi");
  const LinearModelSet s = ReadLinFolder(dir, LinSelection::PaperDefault());
  ASSERT_GE(s.OutputIndex(kAeroTorqueOutputName), 0);
  const TorqueFeedbackReport r = EstimateTorqueFeedback(s, {});
  const std::vector<double> rel = RelativeToSimpleLaw(s, r);
  const int is = s.StateIndex(kSpeedStateName), it = s.InputIndex(kTorqueInputName);
  const int iq = s.OutputIndex(kAeroTorqueOutputName);
  ASSERT_EQ(s.points.size(), 20u);  // 5..24 m/s
  for (size_t i = 0; i < s.points.size(); ++i) {
    const LinearPoint& p = s.points[i];
    const double w = p.wind_mps, k = r.points[i].gain_Nm_s_per_rad;
    EXPECT_LT(r.points[i].drivetrain_mismatch, 2e-3) << w;
    // The files print four significant digits: k = A_ss / b_s + C_Q,s is a
    // difference of two such numbers, good to 1e-3 of their size.
    const double digits =
        1e-3 * (std::abs(p.A(is, is) / p.B(is, it)) + std::abs(p.C(iq, is)));
    if (w <= 6.0) {
      EXPECT_NEAR(rel[i], 1.0, 1e-3) << w << " m/s";  // 2 tau / omega
    } else if (w <= 10.0) {
      EXPECT_GT(k, 330e6) << w << " m/s";  // ROSCO's steeper law near rated
      EXPECT_LT(k, 435e6) << w << " m/s";
    } else {
      EXPECT_LT(std::abs(k), digits) << w << " m/s";  // rated: none
    }
  }
}

// Average power of Problem (OC) on wind case `index`, nominal plant,
// 6 deg, no output bounds: what `fowtccd solve --source=mat:... --case=N
// --theta-max-deg=6 --output-constraints=` reports.
struct CaseSolve {
  double avg_power_W;
  double ceiling_W;  // eta 1/2 rho A Cp_max <w^3> + kinetic-energy allowance
};

CaseSolve SolveCase(const LinearModelSet& set, int index) {
  const StudyConfig& config = testing::DefaultConfig();
  const WindSeries wind = GenerateRotorEffectiveWind(WindCaseOptions(config, index));
  const double horizon = std::min(config.wind_cases.horizon_s, wind.Duration());
  const WindOnMesh mesh = ResampleWind(wind, config.solver.nodes, horizon, wind.t_s.front());
  OcpOptions o = OcpOptionsFromConfig(config, 6.0, std::nullopt);
  o.output_bounds.clear();
  const OcpResult r = SolveWithCeres(OcpProblem(LpvModel::Build(set), mesh, o));
  EXPECT_EQ(r.summary.status, OcpStatus::kOptimal) << r.summary.BriefReport();

  // The ceiling: the most the rotor can take from the wind at Cp_max, plus
  // the rotor's kinetic energy at the speed bound spent over the horizon.
  const auto rotor = LoadRotorPerformance(config);
  const double cp_max = rotor->cp_table().maxCoeff();
  double w3 = 0;  // trapezoid mean of w^3 on the mesh
  for (int k = 0; k + 1 < mesh.w_mps.size(); ++k) {
    w3 += 0.5 * (std::pow(mesh.w_mps(k), 3) + std::pow(mesh.w_mps(k + 1), 3)) *
          (mesh.t_s(k + 1) - mesh.t_s(k));
  }
  w3 /= mesh.t_s(mesh.t_s.size() - 1) - mesh.t_s(0);
  const double radius = config.rotor.tip_radius_m, n = config.drivetrain.gearbox_ratio;
  const double inertia =
      config.rotor.rotor_inertia_kgm2 + n * n * config.drivetrain.generator_inertia_kgm2;
  const double omega_rotor = o.omega_max_radps / n;
  const double eta = config.drivetrain.generator_efficiency;
  const double ceiling = eta * (0.5 * config.environment.air_density_kgpm3 * M_PI * radius *
                                    radius * cp_max * w3 +
                                0.5 * inertia * omega_rotor * omega_rotor / horizon);
  return {r.summary.avg_power_W, ceiling};
}

TEST(TorqueFeedback, OpenedSs2pyOptimumStaysBelowTheRotorCeiling) {
  FOWTCCD_REQUIRE_SHARED(path, "weis-lpv/SS2py.mat");
  const StudyConfig& config = testing::DefaultConfig();
  const LpvSource src = ParseLpvSource("mat:" + path);
  SourceOptions so;
  TorqueFeedbackReport removed;
  const CaseSolve open = SolveCase(LoadModelSet(src, config, so, &removed), 3);
  EXPECT_EQ(removed.points.size(), 56u);
  // 8 m/s: 6.387 MW (docs/validation.md), below the ceiling.
  EXPECT_NEAR(open.avg_power_W, 6.387e6, 0.02 * 6.387e6);
  EXPECT_LT(open.avg_power_W, open.ceiling_W);
  // As shipped the hidden law lets the optimizer book more power than the
  // wind holds: the defect the removal corrects.
  so.torque_feedback = TorqueFeedbackMode::kKeep;
  const CaseSolve kept = SolveCase(LoadModelSet(src, config, so, &removed), 3);
  EXPECT_TRUE(removed.points.empty());
  EXPECT_NEAR(kept.avg_power_W, 8.027e6, 0.005 * 8.027e6);
  EXPECT_GT(kept.avg_power_W, kept.ceiling_W);
}

TEST(TorqueFeedback, OpenedLinSetOptimaAgreeWithSs2py) {
  // The ROSCO linearizations, opened, at 6 and 8 m/s: within 5 % of SS2py's
  // opened optima (2.770, 6.387 MW; docs/validation.md) and below the
  // rotor's ceiling; as shipped, far above it.
  FOWTCCD_REQUIRE_SHARED(dir, "openfast-lin/iea15-umainesemi");
  const StudyConfig& config = testing::DefaultConfig();
  const LpvSource src = ParseLpvSource("lin:" + dir);
  SourceOptions keep;
  keep.torque_feedback = TorqueFeedbackMode::kKeep;
  const LinearModelSet opened = LoadModelSet(src, config, {});
  const LinearModelSet shipped = LoadModelSet(src, config, keep);
  const std::pair<int, double> cases[] = {{2, 2.770e6}, {3, 6.387e6}};
  for (const auto& [index, ss2py_W] : cases) {
    const CaseSolve open = SolveCase(opened, index);
    EXPECT_NEAR(open.avg_power_W, ss2py_W, 0.05 * ss2py_W) << "case " << index;
    EXPECT_LT(open.avg_power_W, open.ceiling_W) << "case " << index;
    EXPECT_GT(SolveCase(shipped, index).avg_power_W, open.ceiling_W) << "case " << index;
  }
}

}  // namespace
}  // namespace fowtccd
