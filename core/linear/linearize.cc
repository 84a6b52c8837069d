#include "core/linear/linearize.h"

#include <ceres/jet.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/model/jet_scalar.h"

namespace fowtccd {

LinearModel Linearize(const FowtModel& model, const OperatingPoint& op) {
  constexpr int kN = kNumStates + kNumModelInputs;
  using Jet = ceres::Jet<double, kN>;
  Jet x[kNumStates], u[kNumControls];
  for (int i = 0; i < kNumStates; ++i) x[i] = Jet(op.x[i], i);
  const Jet wind(op.wind_mps, kNumStates);
  for (int i = 0; i < kNumControls; ++i) {
    u[i] = Jet(op.u[i], kNumStates + 1 + i);
  }
  Jet xdot[kNumStates], y[kNumOutputs];
  model.Evaluate(x, u, wind, xdot, y);

  LinearModel lm;
  lm.wind_mps = op.wind_mps;
  lm.column_spacing_m = model.column_spacing_m();
  lm.column_diameter_m = model.column_diameter_m();
  lm.region = op.region;
  lm.trim_residual = op.residual;
  lm.rotor_table_extrapolated = op.rotor_table_extrapolated;
  lm.A.resize(kNumStates, kNumStates);
  lm.B.resize(kNumStates, kNumModelInputs);
  lm.C.resize(kNumOutputs, kNumStates);
  lm.D.resize(kNumOutputs, kNumModelInputs);
  for (int i = 0; i < kNumStates; ++i) {
    lm.A.row(i) = xdot[i].v.head<kNumStates>().transpose();
    lm.B.row(i) = xdot[i].v.tail<kNumModelInputs>().transpose();
  }
  for (int i = 0; i < kNumOutputs; ++i) {
    lm.C.row(i) = y[i].v.head<kNumStates>().transpose();
    lm.D.row(i) = y[i].v.tail<kNumModelInputs>().transpose();
  }
  lm.xop = Eigen::Map<const Eigen::VectorXd>(op.x.data(), kNumStates);
  lm.uop.resize(kNumModelInputs);
  lm.uop << op.wind_mps, op.u[0], op.u[1];
  lm.yop = Eigen::Map<const Eigen::VectorXd>(op.y.data(), kNumOutputs);
  return lm;
}

ModalSummary AnalyzeModes(const Eigen::MatrixXd& A) {
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(A, false)
                                  .eigenvalues();
  std::vector<std::complex<double>> osc;
  double max_re = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < ev.size(); ++i) {
    max_re = std::max(max_re, ev(i).real());
    if (ev(i).imag() > 0) osc.push_back(ev(i));
  }
  std::sort(osc.begin(), osc.end(), [](auto a, auto b) {
    return std::abs(a) < std::abs(b);
  });
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ModalSummary s{nan, nan, nan, nan, nan, nan, max_re};
  auto fill = [](std::complex<double> l, double* f, double* fn, double* z) {
    *f = l.imag() / (2 * M_PI);
    *fn = std::abs(l) / (2 * M_PI);
    *z = -l.real() / std::abs(l);
  };
  if (osc.size() >= 1) {
    fill(osc.front(), &s.platform_pitch_freq_hz,
         &s.platform_pitch_natural_freq_hz, &s.platform_pitch_damping_ratio);
  }
  if (osc.size() >= 2) {
    fill(osc.back(), &s.tower_fa_freq_hz, &s.tower_fa_natural_freq_hz,
         &s.tower_fa_damping_ratio);
  }
  return s;
}

}  // namespace fowtccd
