#include "surrogate/rbf_interpolator.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fowtccd {
namespace {

double Phi(RbfKernel k, double r) {
  if (k == RbfKernel::kCubic) return r * r * r;
  return r > 0 ? r * r * std::log(r) : 0.0;
}

}  // namespace

RbfInterpolator::RbfInterpolator(RbfOptions options) : opt_(std::move(options)) {}

void RbfInterpolator::Fit(const Eigen::MatrixXd& points,
                          const Eigen::VectorXd& values) {
  fitted_ = false;
  const int n_in = points.rows(), d = points.cols();
  if (n_in < 1 || d < 1 || values.size() != n_in || !points.allFinite() ||
      !values.allFinite()) {
    throw std::invalid_argument(
        "RbfInterpolator::Fit: need n x d finite points (n, d >= 1) and n finite "
        "values");
  }
  if (!(opt_.smoothing >= 0)) {
    throw std::invalid_argument("RbfInterpolator::Fit: smoothing must be >= 0");
  }
  box_ = UnitBox::FromData(opt_.lower, opt_.upper, points);
  DistinctSites distinct =
      MergeDuplicateSites(box_.RowsToUnit(points), values, opt_.duplicate_tolerance);
  const int n = distinct.sites.rows();
  U_ = std::move(distinct.sites);
  const Eigen::VectorXd f = std::move(distinct.values);
  Eigen::MatrixXd P(n, d + 1);
  P.col(0).setOnes();
  P.rightCols(d) = U_;
  if (n < d + 1 || Eigen::FullPivLU<Eigen::MatrixXd>(P).rank() < d + 1) {
    throw std::invalid_argument(
        "RbfInterpolator::Fit: singular system: " + std::to_string(n) +
        " distinct sites, need d + 1 = " + std::to_string(d + 1) +
        " not all on one hyperplane");
  }
  const int m = n + d + 1;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) K(i, j) = Phi(opt_.kernel, (U_.row(i) - U_.row(j)).norm());
  }
  K.topRightCorner(n, d + 1) = P;
  K.bottomLeftCorner(d + 1, n) = P.transpose();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
  rhs.head(n) = f;
  double lambda = opt_.smoothing, rcond = 0;
  Eigen::FullPivLU<Eigen::MatrixXd> lu;
  for (;;) {
    Eigen::MatrixXd A = K;
    A.topLeftCorner(n, n).diagonal().array() += lambda;
    lu.compute(A);
    rcond = lu.rank() == m ? lu.rcond() : 0.0;
    if (rcond >= opt_.min_rcond || lambda >= 1.0) break;
    lambda = std::min(1.0, std::max(lambda * 10, 1e-12));
  }
  const Eigen::VectorXd sol = lu.solve(rhs);
  if (!sol.allFinite()) {
    throw std::invalid_argument("RbfInterpolator::Fit: singular system");
  }
  weights_ = sol.head(n);
  poly_ = sol.tail(d + 1);
  report_ = {};
  report_.points = n_in;
  report_.sites = n;
  report_.merged_duplicates = n_in - n;
  report_.nugget_requested = opt_.smoothing;
  report_.nugget = lambda;
  report_.nugget_raised = lambda > opt_.smoothing;
  report_.rcond = rcond;
  std::ostringstream os;
  os << "rbf (" << (opt_.kernel == RbfKernel::kCubic ? "cubic" : "thin-plate")
     << "): " << n << " sites (" << n_in - n << " duplicates merged), smoothing "
     << lambda << (report_.nugget_raised ? " (raised for conditioning)" : "")
     << ", rcond " << rcond;
  report_.summary = os.str();
  fitted_ = true;
}

double RbfInterpolator::Evaluate(const Eigen::VectorXd& x) const {
  if (!fitted_) {
    throw std::logic_error("RbfInterpolator::Evaluate called before a successful Fit");
  }
  if (x.size() != U_.cols()) {
    throw std::invalid_argument("RbfInterpolator::Evaluate: x needs " +
                                std::to_string(U_.cols()) + " entries");
  }
  const Eigen::VectorXd u = box_.ToUnit(x);
  double s = poly_(0) + poly_.tail(u.size()).dot(u);
  for (int i = 0; i < U_.rows(); ++i) {
    s += weights_(i) * Phi(opt_.kernel, (U_.row(i).transpose() - u).norm());
  }
  return s;
}

SurrogatePrediction RbfInterpolator::Predict(const Eigen::VectorXd& x) const {
  return {Evaluate(x), 0.0};
}

double RbfInterpolator::DistanceToNearestSite(const Eigen::VectorXd& x) const {
  if (!fitted_) {
    throw std::logic_error(
        "RbfInterpolator::DistanceToNearestSite called before a successful Fit");
  }
  const Eigen::VectorXd u = box_.ToUnit(x);
  return (U_.rowwise() - u.transpose()).rowwise().norm().minCoeff();
}

std::unique_ptr<Surrogate> RbfInterpolator::RefitWithSameHyperparameters(
    const Eigen::MatrixXd& points, const Eigen::VectorXd& values) const {
  if (!fitted_) {
    throw std::logic_error(
        "RbfInterpolator::RefitWithSameHyperparameters called before a successful Fit");
  }
  RbfOptions o = opt_;
  o.lower = box_.lower;
  o.upper = box_.upper;
  auto r = std::make_unique<RbfInterpolator>(o);
  r->Fit(points, values);
  return r;
}

}  // namespace fowtccd
