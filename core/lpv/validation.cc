#include "core/lpv/validation.h"

#include <cmath>

#include "core/linear/linearize.h"
#include "core/util/error.h"

namespace fowtccd {

namespace {

struct Channel {
  int state, input;
  std::string name;
};

std::vector<Channel> PaperChannels(const LinearModelSet& s) {
  std::vector<Channel> ch;
  for (const char* st : {"gen_speed_radps", "platform_pitch_rad"}) {
    for (const char* in : {"gen_torque_Nm", "blade_pitch_rad"}) {
      const int i = s.StateIndex(st), j = s.InputIndex(in);
      if (i < 0 || j < 0) {
        throw InputError(s.source + ": LPV validation needs state '" + st +
                         "' and input '" + in + "'");
      }
      ch.push_back({i, j, std::string(st) + "/" + in});
    }
  }
  return ch;
}

double Db(double x) { return x > 0 ? 20 * std::log10(x) : -400.0; }

// Modes of the paper's five-state block (hydrodynamic states excluded).
ModalSummary PaperModes(const Eigen::MatrixXd& A) {
  const int n = std::min<int>(5, A.rows());
  return AnalyzeModes(A.topLeftCorner(n, n));
}

}  // namespace

ValidationReport ValidateLpv(const LinearModelSet& set,
                             const FowtModel* nonlinear,
                             const ValidationOptions& opt) {
  ValidationReport rep;
  rep.source = set.source;
  const LpvModel full = LpvModel::Build(set, opt.lpv);  // P1 inside
  rep.n_models = static_cast<int>(set.points.size());
  rep.sparsity = full.sparsity();
  const std::vector<Channel> channels = PaperChannels(set);

  // P3.
  const double w0 = full.min_wind(), w1 = full.max_wind();
  if (nonlinear) {
    rep.p3_kind = "nonlinear residual max|f| (SI)";
    if (set.num_states() != kNumStates) {
      throw InputError(set.source + ": P3 with the ROM needs its five states");
    }
    for (double w = w0; w <= w1 + 1e-9; w += opt.p3_wind_step_mps) {
      const LinearPoint p = full.Evaluate(w);
      double xdot[kNumStates];
      const double u[kNumControls] = {p.uop(1), p.uop(2)};
      nonlinear->Evaluate(p.xop.data(), u, w, xdot,
                          static_cast<double*>(nullptr));
      for (double v : xdot) {
        if (std::abs(v) > rep.p3_max) rep.p3_max = std::abs(v), rep.p3_worst_wind_mps = w;
      }
    }
  } else {
    rep.p3_kind = "max |interpolated rate-state operating point|";
    const std::vector<int> rates = {set.StateIndex("platform_pitch_rate_radps"),
                                    set.StateIndex("tower_vel_mps")};
    for (double w = w0; w <= w1 + 1e-9; w += opt.p3_wind_step_mps) {
      const LinearPoint p = full.Evaluate(w);
      for (int i : rates) {
        if (i >= 0 && std::abs(p.xop(i)) > rep.p3_max) {
          rep.p3_max = std::abs(p.xop(i)), rep.p3_worst_wind_mps = w;
        }
      }
    }
  }

  // P4/P5: train on every other wind.
  LinearModelSet train = set;
  train.points.clear();
  for (size_t k = 0; k < set.points.size(); k += 2) train.points.push_back(set.points[k]);
  train.source = set.source + " (alternate points)";
  const LpvModel alt = LpvModel::Build(train, opt.lpv);
  // B normalization: largest |B_ij| over all winds.
  Eigen::MatrixXd bscale = Eigen::MatrixXd::Zero(set.num_states(), set.num_inputs());
  for (const auto& p : set.points) bscale = bscale.cwiseMax(p.B.cwiseAbs());
  for (size_t k = 0; k < set.points.size(); ++k) {
    const LinearPoint& truth = set.points[k];
    const bool training = k % 2 == 0;
    const LinearPoint pred = alt.Evaluate(truth.wind_mps);
    for (const Channel& c : channels) {
      const HinfResult h = HinfDistance(truth.A, truth.B, pred.A, pred.B,
                                        c.state, c.input, opt.sweep);
      HinfRow row{truth.wind_mps, c.name,       h.norm, Db(h.norm),
                  h.reference > 0 ? h.norm / h.reference : 0.0,
                  h.omega_radps, training};
      rep.hinf.push_back(row);
      if (!training && row.hinf_err_db > rep.max_hinf_err_db) {
        rep.max_hinf_err_db = row.hinf_err_db;
        rep.worst_wind_mps = row.wind_mps;
        rep.worst_channel = row.channel;
      }
    }
    if (training) continue;
    for (const Channel& c : channels) {
      for (int i = 0; i < kResponsePoints; ++i) {
        const double w = opt.sweep.omega_min_radps *
                         std::pow(opt.sweep.omega_max_radps / opt.sweep.omega_min_radps,
                                  i / double(kResponsePoints - 1));
        rep.responses.push_back(
            {truth.wind_mps, c.name, w,
             std::abs(ChannelResponse(truth.A, truth.B, c.state, c.input, w)),
             std::abs(ChannelResponse(pred.A, pred.B, c.state, c.input, w))});
      }
    }
    auto add = [&](const std::string& q, double t, double p) {
      rep.alternate.push_back({truth.wind_mps, q, t, p});
    };
    for (int i = 0; i < set.num_states(); ++i) {
      add("xop:" + set.state_names[i], truth.xop(i), pred.xop(i));
    }
    for (int i = 1; i < set.num_inputs(); ++i) {
      add("uop:" + set.input_names[i], truth.uop(i), pred.uop(i));
    }
    const ModalSummary mt = PaperModes(truth.A), mp = PaperModes(pred.A);
    add("platform_pitch_freq_hz", mt.platform_pitch_freq_hz, mp.platform_pitch_freq_hz);
    add("tower_fa_freq_hz", mt.tower_fa_freq_hz, mp.tower_fa_freq_hz);
    double bmax = 0;
    for (int i = 0; i < truth.B.rows(); ++i) {
      for (int j = 0; j < truth.B.cols(); ++j) {
        if (bscale(i, j) > 0) {
          bmax = std::max(bmax, std::abs(truth.B(i, j) - pred.B(i, j)) / bscale(i, j));
        }
      }
    }
    add("B_max_normalized_error", 0.0, bmax);
  }
  if (rep.max_hinf_err_db == -1e300) rep.max_hinf_err_db = -400;
  return rep;
}

TimeDomainResult TimeDomainCheck(const FowtModel& model, const LpvModel& lpv,
                                 double dt) {
  const double levels[] = {8, 10, 12, 14, 16, 17};
  const double step_s = 100, ramp_s = 5, horizon = 600;
  auto wind = [&](double t, double* rate) {
    int k = std::min(5, static_cast<int>(t / step_s));
    double w = levels[k];
    *rate = 0;
    const double since = t - k * step_s;
    if (k > 0 && since < ramp_s) {  // cosine ramp from the previous level
      const double a = levels[k - 1], b = levels[k];
      const double s = 0.5 - 0.5 * std::cos(M_PI * since / ramp_s);
      w = a + (b - a) * s;
      *rate = (b - a) * 0.5 * M_PI / ramp_s * std::sin(M_PI * since / ramp_s);
    }
    return w;
  };
  TimeDomainResult r;
  double sum = 0;
  for (double l : levels) sum += l;
  r.w_avg_mps = sum / 6;
  const LinearPoint lti = lpv.Evaluate(r.w_avg_mps);
  // Inputs: the schedule uop at the current wind plus small sinusoids.
  auto inputs = [&](double t, const Eigen::VectorXd& uop, double* u) {
    u[0] = uop(1) * (1 + 0.02 * std::sin(2 * M_PI * t / 50));
    u[1] = uop(2) + 0.5 * M_PI / 180 * std::sin(2 * M_PI * t / 37);
  };
  using Vec = Eigen::Matrix<double, kNumStates, 1>;
  double rate;
  const double wstart = wind(0, &rate);
  Vec x_nl = lpv.Evaluate(wstart).xop;
  Vec d_lpv = Vec::Zero(), d_lti = x_nl - lti.xop;
  auto f_nl = [&](double t, const Vec& x) {
    double rt;
    const double w = wind(t, &rt);
    double u[2];
    inputs(t, lpv.Evaluate(w).uop, u);
    Vec xd;
    model.Evaluate(x.data(), u, w, xd.data(), static_cast<double*>(nullptr));
    return xd;
  };
  auto f_lpv = [&](double t, const Vec& d) {
    double rt;
    const double w = wind(t, &rt);
    Eigen::VectorXd dx;
    const LinearPoint p = lpv.Evaluate(w, &dx);
    double u[2];
    inputs(t, p.uop, u);
    Eigen::Vector3d du(0.0, u[0] - p.uop(1), u[1] - p.uop(2));
    return Vec(p.A * d + p.B * du - dx * rt);
  };
  auto f_lti = [&](double t, const Vec& d) {
    double rt;
    const double w = wind(t, &rt);
    double u[2];
    inputs(t, lpv.Evaluate(w).uop, u);
    Eigen::Vector3d du(w - r.w_avg_mps, u[0] - lti.uop(1), u[1] - lti.uop(2));
    return Vec(lti.A * d + lti.B * du);
  };
  auto rk4 = [&](auto& f, double t, Vec& x) {
    const Vec k1 = f(t, x), k2 = f(t + dt / 2, x + dt / 2 * k1);
    const Vec k3 = f(t + dt / 2, x + dt / 2 * k2), k4 = f(t + dt, x + dt * k3);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  };
  const int steps = static_cast<int>(std::round(horizon / dt));
  const int every = std::max(1, static_cast<int>(std::round(0.5 / dt)));
  double sp_l = 0, sp_t = 0, ss_l = 0, ss_t = 0;
  int count = 0;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    const double w = wind(t, &rate);
    const LinearPoint p = lpv.Evaluate(w);
    const Vec x_lpv = p.xop + d_lpv, x_lti = lti.xop + d_lti;
    const double ep_l = x_lpv(kPitch) - x_nl(kPitch), ep_t = x_lti(kPitch) - x_nl(kPitch);
    const double es_l = x_lpv(kGenSpeed) - x_nl(kGenSpeed);
    const double es_t = x_lti(kGenSpeed) - x_nl(kGenSpeed);
    sp_l += ep_l * ep_l, sp_t += ep_t * ep_t, ss_l += es_l * es_l, ss_t += es_t * es_t;
    ++count;
    r.pitch_max_lpv = std::max(r.pitch_max_lpv, std::abs(ep_l));
    r.pitch_max_lti = std::max(r.pitch_max_lti, std::abs(ep_t));
    r.speed_max_lpv = std::max(r.speed_max_lpv, std::abs(es_l));
    r.speed_max_lti = std::max(r.speed_max_lti, std::abs(es_t));
    if (k % every == 0) {
      r.t.push_back(t);
      r.wind.push_back(w);
      r.pitch_nl.push_back(x_nl(kPitch));
      r.pitch_lpv.push_back(x_lpv(kPitch));
      r.pitch_lti.push_back(x_lti(kPitch));
      r.speed_nl.push_back(x_nl(kGenSpeed));
      r.speed_lpv.push_back(x_lpv(kGenSpeed));
      r.speed_lti.push_back(x_lti(kGenSpeed));
    }
    if (k == steps) break;
    rk4(f_nl, t, x_nl);
    rk4(f_lpv, t, d_lpv);
    rk4(f_lti, t, d_lti);
    if (!x_nl.allFinite() || !d_lpv.allFinite() || !d_lti.allFinite()) {
      throw InputError("time-domain check diverged at t = " + Num(t) + " s");
    }
  }
  r.pitch_rms_lpv = std::sqrt(sp_l / count);
  r.pitch_rms_lti = std::sqrt(sp_t / count);
  r.speed_rms_lpv = std::sqrt(ss_l / count);
  r.speed_rms_lti = std::sqrt(ss_t / count);
  return r;
}

std::vector<PlantCheckRow> PlantDirectionCheck(
    const StudyConfig& config, std::shared_ptr<const RotorPerformance> rotor,
    double wind, PlantInterpolation method, int max_points,
    const SweepOptions& sweep) {
  StudyConfig c = config;
  c.linearization.wind_speeds_mps = {wind - 1, wind, wind + 1};
  const ModelDatabase db = BuildModelDatabase(c, rotor, {});
  const PlantGridModels grid = PlantGridModels::FromDatabase(db, "rom");
  const auto& cs = db.column_spacing_m;
  const auto& cd = db.column_diameter_m;
  std::vector<PlantCheckRow> rows;
  int points = 0;
  for (size_t i = 0; i + 1 < cs.size() && points < max_points; ++i) {
    for (size_t j = 0; j + 1 < cd.size() && points < max_points; ++j) {
      const double x = 0.5 * (cs[i] + cs[i + 1]), y = 0.5 * (cd[j] + cd[j + 1]);
      LinearModelSet at;
      try {
        at = grid.At(x, y, method);
      } catch (const InputError&) {
        continue;  // a corner is infeasible
      }
      const DesignModels truth = BuildDesign(c, rotor, x, y);
      if (truth.status != DesignStatus::kOk) continue;
      ++points;
      const LinearModel& t = truth.models[1];
      const LinearPoint& p = at.points[1];
      for (const Channel& ch : PaperChannels(at)) {
        const HinfResult h = HinfDistance(t.A, t.B, p.A, p.B, ch.state, ch.input, sweep);
        rows.push_back({x, y, ch.name, h.norm, Db(h.norm),
                        h.reference > 0 ? h.norm / h.reference : 0.0});
      }
    }
  }
  return rows;
}

}  // namespace fowtccd
