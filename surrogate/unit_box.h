// The affine map of a box [lo, hi] of R^d onto the unit box [0, 1]^d,
//   u_k = (x_k - lo_k) / (hi_k - lo_k),   x_k = lo_k + (hi_k - lo_k) u_k,
// in which every surrogate works so that axes of different units and ranges
// weigh alike and hyperparameter bounds mean the same on every problem.
// An empty box passed to FromData becomes the bounding box of the data; an
// axis along which all data agree gets width 1 around that value.
#ifndef FOWTCCD_SURROGATE_UNIT_BOX_H_
#define FOWTCCD_SURROGATE_UNIT_BOX_H_

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace fowtccd {

struct UnitBox {
  Eigen::VectorXd lower, upper;

  // lower/upper empty: the data's bounding box. Otherwise both of size
  // points.cols() with lower < upper (std::invalid_argument if not).
  static UnitBox FromData(const Eigen::VectorXd& lower,
                          const Eigen::VectorXd& upper,
                          const Eigen::MatrixXd& points) {
    UnitBox b;
    const int d = points.cols();
    if (lower.size() == 0 && upper.size() == 0) {
      if (points.rows() == 0) throw std::invalid_argument("UnitBox: no points");
      b.lower = points.colwise().minCoeff().transpose();
      b.upper = points.colwise().maxCoeff().transpose();
      for (int k = 0; k < d; ++k) {
        if (!(b.upper(k) > b.lower(k))) {
          b.lower(k) -= 0.5;
          b.upper(k) += 0.5;
        }
      }
      return b;
    }
    if (lower.size() != d || upper.size() != d ||
        !((upper - lower).array() > 0).all() || !lower.allFinite() ||
        !upper.allFinite()) {
      throw std::invalid_argument(
          "UnitBox: lower/upper must have " + std::to_string(d) +
          " finite entries with lower < upper");
    }
    b.lower = lower;
    b.upper = upper;
    return b;
  }
  Eigen::VectorXd ToUnit(const Eigen::VectorXd& x) const {
    return ((x - lower).array() / (upper - lower).array()).matrix();
  }
  Eigen::VectorXd FromUnit(const Eigen::VectorXd& u) const {
    return (lower.array() + (upper - lower).array() * u.array()).matrix();
  }
  Eigen::MatrixXd RowsToUnit(const Eigen::MatrixXd& x) const {
    Eigen::MatrixXd u = x;
    for (int i = 0; i < x.rows(); ++i) u.row(i) = ToUnit(x.row(i).transpose());
    return u;
  }
};

}  // namespace fowtccd

#endif  // FOWTCCD_SURROGATE_UNIT_BOX_H_
