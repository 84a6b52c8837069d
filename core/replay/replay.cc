#include "core/replay/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "core/model/trim.h"
#include "core/util/clock.h"
#include "core/util/error.h"

namespace fowtccd {

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Time above a bound counts only beyond these (a replay riding its bound,
// as the optima do above rated, is not counted): 0.1 % of omega_max and
// 0.05 deg of platform pitch.
constexpr double kSpeedCountTolerance = 1e-3;
constexpr double kPitchCountTolerance_rad = 0.05 * M_PI / 180.0;

using State = std::array<double, kNumStates>;

bool AllFinite(const State& x) {
  for (double v : x) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}
}  // namespace

bool ReplayOptions::IsValid(std::string* error) const {
  auto bad = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  // Every test is written so that NaN fails it.
  if (!(max_step_s > 0 && std::isfinite(max_step_s))) return bad("max_step_s must be positive");
  if (!(power_tolerance > 0 && power_tolerance < 1)) {
    return bad("power_tolerance must be in (0, 1)");
  }
  if (!(speed_margin >= 0 && speed_margin < 1)) return bad("speed_margin must be in [0, 1)");
  if (!(pitch_margin_deg >= 0 && pitch_margin_deg < 90)) {
    return bad("pitch_margin_deg must be in [0, 90)");
  }
  if (!(stall_fraction > 0 && stall_fraction <= 1)) return bad("stall_fraction must be in (0, 1]");
  if (!(divergence_pitch_deg > 0 && divergence_pitch_deg <= 90)) {
    return bad("divergence_pitch_deg must be in (0, 90]");
  }
  if (!(overspeed_factor > 1 && std::isfinite(overspeed_factor))) {
    return bad("overspeed_factor must be > 1");
  }
  return true;
}

const char* ReplayVerdictName(ReplayVerdict v) {
  switch (v) {
    case ReplayVerdict::kConsistent:
      return "consistent";
    case ReplayVerdict::kDrifted:
      return "drifted";
    case ReplayVerdict::kStalled:
      return "stalled";
    case ReplayVerdict::kDiverged:
      return "diverged";
  }
  return "?";
}

ReplayTrajectory IntegrateReplay(const FowtModel& model, const ReplayInput& in, double max_step_s,
                                 double omega_max_radps, double theta_max_rad,
                                 double bounds_start_s) {
  const int n = static_cast<int>(in.wind_mps.size());
  if (n < 2) throw InputError("replay: the mesh needs at least 2 nodes, got " + std::to_string(n));
  if (in.torque_Nm.size() != n || in.pitch_rad.size() != n) {
    throw InputError("replay: wind, torque and pitch need one value per node (" +
                     std::to_string(n) + "), got " + std::to_string(in.torque_Nm.size()) +
                     " torques and " + std::to_string(in.pitch_rad.size()) + " pitches");
  }
  if (!(in.h_s > 0 && std::isfinite(in.h_s))) {
    throw InputError("replay: the mesh step must be positive, got " + Num(in.h_s));
  }
  if (!(max_step_s > 0 && std::isfinite(max_step_s))) {
    throw InputError("replay: max_step_s must be positive, got " + Num(max_step_s));
  }
  const int sub = std::max(1, static_cast<int>(std::ceil(in.h_s / max_step_s - 1e-12)));
  const double dt = in.h_s / sub;

  ReplayTrajectory tr;
  tr.x = Eigen::MatrixXd::Constant(kNumStates, n, kNaN);
  tr.y = Eigen::MatrixXd::Constant(kNumOutputs, n, kNaN);

  // Controls and wind at time t = (k + s) h, s in [0, 1]: linear on the mesh.
  auto eval = [&](int k, double s, const State& x, State* xdot, double* y) {
    const int k1 = std::min(k + 1, n - 1);
    const double u[kNumControls] = {in.torque_Nm(k) + s * (in.torque_Nm(k1) - in.torque_Nm(k)),
                                    in.pitch_rad(k) + s * (in.pitch_rad(k1) - in.pitch_rad(k))};
    const double w = in.wind_mps(k) + s * (in.wind_mps(k1) - in.wind_mps(k));
    model.Evaluate(x.data(), u, w, xdot->data(), y);
  };
  auto record = [&](int k, const State& x) {
    State xdot;
    double y[kNumOutputs];
    eval(k, 0.0, x, &xdot, y);
    for (int i = 0; i < kNumStates; ++i) tr.x(i, k) = x[i];
    for (int i = 0; i < kNumOutputs; ++i) tr.y(i, k) = y[i];
  };
  const double window_start = bounds_start_s - 1e-9 * in.h_s;
  auto extremes = [&](const State& x, double t, double step) {
    tr.max_abs_pitch_rad = std::max(tr.max_abs_pitch_rad, std::abs(x[kPitch]));
    tr.min_gen_speed_radps = std::min(tr.min_gen_speed_radps, x[kGenSpeed]);
    if (t < window_start) return;
    tr.max_pitch_rad = std::max(tr.max_pitch_rad, x[kPitch]);
    tr.max_gen_speed_radps = std::max(tr.max_gen_speed_radps, x[kGenSpeed]);
    if (x[kGenSpeed] > omega_max_radps * (1 + kSpeedCountTolerance)) {
      tr.time_above_speed_s += step;
    }
    if (x[kPitch] > theta_max_rad + kPitchCountTolerance_rad) tr.time_above_pitch_s += step;
  };

  State x = in.x0;
  if (!AllFinite(x)) {
    tr.finite = false;
    return tr;
  }
  tr.max_abs_pitch_rad = std::abs(x[kPitch]);
  tr.min_gen_speed_radps = x[kGenSpeed];
  tr.max_pitch_rad = -std::numeric_limits<double>::infinity();
  tr.max_gen_speed_radps = -std::numeric_limits<double>::infinity();
  if (window_start <= 0) {
    tr.max_pitch_rad = x[kPitch];
    tr.max_gen_speed_radps = x[kGenSpeed];
  }
  record(0, x);
  State k1, k2, k3, k4, tmp;
  for (int k = 0; k + 1 < n; ++k) {
    for (int j = 0; j < sub; ++j) {
      const double s0 = static_cast<double>(j) / sub;
      const double sm = (j + 0.5) / sub, s1 = (j + 1.0) / sub;
      eval(k, s0, x, &k1, nullptr);
      for (int i = 0; i < kNumStates; ++i) tmp[i] = x[i] + 0.5 * dt * k1[i];
      eval(k, sm, tmp, &k2, nullptr);
      for (int i = 0; i < kNumStates; ++i) tmp[i] = x[i] + 0.5 * dt * k2[i];
      eval(k, sm, tmp, &k3, nullptr);
      for (int i = 0; i < kNumStates; ++i) tmp[i] = x[i] + dt * k3[i];
      eval(k, s1, tmp, &k4, nullptr);
      for (int i = 0; i < kNumStates; ++i) {
        x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      }
      ++tr.steps;
      if (!AllFinite(x)) {
        tr.finite = false;
        return tr;
      }
      extremes(x, (k + s1) * in.h_s, dt);
    }
    record(k + 1, x);
  }
  return tr;
}

namespace {
// The run's figures and verdict from its trajectory.
void Judge(const OcpProblem& problem, const ReplayOptions& options, ReplayResult* out) {
  const OcpOptions& oo = problem.options();
  ReplayResult& r = *out;
  const ReplayInput& in = r.input;
  const ReplayTrajectory& tr = r.trajectory;
  const int n = problem.nodes();
  double e = 0;
  for (int k = 0; k < n; ++k) {
    e += problem.Weight(k) * oo.gen_efficiency * in.torque_Nm(k) * tr.x(kGenSpeed, k);
  }
  r.avg_power_W = e / problem.horizon();
  r.power_error = (r.avg_power_W - r.optimum_power_W) / std::abs(r.optimum_power_W);
  r.max_platform_pitch_deg = tr.max_pitch_rad * kRadToDeg;
  r.max_gen_speed_radps = tr.max_gen_speed_radps;
  r.min_gen_speed_radps = tr.min_gen_speed_radps;
  r.time_above_speed_s = tr.time_above_speed_s;
  r.time_above_pitch_s = tr.time_above_pitch_s;
  r.max_twr_bs_fxt_N = tr.y.row(kOutTwrBsFxt).maxCoeff();
  r.max_twr_bs_myt_Nm = tr.y.row(kOutTwrBsMyt).maxCoeff();
  // The lowest ratio of replayed to planned speed over the nodes where the
  // plan's speed is positive (it may reach the OCP's lower bound 0).
  double speed_ratio = std::numeric_limits<double>::infinity();
  int stall_node = 0;
  if (tr.finite) {
    for (int k = 0; k < n; ++k) {
      if (!(r.optimum_speed_radps(k) > 0)) continue;
      const double q = tr.x(kGenSpeed, k) / r.optimum_speed_radps(k);
      if (q < speed_ratio) speed_ratio = q, stall_node = k;
    }
  }

  const double theta_max_deg = oo.theta_max_rad * kRadToDeg;
  char b[200];
  // The first node where the rotor has stopped (omega_g <= 0): past it the
  // model runs the rotor backwards (negative tip-speed ratio, outside the
  // rotor table), so what follows is not the turbine's and a divergence
  // after it does not count.
  int stop_node = -1;
  if (tr.finite) {
    for (int k = 0; k < n && stop_node < 0; ++k) {
      if (tr.x(kGenSpeed, k) <= 0) stop_node = k;
    }
  }
  if (!tr.finite) {
    r.verdict = ReplayVerdict::kDiverged;
    r.reason = "a state became non-finite";
  } else if (stop_node >= 0) {
    r.verdict = ReplayVerdict::kStalled;
    std::snprintf(b, sizeof(b), "the rotor stopped (generator speed %.4g rad/s) at t = %.4g s",
                  tr.x(kGenSpeed, stop_node), stop_node * in.h_s);
    r.reason = b;
  } else if (tr.max_abs_pitch_rad * kRadToDeg > options.divergence_pitch_deg) {
    r.verdict = ReplayVerdict::kDiverged;
    std::snprintf(b, sizeof(b), "|platform pitch| %.3g deg > %.3g deg",
                  tr.max_abs_pitch_rad * kRadToDeg, options.divergence_pitch_deg);
    r.reason = b;
  } else if (tr.max_gen_speed_radps > options.overspeed_factor * oo.omega_max_radps) {
    r.verdict = ReplayVerdict::kDiverged;
    std::snprintf(b, sizeof(b), "generator speed %.4g rad/s > %.3g x omega_max",
                  tr.max_gen_speed_radps, options.overspeed_factor);
    r.reason = b;
  } else if (speed_ratio < options.stall_fraction || tr.min_gen_speed_radps <= 0) {
    r.verdict = ReplayVerdict::kStalled;
    std::snprintf(b, sizeof(b),
                  "generator speed %.4g rad/s at t = %.4g s, %.3g of the planned %.4g",
                  tr.x(kGenSpeed, stall_node), stall_node * in.h_s, speed_ratio,
                  r.optimum_speed_radps(stall_node));
    r.reason = b;
  } else if (!(std::abs(r.power_error) <= options.power_tolerance)) {
    r.verdict = ReplayVerdict::kDrifted;
    std::snprintf(b, sizeof(b), "replayed power off by %+.2f %% (tolerance %.3g %%)",
                  100 * r.power_error, 100 * options.power_tolerance);
    r.reason = b;
  } else if (tr.max_gen_speed_radps > (1 + options.speed_margin) * oo.omega_max_radps) {
    r.verdict = ReplayVerdict::kDrifted;
    std::snprintf(b, sizeof(b), "generator speed %.4g rad/s > omega_max + %.3g %%",
                  tr.max_gen_speed_radps, 100 * options.speed_margin);
    r.reason = b;
  } else if (r.max_platform_pitch_deg > theta_max_deg + options.pitch_margin_deg) {
    r.verdict = ReplayVerdict::kDrifted;
    std::snprintf(b, sizeof(b), "platform pitch %.3g deg > theta_max + %.3g deg",
                  r.max_platform_pitch_deg, options.pitch_margin_deg);
    r.reason = b;
  } else {
    r.verdict = ReplayVerdict::kConsistent;
    r.reason = "within the tolerances";
  }
}
}  // namespace

ReplayResult ReplaySolution(const FowtModel& model, const OcpProblem& problem,
                            const std::vector<double>& z, bool plant_is_source,
                            const ReplayOptions& options) {
  const double t_start = SteadySeconds();
  std::string why;
  if (!options.IsValid(&why)) throw InputError("replay options: " + why);
  if (static_cast<int>(z.size()) != problem.num_vars()) {
    throw InputError("replay: the solution has " + std::to_string(z.size()) +
                     " values, the problem " + std::to_string(problem.num_vars()));
  }
  const int n = problem.nodes();
  ReplayResult r;
  r.plant_is_source = plant_is_source;
  ReplayInput& in = r.input;
  in.h_s = problem.h();
  in.wind_mps.resize(n);
  in.torque_Nm.resize(n);
  in.pitch_rad.resize(n);
  r.optimum_speed_radps.resize(n);
  r.optimum_pitch_rad.resize(n);
  Eigen::VectorXd x;
  Eigen::Vector2d v;
  for (int k = 0; k < n; ++k) {
    problem.Unscale(z.data(), k, &x, &v);
    in.wind_mps(k) = problem.wind(k);
    in.torque_Nm(k) = problem.uo(k)(0) + v(0);
    in.pitch_rad(k) = problem.uo(k)(1) + v(1);
    r.optimum_speed_radps(k) = problem.xo(k)(problem.omega_index()) + x(problem.omega_index());
    r.optimum_pitch_rad(k) = problem.xo(k)(problem.theta_index()) + x(problem.theta_index());
  }
  const TrimResult trim = Trim(model, in.wind_mps(0));
  if (!trim.ok) {
    throw InputError("replay: no trim at the initial wind " + Num(in.wind_mps(0)) +
                     " m/s: " + trim.message);
  }
  in.x0 = trim.point.x;
  r.optimum_power_W = problem.AveragePower(z.data());

  const OcpOptions& oo = problem.options();
  r.trajectory = IntegrateReplay(model, in, options.max_step_s, oo.omega_max_radps,
                                 oo.theta_max_rad, oo.bounds_start_s);
  Judge(problem, options, &r);
  r.replay_time_s = SteadySeconds() - t_start;
  return r;
}

std::string ReplayResult::BriefReport() const {
  char b[400];
  std::snprintf(b, sizeof(b),
                "replay %s: %.6g MW replayed vs %.6g MW optimal (%+.2f %%), platform "
                "pitch <= %.3g deg, generator speed %.4g..%.4g rad/s%s; %s",
                ReplayVerdictName(verdict), avg_power_W / 1e6, optimum_power_W / 1e6,
                100 * power_error, max_platform_pitch_deg, min_gen_speed_radps, max_gen_speed_radps,
                plant_is_source ? "" : " (nominal ROM)", reason.c_str());
  return b;
}

std::string ReplayCsv(const ReplayResult& r) {
  std::ostringstream o;
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof(b), "%.10g", v);
    return std::string(b);
  };
  o << "t_s,wind_mps,optimum_gen_speed_radps,optimum_platform_pitch_rad";
  for (const auto& s : StateNames()) o << "," << s;
  o << ",gen_torque_Nm,blade_pitch_rad,power_W," << OutputNames()[kOutTwrBsFxt] << ","
    << OutputNames()[kOutTwrBsMyt] << "\n";
  const ReplayInput& in = r.input;
  const ReplayTrajectory& tr = r.trajectory;
  for (int k = 0; k < in.wind_mps.size(); ++k) {
    o << num(k * in.h_s) << "," << num(in.wind_mps(k)) << "," << num(r.optimum_speed_radps(k))
      << "," << num(r.optimum_pitch_rad(k));
    for (int i = 0; i < kNumStates; ++i) o << "," << num(tr.x(i, k));
    o << "," << num(in.torque_Nm(k)) << "," << num(in.pitch_rad(k)) << ","
      << num(tr.y(kOutGenPower, k)) << "," << num(tr.y(kOutTwrBsFxt, k)) << ","
      << num(tr.y(kOutTwrBsMyt, k)) << "\n";
  }
  return o.str();
}

CpMaxPoint CpMax(const RotorPerformance& rotor) {
  const std::vector<double>& tsr = rotor.tsr();
  const std::vector<double>& pd = rotor.pitch_deg();
  CpMaxPoint best{-std::numeric_limits<double>::infinity(), 0, 0};
  auto scan = [&](double t0, double t1, double p0, double p1, int nt, int np) {
    for (int i = 0; i <= nt; ++i) {
      const double t = t0 + (t1 - t0) * i / nt;
      for (int j = 0; j <= np; ++j) {
        const double p = (p0 + (p1 - p0) * j / np) * M_PI / 180.0;
        const double c = rotor.Cp(t, p);
        if (c > best.cp) best = {c, t, p};
      }
    }
  };
  const int nt = static_cast<int>(tsr.size()) - 1, np = static_cast<int>(pd.size()) - 1;
  scan(tsr.front(), tsr.back(), pd.front(), pd.back(), 4 * nt, 4 * np);
  // Two cells about the best point (the largest cell sizes bound them).
  double dt = 0, dp = 0;
  for (int i = 0; i < nt; ++i) dt = std::max(dt, tsr[i + 1] - tsr[i]);
  for (int j = 0; j < np; ++j) dp = std::max(dp, pd[j + 1] - pd[j]);
  const double bt = best.tsr, bp = best.pitch_rad * 180.0 / M_PI;
  scan(std::max(tsr.front(), bt - dt), std::min(tsr.back(), bt + dt), std::max(pd.front(), bp - dp),
       std::min(pd.back(), bp + dp), 100, 100);
  return best;
}

PowerCeiling ComputePowerCeiling(const FowtParameters& p, double cp_max,
                                 const Eigen::VectorXd& wind_mps, double h_s,
                                 double initial_gen_speed_radps, double min_gen_speed_radps) {
  const int n = static_cast<int>(wind_mps.size());
  if (n < 2 || !(h_s > 0)) {
    throw InputError("power ceiling: the mesh needs at least 2 nodes and a positive step");
  }
  if (!(cp_max > 0 && cp_max < 16.0 / 27.0 + 1e-9)) {
    throw InputError("power ceiling: Cp_max must be in (0, 16/27] (Betz), got " + Num(cp_max));
  }
  if (!(initial_gen_speed_radps >= min_gen_speed_radps && min_gen_speed_radps >= 0)) {
    throw InputError("power ceiling: need 0 <= omega_lo <= omega_0, got " +
                     Num(min_gen_speed_radps) + " and " + Num(initial_gen_speed_radps));
  }
  double w3 = 0;
  for (int k = 0; k < n; ++k) {
    const double wk = wind_mps(k);
    w3 += ((k == 0 || k == n - 1) ? 0.5 : 1.0) * h_s * wk * wk * wk;
  }
  const double tf = h_s * (n - 1);
  w3 /= tf;
  PowerCeiling c;
  c.aero_W = p.gen_efficiency * 0.5 * p.air_density * p.rotor_area * cp_max * w3;
  const double w0 = initial_gen_speed_radps / p.gearbox_ratio;
  const double wl = min_gen_speed_radps / p.gearbox_ratio;
  c.kinetic_W = p.gen_efficiency * 0.5 * p.drivetrain_inertia * (w0 * w0 - wl * wl) / tf;
  return c;
}

PowerCeiling ComputeCaseCeiling(const FowtParameters& p, double cp_max, const OcpProblem& problem) {
  Eigen::VectorXd w(problem.nodes());
  for (int k = 0; k < problem.nodes(); ++k) w(k) = problem.wind(k);
  const double omega0 = problem.xo(0)(problem.omega_index());
  if (!(omega0 >= 0)) {
    throw InputError("power ceiling: the problem's initial generator speed is " + Num(omega0) +
                     " rad/s, expected >= 0");
  }
  return ComputePowerCeiling(p, cp_max, w, problem.h(), omega0);
}

}  // namespace fowtccd
