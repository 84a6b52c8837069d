// Piecewise cubic Hermite interpolating polynomials (PCHIP), many channels
// on one abscissa.
//
// Node slopes follow Fritsch & Carlson (1980) exactly as scipy's
// `PchipInterpolator` computes them: with secants m_k = (y_{k+1} - y_k)/h_k,
//   interior: d_k = 0 if m_{k-1} m_k <= 0, else the weighted harmonic mean
//             (w1 + w2) / (w1/m_{k-1} + w2/m_k), w1 = 2h_k + h_{k-1},
//             w2 = h_k + 2h_{k-1};
//   ends:     the one-sided three-point estimate
//             d_0 = ((2h_0 + h_1) m_0 - h_0 m_1) / (h_0 + h_1), set to 0 if
//             its sign differs from m_0, and to 3 m_0 if m_0, m_1 differ in
//             sign and |d_0| > 3|m_0| (likewise at the other end);
//   two nodes: the straight line.
// The interpolant is C1, shape preserving (monotone data stay monotone, no
// overshoot), and exact at the nodes.
//
// Each channel is one column of Y; a query finds its interval once and
// applies the same four Hermite weights to every channel, so evaluating all
// matrix entries of an LPV model at a wind speed costs one pass.
#ifndef FOWTCCD_CORE_LPV_PCHIP_H_
#define FOWTCCD_CORE_LPV_PCHIP_H_

#include <Eigen/Core>
#include <string>
#include <vector>

namespace fowtccd {

// What happens outside [x_0, x_{n-1}].
enum class Extrapolation {
  kLinear,      // value and slope at the end node (C1); the default
  kPolynomial,  // continue the end cubic (scipy's extrapolate=True)
  kClamp,       // hold the end value, zero derivative
  kError,       // throw InputError
};
// "linear", "pchip", "clamp", "error"; throws InputError otherwise.
Extrapolation ParseExtrapolation(const std::string& name);
const char* ExtrapolationName(Extrapolation e);

class Pchip {
 public:
  Pchip() = default;
  // x: n >= 2 strictly increasing nodes; y: n x K (rows = nodes).
  // Throws InputError for bad nodes or non-finite data.
  Pchip(std::vector<double> x, Eigen::MatrixXd y,
        Extrapolation extrapolation = Extrapolation::kLinear);

  // Values of every channel at xq, as a K-vector, and optionally d/dx of
  // the channels [d_first, d_first + d_count) (d_count < 0: all).
  void Evaluate(double xq, Eigen::Ref<Eigen::VectorXd> value,
                Eigen::VectorXd* derivative = nullptr, int d_first = 0,
                int d_count = -1) const;
  Eigen::VectorXd operator()(double xq) const;

  int num_channels() const { return static_cast<int>(y_.cols()); }
  const std::vector<double>& x() const { return x_; }
  const Eigen::MatrixXd& slopes() const { return d_; }

 private:
  std::vector<double> x_;
  Eigen::MatrixXd y_;  // n x K
  Eigen::MatrixXd d_;  // n x K node slopes
  Extrapolation extrapolation_ = Extrapolation::kLinear;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_LPV_PCHIP_H_
