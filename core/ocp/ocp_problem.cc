#include "core/ocp/ocp_problem.h"

#include <Eigen/Dense>
#include <complex>
#include <cmath>
#include <limits>

#include "core/ocp/internal/node_objective.h"
#include "core/util/error.h"

namespace fowtccd {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

bool OcpOptions::IsValid(std::string* e) const {
  auto bad = [&](const std::string& m) {
    if (e) *e = m;
    return false;
  };
  // Every test is written so that NaN (unset) fails it.
  if (!(omega_max_radps > 0)) return bad("omega_max_radps must be positive");
  if (!std::isfinite(theta_max_rad)) return bad("theta_max_rad must be finite");
  if (!(bounds_start_s >= 0) || !std::isfinite(bounds_start_s)) {
    return bad("bounds_start_s must be >= 0");
  }
  if (!(torque_max_Nm > 0)) return bad("torque_max_Nm must be positive");
  if (!(pitch_max_rad > 0)) return bad("pitch_max_rad must be positive");
  if (!(power_weight > 0)) return bad("power_weight must be positive");
  if (!(torque_penalty >= 0) || !(pitch_penalty >= 0) || !(platform_pitch_penalty >= 0)) {
    return bad("penalties must be >= 0");
  }
  if (!(gen_efficiency > 0 && gen_efficiency <= 1)) {
    return bad("gen_efficiency must be in (0, 1]");
  }
  if (!control_penalty) return bad("control_penalty must be set");
  for (const auto& b : output_bounds) {
    if (!std::isfinite(b.max)) return bad("output bound " + b.name + " must be finite");
  }
  return true;
}

OcpOptions OcpOptionsFromConfig(const StudyConfig& c, std::optional<double> theta_max_deg,
                                std::optional<double> omega_max_radps) {
  OcpOptions o;
  const ConstraintsConfig& k = c.constraints;
  o.omega_max_radps = omega_max_radps.value_or(k.gen_speed_max_radps);
  o.theta_max_rad = theta_max_deg.value_or(k.platform_pitch_max_deg) * M_PI / 180;
  o.torque_max_Nm = k.gen_torque_max_Nm;
  o.pitch_max_rad = k.blade_pitch_max_rad;
  if (k.output_bounds) {
    o.output_bounds = {{"twr_bs_fxt_N", k.tower_base_shear_max_N},
                       {"twr_bs_mxt_Nm", k.tower_base_ss_moment_max_Nm}};
  }
  o.power_weight = c.objective.power_weight;
  o.torque_penalty = c.objective.torque_penalty;
  o.pitch_penalty = c.objective.pitch_penalty;
  o.platform_pitch_penalty = c.objective.platform_pitch_penalty;
  o.control_penalty = c.objective.control_penalty;
  o.gen_efficiency = c.drivetrain.generator_efficiency;
  o.bounds_start_s = k.bounds_start_s;
  return o;
}

OcpProblem::OcpProblem(const LpvModel& lpv, const WindOnMesh& wind,
                       const OcpOptions& options)
    : options_(options) {
  std::string err;
  if (!options.IsValid(&err)) throw InputError("optimal control options: " + err);
  const LinearModelSet& s = lpv.training();
  N_ = static_cast<int>(wind.t_s.size());
  if (N_ < 3) throw InputError("the mesh needs at least 3 nodes");
  n_ = s.num_states();
  h_ = (wind.t_s(N_ - 1) - wind.t_s(0)) / (N_ - 1);
  if (options.bounds_start_s > (N_ - 1) * h_) {
    throw InputError("bounds_start_s (" + Num(options.bounds_start_s) +
                     " s) is beyond the horizon (" + Num((N_ - 1) * h_) +
                     " s): no state or output bound would ever be enforced");
  }
  iw_ = s.StateIndex("gen_speed_radps");
  it_ = s.StateIndex("platform_pitch_rad");
  const int itau = s.InputIndex("gen_torque_Nm"), ibeta = s.InputIndex("blade_pitch_rad");
  if (iw_ < 0 || it_ < 0 || itau < 0 || ibeta < 0) {
    throw InputError(s.source + ": the optimal control problem needs states "
                     "gen_speed_radps, platform_pitch_rad and inputs "
                     "gen_torque_Nm, blade_pitch_rad");
  }
  std::vector<int> out_rows;
  for (const OutputBound& b : options.output_bounds) {
    const int j = s.OutputIndex(b.name);
    if (j < 0) {
      throw InputError(s.source + ": bounded output '" + b.name +
                       "' is not an output of this model");
    }
    out_rows.push_back(j);
    bounds_.push_back(b);
    bound_scale_.push_back(std::max(std::abs(b.max), 1e-9));
  }
  LpvBatch batch;
  lpv.EvaluateBatch(wind.w_mps, &batch);
  wind_ = wind.w_mps;
  A_.resize(N_);
  B_.resize(N_);
  C_.resize(N_);
  D_.resize(N_);
  d_.resize(n_, N_);
  xo_.resize(n_, N_);
  uo_.resize(2, N_);
  yo_.resize(bounds_.size(), N_);
  LinearPoint p;
  for (int k = 0; k < N_; ++k) {
    lpv.Unpack(batch, k, &p);
    A_[k] = p.A;
    B_[k].resize(n_, 2);
    B_[k].col(0) = p.B.col(itau);
    B_[k].col(1) = p.B.col(ibeta);
    C_[k].resize(bounds_.size(), n_);
    D_[k].resize(bounds_.size(), 2);
    for (size_t j = 0; j < bounds_.size(); ++j) {
      C_[k].row(j) = p.C.row(out_rows[j]);
      D_[k](j, 0) = p.D(out_rows[j], itau);
      D_[k](j, 1) = p.D(out_rows[j], ibeta);
      yo_(j, k) = p.yop(out_rows[j]);
    }
    d_.col(k) = batch.dxop_dw.col(k) * wind.dw_dt_mps2(k);
    xo_.col(k) = p.xop;
    uo_(0, k) = p.uop(itau);
    uo_(1, k) = p.uop(ibeta);
  }
  // Scales: physical magnitudes of deviations for the named states; for
  // other states (e.g. reduced hydrodynamic states, often driven by a rate
  // and so without static response) the amplitude of their response to a
  // 1 m/s wind oscillation at 0.2 rad/s (the platform-pitch frequency).
  sx_.resize(n_);
  const LinearPoint mid = lpv.Evaluate(0.5 * (lpv.min_wind() + lpv.max_wind()));
  Eigen::VectorXd gain = Eigen::VectorXd::Zero(n_);
  const int iwind = s.InputIndex("wind_mps");
  if (iwind >= 0) {
    Eigen::MatrixXcd M = -mid.A.cast<std::complex<double>>();
    M.diagonal().array() += std::complex<double>(0.0, 0.2);
    const Eigen::VectorXcd r =
        M.fullPivLu().solve(mid.B.col(iwind).cast<std::complex<double>>());
    if (r.allFinite()) gain = r.cwiseAbs();
  }
  for (int i = 0; i < n_; ++i) {
    const std::string& nm = s.state_names[i];
    double sc;
    if (nm == "platform_pitch_rate_radps") sc = 0.01;
    else if (nm == "platform_pitch_rad") sc = 0.05;
    else if (nm == "tower_vel_mps") sc = 0.1;
    else if (nm == "tower_defl_m") sc = 0.1;
    else if (nm == "gen_speed_radps") sc = 0.05;
    else sc = gain(i) > 1e-12 ? gain(i) : 1.0;
    sx_(i) = sc;
  }
  // Controls: scaled so their quadratic penalty has unit curvature
  // (su = 1/sqrt(a), the same for either penalty form: only the reference
  // differs): 1e8 N m for a_tau = 1e-16 and 0.32 rad for a_beta = 10.
  // Measured: 3x fewer LM iterations than 1 MN m / 0.05 rad.
  su_ << (options.torque_penalty > 0 ? 1 / std::sqrt(options.torque_penalty) : 1e6),
      (options.pitch_penalty > 0 ? 1 / std::sqrt(options.pitch_penalty) : 0.05);
}

void OcpProblem::Unscale(const double* z, int k, Eigen::VectorXd* x,
                         Eigen::Vector2d* v) const {
  const double* zk = z + k * (n_ + 2);
  *x = Eigen::Map<const Eigen::VectorXd>(zk, n_).cwiseProduct(sx_);
  *v = Eigen::Map<const Eigen::Vector2d>(zk + n_).cwiseProduct(su_);
}

void OcpProblem::Defect(const double* z, int k, double* c) const {
  // c = (x1 - x0 - h/2 (f0 + f1)) / sx, f = A x + B v - d, with x = sx z~ and
  // v = su v~; written out to stay free of temporaries (Ipopt evaluates it
  // for every interval at every iterate).
  const double* z0 = z + k * (n_ + 2);
  const double* z1 = z0 + n_ + 2;
  for (int i = 0; i < n_; ++i) {
    double f = -d_(i, k) - d_(i, k + 1);
    for (int j = 0; j < n_; ++j) {
      f += A_[k](i, j) * sx_(j) * z0[j] + A_[k + 1](i, j) * sx_(j) * z1[j];
    }
    for (int j = 0; j < 2; ++j) {
      f += B_[k](i, j) * su_(j) * z0[n_ + j] + B_[k + 1](i, j) * su_(j) * z1[n_ + j];
    }
    c[i] = (sx_(i) * (z1[i] - z0[i]) - 0.5 * h_ * f) / sx_(i);
  }
}

void OcpProblem::DefectBlocks(int k, RowMajorMatrix* M0, RowMajorMatrix* M1,
                              Eigen::VectorXd* c0) const {
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n_, n_);
  const Eigen::MatrixXd sxi = sx_.cwiseInverse().asDiagonal();
  M0->resize(n_, n_ + 2);
  M1->resize(n_, n_ + 2);
  M0->leftCols(n_) = sxi * (-I - 0.5 * h_ * A_[k]) * sx_.asDiagonal();
  M0->rightCols(2) = sxi * (-0.5 * h_ * B_[k]) * su_.asDiagonal();
  M1->leftCols(n_) = sxi * (I - 0.5 * h_ * A_[k + 1]) * sx_.asDiagonal();
  M1->rightCols(2) = sxi * (-0.5 * h_ * B_[k + 1]) * su_.asDiagonal();
  *c0 = sxi * (0.5 * h_ * (d_.col(k) + d_.col(k + 1)));
}

void OcpProblem::ScaledOutputBound(int j, int k, Eigen::RowVectorXd* row, double* g0) const {
  const double bs = bound_scale_[j];
  row->resize(n_ + 2);
  row->head(n_) = C_[k].row(j).cwiseProduct(sx_.transpose()) / bs;
  row->tail(2) = D_[k].row(j).cwiseProduct(su_.transpose()) / bs;
  *g0 = (yo_(j, k) - bounds_[j].max) / bs;
}

double OcpProblem::Objective(const double* z) const {
  double J = 0;
  for (int k = 0; k < N_; ++k) {
    J += internal::NodeObjective(*this, k, Weight(k)).Value(z + k * (n_ + 2));
  }
  return J;
}

double OcpProblem::AveragePower(const double* z) const {
  double e = 0;
  Eigen::VectorXd x;
  Eigen::Vector2d v;
  for (int k = 0; k < N_; ++k) {
    Unscale(z, k, &x, &v);
    e += Weight(k) * options_.gen_efficiency * (uo_(0, k) + v(0)) *
         (xo_(iw_, k) + x(iw_));
  }
  return e / horizon();
}

double OcpProblem::MaxDefect(const double* z) const {
  double m = 0;
  std::vector<double> c(n_);
  for (int k = 0; k + 1 < N_; ++k) {
    Defect(z, k, c.data());
    for (double v : c) m = std::max(m, std::abs(v));
  }
  Eigen::VectorXd x;
  Eigen::Vector2d v;
  Unscale(z, 0, &x, &v);
  m = std::max(m, x.cwiseQuotient(sx_).cwiseAbs().maxCoeff());
  return m;
}

void OcpProblem::VariableBounds(int k, double* lo, double* hi) const {
  for (int i = 0; i < n_ + 2; ++i) lo[i] = -kInf, hi[i] = kInf;
  if (k == 0) {
    for (int i = 0; i < n_; ++i) lo[i] = hi[i] = 0;
  } else if (StateBoundsAt(k)) {
    lo[iw_] = (0 - xo_(iw_, k)) / sx_(iw_);
    hi[iw_] = (options_.omega_max_radps - xo_(iw_, k)) / sx_(iw_);
    hi[it_] = (options_.theta_max_rad - xo_(it_, k)) / sx_(it_);
  }
  lo[n_] = (0 - uo_(0, k)) / su_(0);
  hi[n_] = (options_.torque_max_Nm - uo_(0, k)) / su_(0);
  lo[n_ + 1] = (0 - uo_(1, k)) / su_(1);
  hi[n_ + 1] = (options_.pitch_max_rad - uo_(1, k)) / su_(1);
}

double OcpProblem::MaxViolation(const double* z) const {
  double m = 0;
  std::vector<double> lo(n_ + 2), hi(n_ + 2);
  Eigen::VectorXd x;
  Eigen::Vector2d v;
  for (int k = 0; k < N_; ++k) {
    VariableBounds(k, lo.data(), hi.data());
    const double* zk = z + k * (n_ + 2);
    for (int i = 0; i < n_ + 2; ++i) {
      if (k == 0 && i < n_) continue;  // fixed, counted as a defect
      m = std::max({m, lo[i] - zk[i], zk[i] - hi[i]});
    }
    if (!StateBoundsAt(k)) continue;
    Unscale(z, k, &x, &v);
    for (size_t j = 0; j < bounds_.size(); ++j) {
      m = std::max(m, (Output(j, k, x, v) - bounds_[j].max) / bound_scale_[j]);
    }
  }
  return std::max(0.0, m);
}

std::vector<std::string> OcpProblem::ActiveConstraints(const double* z,
                                                       double tol) const {
  bool w_lo = false, w_hi = false, t_hi = false, q_lo = false, q_hi = false,
       b_lo = false, b_hi = false;
  std::vector<bool> out(bounds_.size(), false);
  std::vector<double> lo(n_ + 2), hi(n_ + 2);
  Eigen::VectorXd x;
  Eigen::Vector2d v;
  for (int k = 0; k < N_; ++k) {
    VariableBounds(k, lo.data(), hi.data());
    const double* zk = z + k * (n_ + 2);
    // Control bounds hold at every node, the state and output bounds from
    // bounds_start_s on.
    q_lo |= zk[n_] - lo[n_] < tol;
    q_hi |= hi[n_] - zk[n_] < tol;
    b_lo |= zk[n_ + 1] - lo[n_ + 1] < tol;
    b_hi |= hi[n_ + 1] - zk[n_ + 1] < tol;
    if (!StateBoundsAt(k)) continue;
    w_lo |= zk[iw_] - lo[iw_] < tol;
    w_hi |= hi[iw_] - zk[iw_] < tol;
    t_hi |= hi[it_] - zk[it_] < tol;
    Unscale(z, k, &x, &v);
    for (size_t j = 0; j < bounds_.size(); ++j) {
      if ((bounds_[j].max - Output(j, k, x, v)) / bound_scale_[j] < tol) out[j] = true;
    }
  }
  std::vector<std::string> a;
  if (w_lo) a.push_back("gen_speed_min");
  if (w_hi) a.push_back("gen_speed_max");
  if (t_hi) a.push_back("platform_pitch_max");
  if (q_lo) a.push_back("gen_torque_min");
  if (q_hi) a.push_back("gen_torque_max");
  if (b_lo) a.push_back("blade_pitch_min");
  if (b_hi) a.push_back("blade_pitch_max");
  for (size_t j = 0; j < bounds_.size(); ++j) {
    if (out[j]) a.push_back(bounds_[j].name + "_max");
  }
  return a;
}

}  // namespace fowtccd
