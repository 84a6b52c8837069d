// Problem (OC): transcription checked exactly, a closed-form optimum, the
// Ceres residual Jacobians against differences, Ceres against Ipopt, and the
// paper's trends.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/io/matlab_lpv.h"
#include "core/lpv/plant_grid.h"
#include "core/ocp/ceres_solver.h"
#include "core/ocp/internal/ceres_costs.h"
#include "core/ocp/internal/hinge_layout.h"
#include "core/ocp/internal/kkt_costs.h"
#include "core/ocp/internal/node_objective.h"
#include "core/ocp/ipopt_solver.h"
#include "core/wind/turbulence.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

const LpvModel& RomLpv() { return testing::NominalRomLpv(); }

// A short horizon of wind case `index` (to keep the tests quick).
WindOnMesh ShortCase(int index, double horizon, int nodes) {
  return ResampleWind(
      GenerateRotorEffectiveWind(WindCaseOptions(testing::DefaultConfig(), index)),
      nodes, horizon);
}

OcpOptions Options(double theta_deg, std::optional<double> omega_max = std::nullopt) {
  OcpOptions o = OcpOptionsFromConfig(testing::DefaultConfig(), theta_deg, omega_max);
  return o;
}

// Central differences of a cost function's residuals against its analytic
// Jacobian blocks (away from kinks: the points are generic).
void ExpectJacobianMatchesDifferences(const ceres::CostFunction& f, std::vector<double*> blocks) {
  const int m = f.num_residuals();
  std::vector<std::vector<double>> J(blocks.size());
  std::vector<double*> Jp;
  for (size_t b = 0; b < blocks.size(); ++b) {
    J[b].resize(m * f.parameter_block_sizes()[b]);
    Jp.push_back(J[b].data());
  }
  std::vector<double> r(m), rp(m), rm(m);
  ASSERT_TRUE(f.Evaluate(blocks.data(), r.data(), Jp.data()));
  for (size_t b = 0; b < blocks.size(); ++b) {
    const int nb = f.parameter_block_sizes()[b];
    for (int c = 0; c < nb; ++c) {
      const double save = blocks[b][c], h = 1e-6;
      blocks[b][c] = save + h;
      f.Evaluate(blocks.data(), rp.data(), nullptr);
      blocks[b][c] = save - h;
      f.Evaluate(blocks.data(), rm.data(), nullptr);
      blocks[b][c] = save;
      for (int i = 0; i < m; ++i) {
        const double fd = (rp[i] - rm[i]) / (2 * h);
        EXPECT_NEAR(J[b][i * nb + c], fd, 1e-6 * std::max(1.0, std::abs(fd)))
            << "block " << b << " col " << c << " residual " << i;
      }
    }
  }
}

// A solve status's text (the store's and the files') names it and only it.
TEST(OcpStatus, TextRoundTrips) {
  for (OcpStatus st : {OcpStatus::kOptimal, OcpStatus::kInfeasible, OcpStatus::kFailed}) {
    EXPECT_EQ(OcpStatusFromName(OcpStatusName(st)), st);
  }
  EXPECT_EQ(std::string(OcpStatusName(OcpStatus::kOptimal)), "optimal");
  EXPECT_FALSE(OcpStatusFromName("Optimal"));
  EXPECT_FALSE(OcpStatusFromName("?"));
  EXPECT_FALSE(OcpStatusFromName(""));
}

TEST(Transcription, DefectsVanishForATrapezoidalTrajectory) {
  const OcpProblem p(RomLpv(), ShortCase(7, 60, 121), Options(6));
  const int n = p.num_states(), nz = n + 2;
  std::vector<double> z(p.num_vars(), 0.0);
  // Controls: arbitrary smooth deviations; states: the exact trapezoidal
  // recursion (I - h/2 A1) x1 = (I + h/2 A0) x0 + h/2 (B0 v0 + B1 v1 - d0 - d1).
  for (int k = 0; k < p.nodes(); ++k) {
    z[k * nz + n] = 0.3 * std::sin(0.1 * k);
    z[k * nz + n + 1] = 0.2 * std::cos(0.07 * k);
  }
  const double h = p.h();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), xn;
  Eigen::Vector2d v0, v1;
  for (int k = 0; k + 1 < p.nodes(); ++k) {
    const Eigen::Vector2d su = p.control_scale();
    v0 << z[k * nz + n] * su(0), z[k * nz + n + 1] * su(1);
    v1 << z[(k + 1) * nz + n] * su(0), z[(k + 1) * nz + n + 1] * su(1);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd rhs = (I + 0.5 * h * p.A(k)) * x +
                                0.5 * h * (p.Bu(k) * v0 + p.Bu(k + 1) * v1 - p.d(k) - p.d(k + 1));
    xn = (I - 0.5 * h * p.A(k + 1)).fullPivLu().solve(rhs);
    for (int i = 0; i < n; ++i) z[(k + 1) * nz + i] = xn(i) / p.state_scale()(i);
    x = xn;
  }
  EXPECT_LE(p.MaxDefect(z.data()), 1e-12);
  // Perturbing the (scaled) platform pitch at node 50 by eps changes the
  // kinematic defect rows (pitch' = pitch rate) of intervals 49 and 50 by
  // exactly +eps and -eps.
  std::vector<double> before(n), after(n);
  p.Defect(z.data(), 49, before.data());
  z[50 * nz + kPitch] += 1e-6;
  p.Defect(z.data(), 49, after.data());
  EXPECT_NEAR(after[kPitch] - before[kPitch], 1e-6, 1e-15);
  p.Defect(z.data(), 50, after.data());
  EXPECT_NEAR(after[kPitch], -1e-6, 1e-12);
}

TEST(Transcription, ActiveConstraintsNameEveryBoundThatIsMet) {
  // Control bounds hold from t = 0, state bounds from bounds_start_s: a
  // torque at its maximum only at node 1 (t = 0.5 s) is an active
  // constraint, a speed at its maximum only there is not (not yet bounded).
  const OcpProblem p(RomLpv(), ShortCase(7, 60, 121), Options(6));
  ASSERT_GT(p.options().bounds_start_s, p.h());
  const int n = p.num_states(), nz = n + 2;
  std::vector<double> z(p.num_vars(), 0.0), lo(nz), hi(nz);
  for (int k = 0; k < p.nodes(); ++k) {
    p.VariableBounds(k, lo.data(), hi.data());
    // Every bounded component strictly inside.
    for (int i = 0; i < nz; ++i) {
      if (std::isfinite(lo[i]) && std::isfinite(hi[i]) && lo[i] < hi[i]) {
        z[k * nz + i] = 0.5 * (lo[i] + hi[i]);
      } else if (std::isfinite(hi[i]) && lo[i] < hi[i]) {
        z[k * nz + i] = hi[i] - 1;
      }
    }
  }
  const auto names = [&] { return p.ActiveConstraints(z.data(), 1e-6); };
  const auto has = [](const std::vector<std::string>& a, const std::string& s) {
    return std::find(a.begin(), a.end(), s) != a.end();
  };
  EXPECT_FALSE(has(names(), "gen_torque_max"));
  // At node 0 (t = 0) too.
  p.VariableBounds(0, lo.data(), hi.data());
  z[n] = hi[n];
  EXPECT_TRUE(has(names(), "gen_torque_max"));
  z[n] = 0.5 * (lo[n] + hi[n]);
  EXPECT_FALSE(has(names(), "gen_torque_max"));
  p.VariableBounds(1, lo.data(), hi.data());
  z[1 * nz + n] = hi[n];
  z[1 * nz + p.omega_index()] =
      1e3;  // far beyond omega_max, but not bounded at t = 0.5 s
  EXPECT_TRUE(has(names(), "gen_torque_max"));
  EXPECT_FALSE(has(names(), "gen_speed_max"));
  const int k = p.nodes() - 1;
  p.VariableBounds(k, lo.data(), hi.data());
  z[k * nz + p.omega_index()] = hi[p.omega_index()];
  EXPECT_TRUE(has(names(), "gen_speed_max"));
}

// constraints.output_bounds false (the authors' code): Problem (OC) has no
// output rows; true (the default): the two tower-base bounds of Table 1.
TEST(Transcription, OutputBoundsSwitchOffLeavesNoOutputRows) {
  StudyConfig c = testing::DefaultConfig();
  c.constraints.output_bounds = false;
  const WindOnMesh w = ShortCase(7, 30, 61);
  const OcpProblem off(RomLpv(), w, OcpOptionsFromConfig(c, 6.0));
  EXPECT_EQ(off.num_outputs_bounded(), 0);
  EXPECT_TRUE(off.output_bounds().empty());
  const OcpProblem on(RomLpv(), w, Options(6));
  ASSERT_EQ(on.num_outputs_bounded(), 2);
  EXPECT_EQ(on.output_bounds()[0].max, c.constraints.tower_base_shear_max_N);
  EXPECT_EQ(on.output_bounds()[1].max, c.constraints.tower_base_ss_moment_max_Nm);
}

// With the dynamics switched off (A = B = 0, d = 0) the problem decouples by
// node: minimize -k eta tau omega_o + a_tau (tau - r_tau)^2 +
// a_beta (beta - r_beta)^2 with 0 <= beta: tau* = r_tau + k eta omega_o /
// (2 a_tau), beta* = max(r_beta, 0); r = u_o(w_k) for the deviation form,
// r = 0 for the absolute form (then beta* = 0 is at its bound).
TEST(Solvers, ClosedFormStaticOptimum) {
  LinearModelSet s = RomLpv().training();
  for (LinearPoint& q : s.points) {
    q.A.setZero();
    q.B.setZero();
  }
  for (LinearPoint& q : s.points) q.xop = s.points[10].xop;  // no dxo/dw
  const LpvModel lpv = LpvModel::Build(s);
  const double omega = s.points[10].xop(kGenSpeed);
  for (ControlPenalty form : {ControlPenalty::kDeviation, ControlPenalty::kAbsolute}) {
    const bool dev = form == ControlPenalty::kDeviation;
    OcpOptions o = Options(10, 2.0);
    o.torque_penalty = 1e-15;
    o.torque_max_Nm = 40e6;  // tau* inside the bounds for both forms
    o.control_penalty = form;
    o.output_bounds.clear();
    const OcpProblem p(lpv, ShortCase(5, 30, 61), o);
    const double dtau = o.power_weight * o.gen_efficiency * omega / (2 * o.torque_penalty);
    for (int b = 0; b < 2; ++b) {
      const OcpResult r = b ? SolveWithIpopt(p) : SolveWithCeres(p);
      const std::string what = r.summary.backend + (dev ? " deviation" : " absolute");
      ASSERT_EQ(r.summary.status, OcpStatus::kOptimal) << what << ": " << r.summary.BriefReport();
      Eigen::VectorXd x;
      Eigen::Vector2d v;
      double energy = 0;
      for (int k = 0; k < p.nodes(); ++k) {
        const double tau_star = (dev ? p.uo(k)(0) : 0) + dtau;
        const double beta_star = dev ? std::max(p.uo(k)(1), 0.0) : 0;
        ASSERT_LT(tau_star, o.torque_max_Nm);
        energy += p.Weight(k) * o.gen_efficiency * tau_star * omega;
        if (k == 0 || k % 7) continue;
        p.Unscale(r.z.data(), k, &x, &v);
        EXPECT_NEAR(p.uo(k)(0) + v(0), tau_star, 1e-4 * tau_star) << what << " node " << k;
        // beta* = 0 is a degenerate bound (zero multiplier, gradient 20 beta
        // vanishing at it): 1e-4 rad is 0.006 deg.
        EXPECT_NEAR(p.uo(k)(1) + v(1), beta_star, 1e-4) << what << " node " << k;
      }
      const double power = energy / p.horizon();
      EXPECT_NEAR(r.summary.avg_power_W, power, 1e-4 * power) << what;
    }
  }
}

TEST(CeresCosts, AnalyticJacobiansMatchCentralDifferences) {
  const OcpProblem p(RomLpv(), ShortCase(5, 60, 121), Options(4));
  const internal::ScaledTranscription t(p);
  internal::AlState al;
  al.hinges_per_node = internal::HingeLayout(p).per_node;
  al.lambda_defect.assign((p.nodes() - 1) * p.num_states(), 0.01);
  al.lambda_hinge.assign(p.nodes() * al.hinges_per_node, 0.05);
  const int n = p.num_states();
  // Node vectors [x~, v~].
  std::vector<double> z0(n + 2), z1(n + 2);
  for (int i = 0; i < n; ++i) z0[i] = 0.1 * (i + 1), z1[i] = -0.05 * i + 0.3;
  z0[n] = 0.4, z0[n + 1] = -0.3;
  z1[n] = -0.2, z1[n + 1] = 0.5;
  for (int k : {0, 3, 60, 119}) {
    ExpectJacobianMatchesDifferences(internal::DefectCost(t, k, &al), {z0.data(), z1.data()});
  }
  for (int k : {0, 10, 80, 120}) {
    ExpectJacobianMatchesDifferences(internal::NodeCost(p, t, k, &al, 0.6), {z0.data()});
  }
  OcpOptions o = Options(4);
  o.control_penalty = ControlPenalty::kAbsolute;
  const OcpProblem q(RomLpv(), ShortCase(5, 60, 121), o);
  const internal::ScaledTranscription tq(q);
  for (int k : {0, 10, 80, 120}) {
    ExpectJacobianMatchesDifferences(internal::NodeCost(q, tq, k, &al, 0.6), {z0.data()});
  }
}

TEST(CeresCosts, ObjectiveResidualsAreTheNodeObjective) {
  // NodeCost's first four residuals write f_k = J_k / h as squares:
  // 1/2 |r|^2 = f_k + w C, and their Jacobian gives f_k's gradient, J' r =
  // df_k/dz (internal/node_objective.h). Hinges off (large negative
  // multipliers), points generic; both forms of the control penalty.
  for (ControlPenalty form : {ControlPenalty::kDeviation, ControlPenalty::kAbsolute}) {
    OcpOptions o = Options(4);
    o.control_penalty = form;
    const OcpProblem p(RomLpv(), ShortCase(5, 60, 121), o);
    const internal::ScaledTranscription t(p);
    internal::AlState al;
    al.hinges_per_node = internal::HingeLayout(p).per_node;
    al.lambda_defect.assign((p.nodes() - 1) * p.num_states(), 0.0);
    al.lambda_hinge.assign(p.nodes() * al.hinges_per_node, -1e9);
    const int nz = p.vars_per_node();
    const double shift = internal::NodeCost::Shift(p);
    std::vector<double> z(nz);
    for (int i = 0; i < nz; ++i) z[i] = 0.3 * std::sin(0.9 * i + 0.4);
    for (int k : {0, 17, 120}) {
      const internal::NodeCost cost(p, t, k, &al, shift);
      const internal::NodeObjective f(p, k, p.Weight(k) / p.h());
      std::vector<double> r(cost.num_residuals()), J(cost.num_residuals() * nz);
      const double* blocks[1] = {z.data()};
      double* jac[1] = {J.data()};
      ASSERT_TRUE(cost.Evaluate(blocks, r.data(), jac));
      double half_sq = 0;
      std::vector<double> jr(nz, 0.0), grad(nz, 0.0);
      for (int i = 0; i < 4; ++i) {
        half_sq += 0.5 * r[i] * r[i];
        for (int c = 0; c < nz; ++c) jr[c] += J[i * nz + c] * r[i];
      }
      for (size_t i = 4; i < r.size(); ++i) EXPECT_EQ(r[i], 0.0) << "hinge " << i - 4;
      EXPECT_NEAR(half_sq - f.w * shift, f.Value(z.data()), 1e-9 * f.w * shift) << k;
      f.AddGradient(z.data(), grad.data());
      for (int c = 0; c < nz; ++c) {
        EXPECT_NEAR(jr[c], grad[c], 1e-9 * std::max(1.0, std::abs(grad[c]))) << k << " " << c;
      }
    }
  }
}

TEST(KktCosts, AnalyticJacobiansMatchCentralDifferences) {
  const OcpProblem p(RomLpv(), ShortCase(5, 60, 121), Options(4));
  const internal::ScaledTranscription d(p);
  const int n = d.n, nz = d.nz, nb = d.nb;
  ASSERT_EQ(nb, 2);
  // Node vectors with some components beyond their bounds (torque above its
  // maximum), multipliers of both signs.
  std::vector<double> z0(nz), z1(nz), lp(n), ln(n), nu(nb);
  for (int i = 0; i < nz; ++i) z0[i] = 0.37 * std::sin(1.3 * i + 0.2), z1[i] = 0.21 * std::cos(0.7 * i);
  z0[n] = 0.5;
  for (int i = 0; i < n; ++i) lp[i] = 0.3 * std::cos(2.1 * i), ln[i] = -0.2 + 0.15 * i;
  nu = {0.4, -0.3};
  for (int k : {0, 3, 60, 120}) {
    std::vector<double*> blocks{z0.data()};
    if (k > 0) blocks.push_back(lp.data());
    if (k + 1 < p.nodes()) blocks.push_back(ln.data());
    blocks.push_back(nu.data());
    ExpectJacobianMatchesDifferences(internal::StationarityCost(d, k, 1.0), blocks);
  }
  for (int k : {0, 59, 119}) {
    ExpectJacobianMatchesDifferences(internal::KktDefectCost(d, k, 1.0), {z0.data(), z1.data()});
  }
  for (int k : {0, 30, 120}) {
    for (bool active : {false, true}) {
      ExpectJacobianMatchesDifferences(internal::ComplementarityCost(d, k, active, 1.0),
                                       {nu.data(), z0.data()});
    }
  }
}

TEST(KktCosts, StationarityIsTheLagrangianGradient) {
  // s = grad f + M' lambda + G' nu at node k, checked against differences of
  // the Lagrangian assembled from the OcpProblem itself.
  const OcpProblem p(RomLpv(), ShortCase(7, 30, 61), Options(6));
  const internal::ScaledTranscription d(p);
  const int n = d.n, nz = d.nz, nb = d.nb, N = d.N, k = 20;
  std::vector<double> z(p.num_vars()), lam((N - 1) * n), nu(N * nb);
  for (size_t i = 0; i < z.size(); ++i) z[i] = 0.1 * std::sin(0.37 * i);
  for (size_t i = 0; i < lam.size(); ++i) lam[i] = 0.2 * std::cos(0.11 * i);
  for (size_t i = 0; i < nu.size(); ++i) nu[i] = 0.05 * (i % 3);
  auto lagrangian = [&](const std::vector<double>& zz) {
    double L = p.Objective(zz.data()) / p.h();  // f = J / h
    std::vector<double> c(n);
    for (int j = 0; j + 1 < N; ++j) {
      p.Defect(zz.data(), j, c.data());
      for (int i = 0; i < n; ++i) L += lam[j * n + i] * c[i];
    }
    for (int j = 0; j < nb; ++j) {
      double g = d.gy[k](j);
      for (int i = 0; i < nz; ++i) g += d.G[k](j, i) * zz[k * nz + i];
      L += nu[k * nb + j] * g;
    }
    return L;
  };
  const internal::StationarityCost sc(d, k, 1.0);
  const double* blocks[4] = {z.data() + k * nz, lam.data() + (k - 1) * n, lam.data() + k * n,
                             nu.data() + k * nb};
  std::vector<double> s(nz);
  sc.Gradient(blocks, s.data());
  for (int i = 0; i < nz; ++i) {
    std::vector<double> zp = z, zm = z;
    const double h = 1e-5;
    zp[k * nz + i] += h;
    zm[k * nz + i] -= h;
    const double fd = (lagrangian(zp) - lagrangian(zm)) / (2 * h);
    EXPECT_NEAR(s[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << i;
  }
}

TEST(Solvers, WarmStartFromTheSolutionReturnsTheSameOptimum) {
  // Re-solving a problem from its own solution and multipliers: that start
  // is a solution, so Newton on the KKT conditions accepts it (the defects
  // exact to rounding) and returns the same optimum, and so again from that
  // result's multipliers.
  const OcpProblem p(RomLpv(), ShortCase(5, 120, 481), Options(6));
  const OcpResult a = SolveWithCeres(p);
  ASSERT_EQ(a.summary.status, OcpStatus::kOptimal) << a.summary.BriefReport();
  const OcpResult b = SolveWithCeres(p, CeresOcpOptions{}, a);
  ASSERT_EQ(b.summary.status, OcpStatus::kOptimal) << b.summary.BriefReport();
  EXPECT_EQ(b.summary.method, OcpMethod::kWarmNewton) << b.summary.BriefReport();
  EXPECT_LE(b.summary.max_defect, 1e-11);
  EXPECT_NEAR(b.summary.objective, a.summary.objective, 1e-7 * std::abs(a.summary.objective));
  const OcpResult c = SolveWithCeres(p, CeresOcpOptions{}, b);
  ASSERT_EQ(c.summary.status, OcpStatus::kOptimal) << c.summary.BriefReport();
  EXPECT_EQ(c.summary.method, OcpMethod::kWarmNewton) << c.summary.BriefReport();
  EXPECT_NEAR(c.summary.objective, a.summary.objective, 1e-7 * std::abs(a.summary.objective));
  // From the augmented Lagrangian's own end point (not an exact KKT point),
  // the same optimum.
  CeresOcpOptions al_only;
  al_only.newton_polish = false;
  const OcpResult q = SolveWithCeres(p, al_only);
  ASSERT_EQ(q.summary.status, OcpStatus::kOptimal) << q.summary.BriefReport();
  EXPECT_EQ(q.summary.method, OcpMethod::kAugmentedLagrangian);
  const OcpResult m = SolveWithCeres(p, CeresOcpOptions{}, q);
  ASSERT_EQ(m.summary.status, OcpStatus::kOptimal) << m.summary.BriefReport();
  EXPECT_NEAR(m.summary.objective, a.summary.objective, 1e-7 * std::abs(a.summary.objective));
}

// A result that Newton on the KKT conditions produced is an exact KKT point:
// defects and violations at rounding level.
void ExpectExactWhenNewton(const OcpSummary& s) {
  if (s.method == OcpMethod::kAugmentedLagrangian) return;
  EXPECT_LE(s.max_defect, 1e-12) << s.BriefReport();
  EXPECT_LE(s.max_violation, 1e-12) << s.BriefReport();
}

TEST(Solvers, NewtonPolishAndAugmentedLagrangianAgreeOnARatedCase) {
  // Rated wind, speed and pitch bounds active on long arcs: the default
  // solve (polished by Newton when the sweep converges: then an exact KKT
  // point) reaches the same optimum as Ipopt and as the augmented Lagrangian
  // alone.
  const OcpProblem p(RomLpv(), ShortCase(7, 120, 481), Options(6));
  const OcpResult a = SolveWithCeres(p), b = SolveWithIpopt(p);
  CeresOcpOptions al_only;
  al_only.newton_polish = false;
  const OcpResult c = SolveWithCeres(p, al_only);
  ASSERT_EQ(a.summary.status, OcpStatus::kOptimal) << a.summary.message;
  ASSERT_EQ(b.summary.status, OcpStatus::kOptimal) << b.summary.message;
  ASSERT_EQ(c.summary.status, OcpStatus::kOptimal) << c.summary.message;
  ExpectExactWhenNewton(a.summary);
  EXPECT_EQ(c.summary.method, OcpMethod::kAugmentedLagrangian);
  EXPECT_LE(c.summary.max_defect, 5e-9);
  EXPECT_LE(c.summary.max_violation, 1e-7);
  EXPECT_NEAR(a.summary.objective, b.summary.objective,
              1e-6 * std::abs(b.summary.objective));
  EXPECT_NEAR(a.summary.objective, c.summary.objective,
              1e-6 * std::abs(c.summary.objective));
}

TEST(Solvers, WarmStartFromAnotherProblemReachesItsOptimum) {
  const OcpProblem p(RomLpv(), ShortCase(2, 120, 481), Options(6));
  const OcpResult a = SolveWithCeres(p);
  ASSERT_EQ(a.summary.status, OcpStatus::kOptimal);
  // A start on another problem (tighter pitch bound, other wind): whether
  // warm Newton converges or the augmented Lagrangian takes over, the
  // result is the new problem's optimum.
  CeresOcpOptions o;
  o.newton_polish = false;
  const OcpProblem q(RomLpv(), ShortCase(3, 120, 481), Options(4));
  const OcpResult cold = SolveWithCeres(q, o);
  const OcpResult warm = SolveWithCeres(q, o, a);
  ASSERT_EQ(cold.summary.status, OcpStatus::kOptimal);
  ASSERT_EQ(warm.summary.status, OcpStatus::kOptimal) << warm.summary.BriefReport();
  EXPECT_EQ(cold.summary.method, OcpMethod::kAugmentedLagrangian);
  ExpectExactWhenNewton(warm.summary);
  EXPECT_NEAR(warm.summary.objective, cold.summary.objective,
              1e-6 * std::abs(cold.summary.objective));
}

TEST(Solvers, LazyOutputMultipliersReachTheOptimumWhenABoundTurnsActive) {
  // Warm start from the solution with a loose shear bound (3.2 MN, above the
  // peak of ~3.0 MN: no output bound active) onto a tight one (2.7 MN): the
  // sweep gets output multipliers only where the start's shear is within
  // 10 % of 2.7 MN (the final check covers every node); whether it
  // converges or falls back, the result is the tight problem's optimum.
  OcpOptions o = Options(6);
  auto with_shear_max = [&](double max) {
    for (OutputBound& b : o.output_bounds) {
      if (b.name == "twr_bs_fxt_N") b.max = max;
    }
    return OcpProblem(RomLpv(), ShortCase(3, 120, 481), o);
  };
  const OcpProblem loose = with_shear_max(3.2e6);
  const OcpProblem tight = with_shear_max(2.7e6);
  const OcpResult a = SolveWithCeres(loose);
  ASSERT_EQ(a.summary.status, OcpStatus::kOptimal);
  const OcpResult cold = SolveWithCeres(tight), warm = SolveWithCeres(tight, CeresOcpOptions{}, a);
  ASSERT_EQ(cold.summary.status, OcpStatus::kOptimal);
  const auto shear_active = [](const OcpResult& r) {
    const auto& c = r.summary.active_constraints;
    return std::find(c.begin(), c.end(), "twr_bs_fxt_N_max") != c.end();
  };
  EXPECT_FALSE(shear_active(a));
  EXPECT_TRUE(shear_active(cold));
  ASSERT_EQ(warm.summary.status, OcpStatus::kOptimal) << warm.summary.BriefReport();
  EXPECT_NEAR(warm.summary.objective, cold.summary.objective,
              1e-6 * std::abs(cold.summary.objective));
  EXPECT_LE(warm.summary.max_violation, 1e-7);
  ExpectExactWhenNewton(warm.summary);
}

// Ceres against Ipopt on one problem: both optimal or both infeasible (two
// failed solves do not agree); when optimal, power within 0.1 %, objective
// within 1e-4, both feasible to the limits.
void ExpectBackendsAgree(const OcpProblem& p, const std::string& what) {
  const OcpResult a = SolveWithCeres(p), b = SolveWithIpopt(p);
  ASSERT_EQ(a.summary.status, b.summary.status)
      << what << ": " << a.summary.BriefReport() << " / " << b.summary.BriefReport();
  if (b.summary.status != OcpStatus::kOptimal) {
    EXPECT_EQ(b.summary.status, OcpStatus::kInfeasible)
        << what << ": " << a.summary.BriefReport() << " / " << b.summary.BriefReport();
    EXPECT_NE(a.summary.infeasibility, InfeasibilityRule::kNone) << what;
    EXPECT_GT(a.summary.max_violation, 1e-6) << what;
    return;
  }
  ExpectExactWhenNewton(a.summary);
  EXPECT_NEAR(a.summary.avg_power_W, b.summary.avg_power_W, 1e-3 * b.summary.avg_power_W)
      << what;
  EXPECT_NEAR(a.summary.objective, b.summary.objective, 1e-4 * std::abs(b.summary.objective))
      << what;
  EXPECT_LE(a.summary.max_defect, 1e-8) << what;
  EXPECT_LE(b.summary.max_defect, 1e-8) << what;
  EXPECT_LE(a.summary.max_violation, 1e-6) << what;
  EXPECT_LE(b.summary.max_violation, 1e-6) << what;
}

TEST(Solvers, CeresMatchesIpoptOnTheRomLpv) {
  // Both forms of the control penalty, on 120 s (481 nodes) of each case.
  for (ControlPenalty form : {ControlPenalty::kDeviation, ControlPenalty::kAbsolute}) {
    const std::string name = form == ControlPenalty::kDeviation ? "deviation" : "absolute";
    for (int c : {2, 5, 7, 10}) {
      for (double theta : {4.0, 6.0}) {
        OcpOptions o = Options(theta);
        o.control_penalty = form;
        const OcpProblem p(RomLpv(), ShortCase(c, 120, 481), o);
        const std::string what =
            name + ", case " + std::to_string(c) + ", " + std::to_string(theta) + " deg";
        if (c != 10) {  // case 10 may be infeasible: then both must say so
          ASSERT_EQ(SolveWithIpopt(p).summary.status, OcpStatus::kOptimal) << what;
        }
        ExpectBackendsAgree(p, what);
      }
    }
  }
}

// Generator torque over the bounded part of the horizon: the fraction of
// nodes within 0.1 % of tau_max and the mean.
void TorqueAtBound(const OcpProblem& p, const OcpResult& r, double* at_max, double* mean) {
  Eigen::VectorXd x;
  Eigen::Vector2d v;
  int n = 0, at = 0;
  double sum = 0;
  for (int k = 0; k < p.nodes(); ++k) {
    if (!p.StateBoundsAt(k)) continue;
    p.Unscale(r.z.data(), k, &x, &v);
    const double tau = p.uo(k)(0) + v(0);
    at += tau > (1 - 1e-3) * p.options().torque_max_Nm;
    sum += tau;
    ++n;
  }
  *at_max = static_cast<double>(at) / n;
  *mean = sum / n;
}

TEST(Solvers, DeviationPenaltyHoldsTorqueAtItsBound) {
  // Case 8 (18 m/s), 120 s. Above rated the schedule's torque is rated
  // torque, so the deviation penalty costs nothing at tau_max and the power
  // term holds torque there; the absolute penalty's marginal cost 2 a_tau tau
  // is, with ten times the paper's torque weight, more than the marginal
  // power k eta omega at tau_max (2e-15 x 19.8e6 = 4e-8 > 7.6e-9), and holds
  // torque well below. At the paper's weight the deviation form does the same.
  for (double a : {1e-16, 1e-15}) {
    for (ControlPenalty form : {ControlPenalty::kDeviation, ControlPenalty::kAbsolute}) {
      const bool dev = form == ControlPenalty::kDeviation;
      if (!dev && a < 1e-15) continue;
      OcpOptions o = Options(6);
      o.control_penalty = form;
      o.torque_penalty = a;
      const OcpProblem p(RomLpv(), ShortCase(8, 120, 481), o);
      for (int b = 0; b < 2; ++b) {
        const OcpResult r = b ? SolveWithIpopt(p) : SolveWithCeres(p);
        const std::string what = r.summary.backend + (dev ? " deviation" : " absolute") +
                                 ", a_tau " + std::to_string(a);
        ASSERT_EQ(r.summary.status, OcpStatus::kOptimal) << what << ": " << r.summary.BriefReport();
        double at_max, mean;
        TorqueAtBound(p, r, &at_max, &mean);
        if (dev) {
          EXPECT_GE(at_max, 0.95) << what;
          EXPECT_GT(mean, 0.999 * o.torque_max_Nm) << what;
        } else {
          EXPECT_LE(at_max, 0.5) << what;
          EXPECT_LT(mean, 0.9 * o.torque_max_Nm) << what;
        }
      }
    }
  }
}

TEST(Solvers, CeresMatchesIpoptWithAnActiveTowerLoadBound) {
  // Case 3 (8 m/s, 120 s) peaks at ~3.0 MN tower-base shear: a 2.7 MN bound is
  // active in the gusts, which exercises the output-bound multipliers of both
  // Ceres formulations (hinges and the KKT complementarity).
  OcpOptions o = Options(6);
  for (OutputBound& b : o.output_bounds) {
    if (b.name == "twr_bs_fxt_N") b.max = 2.7e6;
  }
  const OcpProblem p(RomLpv(), ShortCase(3, 120, 481), o);
  ExpectBackendsAgree(p, "case 3, F_s <= 2.7 MN");
  const OcpResult a = SolveWithCeres(p);
  bool active = false;
  for (const std::string& c : a.summary.active_constraints) {
    active |= c.find("twr_bs_fxt_N") != std::string::npos;
  }
  EXPECT_TRUE(active) << "the shear bound should be active";
  // A warm start from this solution on a slightly tighter bound goes
  // through Newton with active output bounds.
  for (OutputBound& b : o.output_bounds) {
    if (b.name == "twr_bs_fxt_N") b.max = 2.65e6;
  }
  const OcpProblem q(RomLpv(), ShortCase(3, 120, 481), o);
  const OcpResult cold = SolveWithCeres(q), warm = SolveWithCeres(q, CeresOcpOptions{}, a);
  ASSERT_EQ(cold.summary.status, OcpStatus::kOptimal);
  ASSERT_EQ(warm.summary.status, OcpStatus::kOptimal) << warm.summary.BriefReport();
  EXPECT_NEAR(warm.summary.objective, cold.summary.objective,
              1e-6 * std::abs(cold.summary.objective));
  ExpectExactWhenNewton(warm.summary);
}

TEST(Solvers, CeresMatchesIpoptOnSs2py) {
  // The WEIS/DTQP export (8 states) on 120 s of cases 2, 5, 7 and 10, with
  // the side-to-side moment bound off: its operating point is already above
  // 32,000 kN m in the rated region (docs/validation.md).
  FOWTCCD_REQUIRE_SHARED(path, "weis-lpv/SS2py.mat");
  const LpvModel lpv = LpvModel::Build(ReadWeisMat(path));
  for (int c : {2, 5, 7, 10}) {
    for (double theta : {4.0, 6.0}) {
      OcpOptions o = Options(theta);
      std::vector<OutputBound> kept;
      for (const OutputBound& b : o.output_bounds) {
        if (b.name == "twr_bs_fxt_N") kept.push_back(b);
      }
      ASSERT_EQ(kept.size(), 1u);
      o.output_bounds = kept;
      const OcpProblem p(lpv, ShortCase(c, 120, 481), o);
      ExpectBackendsAgree(p, "case " + std::to_string(c) + ", " + std::to_string(theta) + " deg");
    }
  }
}

TEST(Solvers, WarmStartFromANeighbouringPlantReachesTheSameOptimum) {
  StudyConfig c = testing::DefaultConfig();
  c.linearization.wind_speeds_mps = {4, 6, 8, 10, 11, 12, 14, 16, 20, 25};
  const ModelDatabase db = BuildModelDatabase(c, LoadRotorPerformance(c));
  const PlantGridModels grid = PlantGridModels::FromDatabase(db, "rom");
  const WindOnMesh w = ShortCase(5, 120, 481);
  const OcpProblem p0(LpvModel::Build(grid.At(57.0, 15.0, PlantInterpolation::kLinear)), w,
                      Options(4));
  const OcpProblem p1(LpvModel::Build(grid.At(57.5, 15.2, PlantInterpolation::kLinear)), w,
                      Options(4));
  const OcpResult r0 = SolveWithCeres(p0);
  ASSERT_EQ(r0.summary.status, OcpStatus::kOptimal);
  const OcpResult cold = SolveWithCeres(p1);
  const OcpResult warm = SolveWithCeres(p1, CeresOcpOptions{}, r0);
  ASSERT_EQ(cold.summary.status, OcpStatus::kOptimal);
  ASSERT_EQ(warm.summary.status, OcpStatus::kOptimal);
  EXPECT_NEAR(warm.summary.objective, cold.summary.objective,
              1e-6 * std::abs(cold.summary.objective));
  ExpectExactWhenNewton(warm.summary);
  // The augmented-Lagrangian warm start alone reaches the same optimum.
  CeresOcpOptions al_only;
  al_only.warm_newton = false;
  const OcpResult warm_al = SolveWithCeres(p1, al_only, r0);
  ASSERT_EQ(warm_al.summary.status, OcpStatus::kOptimal);
  EXPECT_NEAR(warm_al.summary.objective, cold.summary.objective,
              1e-6 * std::abs(cold.summary.objective));
}

TEST(Solvers, ImpossiblePitchBoundIsInfeasibleForBoth) {
  // Case 7 (16 m/s): even with zero thrust the RNA overhang pitches the
  // platform only to about -1 deg; a -5 deg bound cannot be met.
  OcpOptions o = Options(6);
  o.theta_max_rad = -5 * M_PI / 180;
  const OcpProblem p(RomLpv(), ShortCase(7, 60, 241), o);
  const OcpResult i = SolveWithIpopt(p);
  EXPECT_EQ(i.summary.status, OcpStatus::kInfeasible) << i.summary.BriefReport();
  EXPECT_EQ(i.summary.infeasibility, InfeasibilityRule::kLocalInfeasibility);
  const OcpResult c = SolveWithCeres(p);
  EXPECT_EQ(c.summary.status, OcpStatus::kInfeasible) << c.summary.BriefReport();
  EXPECT_NE(c.summary.infeasibility, InfeasibilityRule::kNone);
  EXPECT_GT(c.summary.max_violation, 1e-3);
  EXPECT_NE(c.summary.BriefReport().find("infeasible: violation persists"), std::string::npos)
      << c.summary.BriefReport();
}

TEST(Solvers, InvalidCeresOptionsAreRejectedByName) {
  CeresOcpOptions o;
  std::string err;
  EXPECT_TRUE(o.IsValid(&err)) << err;
  o.violation_tolerance = 0;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("violation_tolerance"), std::string::npos) << err;
  o = CeresOcpOptions{};
  o.max_outer_iterations = 0;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("max_outer_iterations"), std::string::npos) << err;
  o = CeresOcpOptions{};
  o.optimality_tolerance = std::nan("");
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("optimality_tolerance"), std::string::npos) << err;
  const OcpProblem p(RomLpv(), ShortCase(5, 30, 61), Options(6));
  EXPECT_THROW((void)SolveWithCeres(p, o), std::invalid_argument);
}

// A speed bound loose enough not to act behaves as no bound, however loose:
// the same optimum at 100, 1e5 and 1e6 rad/s (1e6 was declared infeasible
// when the power residual's shift was sized for the bound; issue 20).
TEST(Solvers, LooseSpeedBoundsGiveTheSameOptimum) {
  const WindOnMesh w = ShortCase(5, 60, 241);  // 12 m/s
  double reference = 0;
  for (double omega_max : {100.0, 1e5, 1e6, 1e12}) {
    const OcpProblem p(RomLpv(), w, Options(6, omega_max));
    const OcpResult r = SolveWithCeres(p);
    ASSERT_EQ(r.summary.status, OcpStatus::kOptimal) << omega_max;
    if (omega_max == 100.0) reference = r.summary.objective;
    EXPECT_NEAR(r.summary.objective, reference, 1e-8 * std::abs(reference)) << omega_max;
  }
}

TEST(Trends, TighterPitchBoundLowersPower) {
  // Case 5 (12 m/s), the full 600 s: 14.65, 14.65, 14.64, 14.42, 13.37 MW.
  double prev = 1e300, first = 0;
  for (double theta : {7.0, 6.0, 5.0, 4.0, 3.0}) {
    const OcpProblem p(RomLpv(), ShortCase(5, 600, 1201), Options(theta));
    const OcpResult r = SolveWithIpopt(p);
    ASSERT_EQ(r.summary.status, OcpStatus::kOptimal) << theta;
    EXPECT_LT(r.summary.avg_power_W, prev) << theta;
    if (theta == 7.0) first = r.summary.avg_power_W;
    prev = r.summary.avg_power_W;
  }
  EXPECT_LT(prev, 0.95 * first);  // 3 deg costs more than 5 % of the power
}

TEST(Trends, RatedRegionPitchDoesTheWorkAndSpeedBoundMatters) {
  const WindOnMesh w = ShortCase(8, 120, 481);  // 18 m/s
  const OcpProblem p1(RomLpv(), w, Options(6, 0.7850));
  const OcpProblem p2(RomLpv(), w, Options(6, 0.9424));
  const OcpResult r1 = SolveWithIpopt(p1), r2 = SolveWithIpopt(p2);
  ASSERT_EQ(r1.summary.status, OcpStatus::kOptimal);
  ASSERT_EQ(r2.summary.status, OcpStatus::kOptimal);
  EXPECT_GT(r2.summary.avg_power_W, r1.summary.avg_power_W);
  // Torque nearly constant, blade pitch varying (after the 10 s window).
  auto stats = [](const OcpProblem& p, const OcpResult& r, double* tau_cv,
                  double* beta_sd, double* beta_mean) {
    Eigen::VectorXd x;
    Eigen::Vector2d v;
    std::vector<double> tau, beta;
    for (int k = 0; k < p.nodes(); ++k) {
      if (!p.StateBoundsAt(k)) continue;
      p.Unscale(r.z.data(), k, &x, &v);
      tau.push_back(p.uo(k)(0) + v(0));
      beta.push_back(p.uo(k)(1) + v(1));
    }
    auto mean = [](const std::vector<double>& a) {
      double s = 0;
      for (double q : a) s += q;
      return s / a.size();
    };
    auto sd = [&](const std::vector<double>& a) {
      const double m = mean(a);
      double s = 0;
      for (double q : a) s += (q - m) * (q - m);
      return std::sqrt(s / a.size());
    };
    *tau_cv = sd(tau) / mean(tau);
    *beta_sd = sd(beta);
    *beta_mean = mean(beta);
  };
  double cv1, sd1, m1, cv2, sd2, m2;
  stats(p1, r1, &cv1, &sd1, &m1);
  stats(p2, r2, &cv2, &sd2, &m2);
  EXPECT_LT(cv1, 0.05);          // torque within a few percent of its mean
  EXPECT_GT(sd1, 0.5 * M_PI / 180);  // pitch moves by more than half a degree
  EXPECT_LT(m2, m1);             // relaxing omega_max lowers blade pitch
}

}  // namespace
}  // namespace fowtccd
