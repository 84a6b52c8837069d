#include "surrogate/rbf_interpolator.h"

#include <Eigen/Dense>
#include <cmath>

namespace fowtccd {
namespace {
double ThinPlate(double r) { return r > 0 ? r * r * std::log(r) : 0.0; }
}  // namespace

bool RbfInterpolator::Fit(const Eigen::MatrixXd& points,
                          const Eigen::VectorXd& values,
                          const Eigen::VectorXd& axis_scale,
                          std::string* error) {
  const int n = points.rows(), d = points.cols();
  if (values.size() != n || axis_scale.size() != d || n < d + 1 ||
      (axis_scale.array() <= 0).any()) {
    if (error) *error = "RbfInterpolator: need n >= d+1 sites, matching values "
                        "and positive axis scales";
    return false;
  }
  scale_ = axis_scale;
  points_ = points.array().rowwise() / axis_scale.transpose().array();
  const int m = n + d + 1;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      K(i, j) = ThinPlate((points_.row(i) - points_.row(j)).norm());
    }
    K(i, n) = K(n, i) = 1.0;
    for (int k = 0; k < d; ++k) K(i, n + 1 + k) = K(n + 1 + k, i) = points_(i, k);
  }
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
  rhs.head(n) = values;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
  if (lu.rank() < m) {
    if (error) *error = "RbfInterpolator: singular system (duplicate or "
                        "collinear sites)";
    return false;
  }
  const Eigen::VectorXd sol = lu.solve(rhs);
  weights_ = sol.head(n);
  poly_ = sol.tail(d + 1);
  return true;
}

double RbfInterpolator::Evaluate(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd xs = x.array() / scale_.array();
  double s = poly_(0) + poly_.tail(xs.size()).dot(xs);
  for (int i = 0; i < points_.rows(); ++i) {
    s += weights_(i) * ThinPlate((points_.row(i).transpose() - xs).norm());
  }
  return s;
}

}  // namespace fowtccd
