#include "core/lpv/pchip.h"

#include <algorithm>
#include <cmath>

#include "core/util/error.h"

namespace fowtccd {

Extrapolation ParseExtrapolation(const std::string& name) {
  if (name == "linear") return Extrapolation::kLinear;
  if (name == "pchip") return Extrapolation::kPolynomial;
  if (name == "clamp") return Extrapolation::kClamp;
  if (name == "error") return Extrapolation::kError;
  throw InputError("extrapolation: expected one of {linear, pchip, clamp, "
                   "error}, got '" + name + "'");
}

const char* ExtrapolationName(Extrapolation e) {
  switch (e) {
    case Extrapolation::kLinear:
      return "linear";
    case Extrapolation::kPolynomial:
      return "pchip";
    case Extrapolation::kClamp:
      return "clamp";
    case Extrapolation::kError:
      return "error";
  }
  return "?";
}

namespace {

double Sign(double v) { return (v > 0) - (v < 0); }

double EdgeSlope(double h0, double h1, double m0, double m1) {
  double d = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
  if (Sign(d) != Sign(m0)) {
    d = 0;
  } else if (Sign(m0) != Sign(m1) && std::abs(d) > 3 * std::abs(m0)) {
    d = 3 * m0;
  }
  return d;
}

}  // namespace

Pchip::Pchip(std::vector<double> x, Eigen::MatrixXd y,
             Extrapolation extrapolation)
    : x_(std::move(x)), y_(std::move(y)), extrapolation_(extrapolation) {
  const int n = static_cast<int>(x_.size());
  if (n < 2) throw InputError("PCHIP needs at least two nodes");
  if (y_.rows() != n) throw std::logic_error("Pchip: y rows != nodes");
  for (int k = 1; k < n; ++k) {
    if (!(x_[k] > x_[k - 1])) {
      throw InputError("PCHIP nodes must be strictly increasing (node " +
                       std::to_string(k) + ": " + Num(x_[k]) + " after " +
                       Num(x_[k - 1]) + ")");
    }
  }
  if (!y_.allFinite()) throw InputError("PCHIP data has non-finite values");
  const int K = static_cast<int>(y_.cols());
  d_.resize(n, K);
  std::vector<double> h(n - 1);
  for (int k = 0; k + 1 < n; ++k) h[k] = x_[k + 1] - x_[k];
  for (int c = 0; c < K; ++c) {
    std::vector<double> m(n - 1);
    for (int k = 0; k + 1 < n; ++k) m[k] = (y_(k + 1, c) - y_(k, c)) / h[k];
    if (n == 2) {
      d_(0, c) = d_(1, c) = m[0];
      continue;
    }
    for (int k = 1; k + 1 < n; ++k) {
      if (Sign(m[k - 1]) != Sign(m[k]) || m[k - 1] == 0 || m[k] == 0) {
        d_(k, c) = 0;
      } else {
        const double w1 = 2 * h[k] + h[k - 1], w2 = h[k] + 2 * h[k - 1];
        d_(k, c) = (w1 + w2) / (w1 / m[k - 1] + w2 / m[k]);
      }
    }
    d_(0, c) = EdgeSlope(h[0], h[1], m[0], m[1]);
    d_(n - 1, c) = EdgeSlope(h[n - 2], h[n - 3], m[n - 2], m[n - 3]);
  }
}

void Pchip::Evaluate(double xq, Eigen::Ref<Eigen::VectorXd> value,
                     Eigen::VectorXd* derivative, int d_first, int d_count) const {
  const int n = static_cast<int>(x_.size());
  const int dc = d_count < 0 ? static_cast<int>(y_.cols()) - d_first : d_count;
  if (!std::isfinite(xq)) throw InputError("PCHIP query is not finite");
  const bool below = xq < x_.front(), above = xq > x_.back();
  if ((below || above) && extrapolation_ != Extrapolation::kPolynomial) {
    if (extrapolation_ == Extrapolation::kError) {
      throw InputError("wind speed " + Num(xq) + " m/s is outside the LPV "
                       "model's range [" + Num(x_.front()) + ", " +
                       Num(x_.back()) + "] m/s (extrapolation: error)");
    }
    const int k = below ? 0 : n - 1;
    const double dx = xq - x_[k];
    if (extrapolation_ == Extrapolation::kClamp) {
      value = y_.row(k).transpose();
      if (derivative) derivative->setZero(dc);
    } else {  // linear
      value = y_.row(k).transpose() + dx * d_.row(k).transpose();
      if (derivative) *derivative = d_.row(k).segment(d_first, dc).transpose();
    }
    return;
  }
  int i;
  if (xq <= x_.front()) {
    i = 0;
  } else if (xq >= x_.back()) {
    i = n - 2;
  } else {
    i = static_cast<int>(std::upper_bound(x_.begin(), x_.end(), xq) -
                         x_.begin()) - 1;
  }
  const double h = x_[i + 1] - x_[i];
  const double t = (xq - x_[i]) / h, t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = (t3 - 2 * t2 + t) * h;
  const double h01 = -2 * t3 + 3 * t2, h11 = (t3 - t2) * h;
  value = h00 * y_.row(i).transpose() + h10 * d_.row(i).transpose() +
          h01 * y_.row(i + 1).transpose() + h11 * d_.row(i + 1).transpose();
  if (derivative) {
    const double g00 = (6 * t2 - 6 * t) / h, g10 = 3 * t2 - 4 * t + 1;
    const double g01 = (-6 * t2 + 6 * t) / h, g11 = 3 * t2 - 2 * t;
    *derivative = g00 * y_.row(i).segment(d_first, dc).transpose() +
                  g10 * d_.row(i).segment(d_first, dc).transpose() +
                  g01 * y_.row(i + 1).segment(d_first, dc).transpose() +
                  g11 * d_.row(i + 1).segment(d_first, dc).transpose();
  }
}

Eigen::VectorXd Pchip::operator()(double xq) const {
  Eigen::VectorXd v(y_.cols());
  Evaluate(xq, v);
  return v;
}

}  // namespace fowtccd
