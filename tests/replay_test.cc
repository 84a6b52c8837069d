// The nonlinear replay: RK4's order by step halving, the trim as a fixed
// point, the drivetrain's closed-form response to a torque step, the power
// ceiling by hand, and on the ROM's own optima (consistent) against an
// inflated trajectory (stalled) and a runaway rotor (diverged).
#include "core/replay/replay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/model/trim.h"
#include "core/ocp/ceres_solver.h"
#include "core/wind/turbulence.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

const StudyConfig& Config() { return testing::DefaultConfig(); }

const FowtModel& NominalRom() {
  static const FowtModel m(Config(), LoadRotorPerformance(Config()),
                           Config().platform.nominal_column_spacing_m,
                           Config().platform.nominal_column_diameter_m);
  return m;
}

// Trim controls at `wind` on n nodes of step h, from the trim.
ReplayInput ConstantInput(double wind, int n, double h) {
  const TrimResult t = Trim(NominalRom(), wind);
  EXPECT_TRUE(t.ok) << t.message;
  ReplayInput in;
  in.h_s = h;
  in.wind_mps = Eigen::VectorXd::Constant(n, wind);
  in.torque_Nm = Eigen::VectorXd::Constant(n, t.point.u[kGenTorque]);
  in.pitch_rad = Eigen::VectorXd::Constant(n, t.point.u[kBladePitch]);
  in.x0 = t.point.x;
  return in;
}

TEST(Integrator, FourthOrderByStepHalving) {
  // Gusty wind and torque/pitch histories that excite every mode.
  ReplayInput in = ConstantInput(11.0, 251, 0.24);
  for (int k = 0; k < 251; ++k) {
    const double t = 0.24 * k;
    in.wind_mps(k) += 1.5 * std::sin(0.4 * t) + 0.5 * std::sin(2.1 * t);
    in.torque_Nm(k) *= 1.0 + 0.05 * std::sin(0.3 * t);
    in.pitch_rad(k) += 0.01 * (1 + std::sin(0.5 * t));
  }
  const ReplayTrajectory a = IntegrateReplay(NominalRom(), in, 0.24);
  const ReplayTrajectory b = IntegrateReplay(NominalRom(), in, 0.12);
  const ReplayTrajectory c = IntegrateReplay(NominalRom(), in, 0.06);
  ASSERT_TRUE(a.finite && b.finite && c.finite);
  EXPECT_EQ(c.steps, 4 * a.steps);
  for (int i = 0; i < kNumStates; ++i) {
    const double e1 = (a.x.row(i) - b.x.row(i)).cwiseAbs().maxCoeff();
    const double e2 = (b.x.row(i) - c.x.row(i)).cwiseAbs().maxCoeff();
    const double range = c.x.row(i).maxCoeff() - c.x.row(i).minCoeff();
    // Fourth order: halving the step divides the error by ~16 (>= 10 allows
    // for the asymptotic regime not being exact).
    EXPECT_GT(e1 / e2, 10.0) << StateNames()[i] << ": " << e1 << " then " << e2;
    // Richardson: the error of the 0.12 s step is ~e2 (1 + 1/15); far below
    // the signal.
    EXPECT_LT(e2, 2e-3 * range) << StateNames()[i];
  }
}

TEST(Integrator, TrimIsAFixedPoint) {
  for (double w : {6.0, 10.0, 16.0, 22.0}) {
    const ReplayInput in = ConstantInput(w, 1001, 0.24);  // 240 s
    const ReplayTrajectory tr = IntegrateReplay(NominalRom(), in, 0.06);
    ASSERT_TRUE(tr.finite);
    for (int i = 0; i < kNumStates; ++i) {
      const double drift = (tr.x.row(i).array() - in.x0[i]).abs().maxCoeff();
      // The trim's residual is <= 1e-9 in SI accelerations; over 240 s it moves
      // the states by far less than 1e-6 of their scale.
      EXPECT_LT(drift, 1e-6 * std::max(1.0, std::abs(in.x0[i])))
          << "wind " << w << ", " << StateNames()[i];
    }
  }
}

TEST(Integrator, TorqueStepGivesTheDrivetrainsAcceleration) {
  // tau_g steps by dtau at t = 0 from the trim. Only omega_g' depends on
  // tau_g, so at t = 0+ every other rate is zero and
  //   omega_g(t) - omega_g(0) = a t (1 + lambda t / 2) + O(t^3),
  //   a = -N^2 dtau / J,  lambda = d omega_g' / d omega_g (the aerodynamic
  // torque's slope, here by central differences of the model).
  const FowtModel& m = NominalRom();
  const FowtParameters& p = m.params();
  const double h = 0.01;
  ReplayInput in = ConstantInput(10.0, 21, h);
  const double dtau = 0.1 * in.torque_Nm(0);
  in.torque_Nm.array() += dtau;
  const ReplayTrajectory tr = IntegrateReplay(m, in, h);
  const double a = -p.gearbox_ratio * p.gearbox_ratio * dtau / p.drivetrain_inertia;
  const double u[kNumControls] = {in.torque_Nm(0), in.pitch_rad(0)};
  std::array<double, kNumStates> xp = in.x0, xm = in.x0, fp, fm;
  const double dw = 1e-5;
  xp[kGenSpeed] += dw;
  xm[kGenSpeed] -= dw;
  m.Evaluate(xp.data(), u, in.wind_mps(0), fp.data(), static_cast<double*>(nullptr));
  m.Evaluate(xm.data(), u, in.wind_mps(0), fm.data(), static_cast<double*>(nullptr));
  const double lambda = (fp[kGenSpeed] - fm[kGenSpeed]) / (2 * dw);
  ASSERT_LT(lambda, 0.0) << "the rotor's speed dynamics are stable at 10 m/s";
  for (int k : {5, 10, 20}) {
    const double t = k * h;
    const double got = tr.x(kGenSpeed, k) - in.x0[kGenSpeed];
    const double first = a * t, second = a * t * (1 + 0.5 * lambda * t);
    // The second-order term is what separates them: it must be resolved (the
    // third-order one is ~lambda t / 3 of it, 3 % at t = 0.2 s).
    EXPECT_NEAR(got, second, 0.05 * std::abs(second - first)) << "t = " << t;
    EXPECT_GT(std::abs(got - first), 0.5 * std::abs(second - first)) << "t = " << t;
  }
}

TEST(Integrator, RejectsBadInput) {
  ReplayInput in = ConstantInput(10.0, 11, 0.24);
  in.pitch_rad.resize(10);
  EXPECT_TRUE(
      testing::ThrowsWith([&] { IntegrateReplay(NominalRom(), in, 0.06); }, "one value per node"));
  in = ConstantInput(10.0, 11, 0.24);
  EXPECT_TRUE(testing::ThrowsWith([&] { IntegrateReplay(NominalRom(), in, 0.0); }, "max_step_s"));
  in.x0[kPitch] = std::nan("");
  EXPECT_FALSE(IntegrateReplay(NominalRom(), in, 0.06).finite);
}

TEST(PowerCeiling, MatchesAHandComputation) {
  const FowtParameters& p = NominalRom().params();
  // Two nodes 10 s apart: <w^3> = (8^3 + 12^3) / 2 = 1120.
  Eigen::VectorXd w(2);
  w << 8.0, 12.0;
  const double cp = 0.48, omega0 = 0.75, omega_lo = 0.5;
  const PowerCeiling c = ComputePowerCeiling(p, cp, w, 10.0, omega0, omega_lo);
  const double area = M_PI * p.rotor_radius * p.rotor_radius;
  EXPECT_NEAR(c.aero_W, p.gen_efficiency * 0.5 * p.air_density * area * cp * 1120.0,
              1e-9 * c.aero_W);
  const double n = p.gearbox_ratio;
  const double ke =
      0.5 * p.drivetrain_inertia * (omega0 * omega0 - omega_lo * omega_lo) / (n * n) / 10.0;
  EXPECT_NEAR(c.kinetic_W, p.gen_efficiency * ke, 1e-9 * ke);
  EXPECT_DOUBLE_EQ(c.total_W(), c.aero_W + c.kinetic_W);
  EXPECT_TRUE(testing::ThrowsWith([&] { ComputePowerCeiling(p, 0.7, w, 10, 0.7); }, "Betz"));
}

TEST(PowerCeiling, CpMaxBoundsTheTable) {
  const RotorPerformance& rotor = NominalRom().rotor();
  const CpMaxPoint m = CpMax(rotor);
  EXPECT_GE(m.cp, rotor.cp_table().maxCoeff());
  // No point of the interpolant on a fine random-free lattice exceeds it.
  for (double pd = 0; pd <= 5; pd += 0.05) {
    const double tsr = rotor.OptimalTsr(pd * M_PI / 180);
    EXPECT_LE(rotor.Cp(tsr, pd * M_PI / 180), m.cp + 1e-12);
  }
  EXPECT_LT(m.cp, 16.0 / 27.0);
}

// One short 6 deg case solved on the nominal ROM LPV.
struct Solved {
  OcpProblem problem;
  OcpResult result;
};
Solved SolveShort(int case_index) {
  const WindOnMesh wind =
      ResampleWind(GenerateRotorEffectiveWind(WindCaseOptions(Config(), case_index)), 241, 60.0);
  Solved s{OcpProblem(testing::NominalRomLpv(), wind, OcpOptionsFromConfig(Config(), 6.0)), {}};
  s.result = SolveWithCeres(s.problem);
  return s;
}

TEST(Replay, TheRomsOwnOptimaAreConsistent) {
  for (int c : {2, 4, 6}) {  // below, near and above rated
    const Solved s = SolveShort(c);
    ASSERT_EQ(s.result.summary.status, OcpStatus::kOptimal) << "case " << c;
    const ReplayResult r = ReplaySolution(NominalRom(), s.problem, s.result.z, true);
    EXPECT_EQ(r.verdict, ReplayVerdict::kConsistent) << "case " << c << ": " << r.BriefReport();
    EXPECT_NEAR(r.optimum_power_W, s.result.summary.avg_power_W, 1e-9 * r.optimum_power_W);
    EXPECT_LT(std::abs(r.power_error), 0.02) << "case " << c;
    // The replay starts at the trim the LPV model interpolates.
    EXPECT_NEAR(r.trajectory.x(kGenSpeed, 0), s.problem.xo(0)(s.problem.omega_index()), 1e-3);
    const std::string csv = ReplayCsv(r);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), s.problem.nodes() + 1);
    // The optimum's power respects the rotor's ceiling.
    const PowerCeiling ceil =
        ComputePowerCeiling(NominalRom().params(), CpMax(NominalRom().rotor()).cp, r.input.wind_mps,
                            r.input.h_s, r.input.x0[kGenSpeed]);
    EXPECT_LT(s.result.summary.avg_power_W, ceil.total_W()) << "case " << c;
  }
}

TEST(Replay, AnInflatedTrajectoryIsNotConsistent) {
  // Case 2's optimum (below rated) with the torque at its bound throughout:
  // the linear model books tau_max omega, the rotor cannot sustain it.
  Solved s = SolveShort(2);
  ASSERT_EQ(s.result.summary.status, OcpStatus::kOptimal);
  const OcpProblem& p = s.problem;
  const int nz = p.vars_per_node(), n = p.num_states();
  std::vector<double> z = s.result.z;
  for (int k = 0; k < p.nodes(); ++k) {
    z[k * nz + n] = (p.options().torque_max_Nm - p.uo(k)(0)) / p.control_scale()(0);
  }
  const ReplayResult r = ReplaySolution(NominalRom(), p, z, true);
  EXPECT_EQ(r.verdict, ReplayVerdict::kStalled) << r.BriefReport();
  EXPECT_LT(r.avg_power_W, 0.9 * r.optimum_power_W) << r.BriefReport();
  const PowerCeiling ceil =
      ComputePowerCeiling(NominalRom().params(), CpMax(NominalRom().rotor()).cp, r.input.wind_mps,
                          r.input.h_s, r.input.x0[kGenSpeed]);
  EXPECT_GT(r.optimum_power_W, ceil.total_W()) << "the linear model's power is above the ceiling";
}

TEST(Replay, ARunawayRotorDiverges) {
  // Case 6's optimum (14 m/s) with no generator torque and feathered-in
  // blades (pitch 0): the rotor runs away, beyond 1.5 omega_max.
  Solved s = SolveShort(6);
  ASSERT_EQ(s.result.summary.status, OcpStatus::kOptimal);
  const OcpProblem& p = s.problem;
  const int nz = p.vars_per_node(), n = p.num_states();
  std::vector<double> z = s.result.z;
  for (int k = 0; k < p.nodes(); ++k) {
    z[k * nz + n] = -p.uo(k)(0) / p.control_scale()(0);
    z[k * nz + n + 1] = -p.uo(k)(1) / p.control_scale()(1);
  }
  const ReplayResult r = ReplaySolution(NominalRom(), p, z, true);
  EXPECT_EQ(r.verdict, ReplayVerdict::kDiverged) << r.BriefReport();
  EXPECT_GT(r.max_gen_speed_radps, 1.5 * p.options().omega_max_radps);
}

TEST(Replay, StepHalvingOnAnOptimum) {
  // The default step against half of it on a near-rated optimum: the
  // replayed power and extremes agree far inside the verdict's tolerances.
  const Solved s = SolveShort(4);
  ReplayOptions fine;
  fine.max_step_s = 0.5 * ReplayOptions().max_step_s;
  const ReplayResult a = ReplaySolution(NominalRom(), s.problem, s.result.z, true);
  const ReplayResult b = ReplaySolution(NominalRom(), s.problem, s.result.z, true, fine);
  EXPECT_GT(b.trajectory.steps, a.trajectory.steps);
  EXPECT_NEAR(a.avg_power_W, b.avg_power_W, 1e-5 * b.avg_power_W);
  // 1e-4 rad/s: 1/150 of the drifted verdict's speed margin (2 % omega_max).
  EXPECT_NEAR(a.max_gen_speed_radps, b.max_gen_speed_radps, 1e-4);
  EXPECT_NEAR(a.max_platform_pitch_deg, b.max_platform_pitch_deg, 1e-3);
  // The loads carry the tower mode's acceleration, the least resolved term.
  EXPECT_NEAR(a.max_twr_bs_fxt_N, b.max_twr_bs_fxt_N, 2e-3 * std::abs(b.max_twr_bs_fxt_N));
  EXPECT_NEAR(a.max_twr_bs_myt_Nm, b.max_twr_bs_myt_Nm, 2e-3 * std::abs(b.max_twr_bs_myt_Nm));
  std::printf(
      "step %g s vs %g s: power %.3g relative, speed %.3g rad/s, pitch %.3g "
      "deg, shear %.3g, "
      "moment %.3g relative\n",
      ReplayOptions().max_step_s, fine.max_step_s, std::abs(a.avg_power_W / b.avg_power_W - 1),
      std::abs(a.max_gen_speed_radps - b.max_gen_speed_radps),
      std::abs(a.max_platform_pitch_deg - b.max_platform_pitch_deg),
      std::abs(a.max_twr_bs_fxt_N / b.max_twr_bs_fxt_N - 1),
      std::abs(a.max_twr_bs_myt_Nm / b.max_twr_bs_myt_Nm - 1));
}

TEST(Replay, RejectsInvalidOptions) {
  const Solved s = SolveShort(6);
  ReplayOptions o;
  o.power_tolerance = std::nan("");
  EXPECT_TRUE(testing::ThrowsWith(
      [&] { ReplaySolution(NominalRom(), s.problem, s.result.z, true, o); }, "power_tolerance"));
  std::vector<double> short_z(3, 0.0);
  EXPECT_TRUE(testing::ThrowsWith([&] { ReplaySolution(NominalRom(), s.problem, short_z, true); },
                                  "values"));
}

}  // namespace
}  // namespace fowtccd
