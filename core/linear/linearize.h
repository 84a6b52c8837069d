// Linearization of the nonlinear model at a trimmed operating point:
//   A = df/dxi, B = df/d[w, tau_g, beta], C = dg/dxi, D = dg/d[w, tau_g, beta]
// all at (xi_o, u_o, w_o), by forward-mode automatic differentiation
// (ceres::Jet): exact to rounding, no step size.
// The input order [wind, torque, pitch] follows OpenFAST and the WEIS
// exports: column 0 of B and D is the disturbance column.
#ifndef FOWTCCD_CORE_LINEAR_LINEARIZE_H_
#define FOWTCCD_CORE_LINEAR_LINEARIZE_H_

#include <Eigen/Core>
#include <complex>
#include <vector>

#include "core/model/trim.h"

namespace fowtccd {

constexpr int kNumModelInputs = kNumControls + 1;  // wind, torque, pitch

struct LinearModel {
  double wind_mps = 0;
  double column_spacing_m = 0;
  double column_diameter_m = 0;
  Region region = Region::kBelowRated;
  double trim_residual = 0;
  bool rotor_table_extrapolated = false;
  Eigen::MatrixXd A;     // 5 x 5
  Eigen::MatrixXd B;     // 5 x 3
  Eigen::MatrixXd C;     // 10 x 5
  Eigen::MatrixXd D;     // 10 x 3
  Eigen::VectorXd xop;   // 5
  Eigen::VectorXd uop;   // 3: wind, torque, pitch
  Eigen::VectorXd yop;   // 10
};

[[nodiscard]] LinearModel Linearize(const FowtModel& model,
                                    const OperatingPoint& op);

// Platform-pitch and tower fore-aft modes identified from the eigenvalues
// lambda of A (the two complex pairs; the slower is platform pitch).
// Frequencies are damped, Im(lambda) / 2 pi (the rate at which the mode
// oscillates; this is how the OpenFAST-derived figures in FACTS.md are
// quoted); natural frequencies |lambda| / 2 pi are given beside them.
// NaN when a pair is missing (overdamped).
struct ModalSummary {
  double platform_pitch_freq_hz;
  double platform_pitch_natural_freq_hz;
  double platform_pitch_damping_ratio;
  double tower_fa_freq_hz;
  double tower_fa_natural_freq_hz;
  double tower_fa_damping_ratio;
  double max_real_part;  // > 0: the linear model is unstable
};
ModalSummary AnalyzeModes(const Eigen::MatrixXd& A);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_LINEAR_LINEARIZE_H_
