#include "core/lpv/frequency_response.h"

#include <Eigen/Dense>
#include <cmath>

namespace fowtccd {

std::complex<double> ChannelResponse(const Eigen::MatrixXd& A,
                                     const Eigen::MatrixXd& B, int state,
                                     int input, double omega) {
  Eigen::MatrixXcd M = -A.cast<std::complex<double>>();
  M.diagonal().array() += std::complex<double>(0.0, omega);
  const Eigen::VectorXcd x =
      M.partialPivLu().solve(B.col(input).cast<std::complex<double>>());
  return x(state);
}

HinfResult HinfDistance(const Eigen::MatrixXd& A1, const Eigen::MatrixXd& B1,
                        const Eigen::MatrixXd& A2, const Eigen::MatrixXd& B2,
                        int state, int input, const SweepOptions& o) {
  auto diff = [&](double w) {
    return std::abs(ChannelResponse(A1, B1, state, input, w) -
                    ChannelResponse(A2, B2, state, input, w));
  };
  HinfResult r;
  const double l0 = std::log(o.omega_min_radps), l1 = std::log(o.omega_max_radps);
  int best = 0;
  std::vector<double> ws(o.points);
  for (int k = 0; k < o.points; ++k) {
    ws[k] = std::exp(l0 + (l1 - l0) * k / (o.points - 1));
    const auto g1 = ChannelResponse(A1, B1, state, input, ws[k]);
    const double d = std::abs(g1 - ChannelResponse(A2, B2, state, input, ws[k]));
    r.reference = std::max(r.reference, std::abs(g1));
    if (d > r.norm || k == 0) {
      r.norm = d;
      best = k;
    }
  }
  // Golden-section refinement on log omega inside the neighbouring samples.
  double a = std::log(ws[std::max(0, best - 1)]);
  double b = std::log(ws[std::min(o.points - 1, best + 1)]);
  const double g = (std::sqrt(5.0) - 1) / 2;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = diff(std::exp(c)), fd = diff(std::exp(d));
  for (int it = 0; it < 40; ++it) {
    if (fc > fd) {
      b = d, d = c, fd = fc;
      c = b - g * (b - a);
      fc = diff(std::exp(c));
    } else {
      a = c, c = d, fc = fd;
      d = a + g * (b - a);
      fd = diff(std::exp(d));
    }
  }
  const double wm = std::exp(0.5 * (a + b)), fm = diff(wm);
  r.omega_radps = ws[best];
  if (fm > r.norm) r.norm = fm, r.omega_radps = wm;
  return r;
}

}  // namespace fowtccd
