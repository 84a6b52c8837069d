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
#include <vector>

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

// The distinct sites of the rows of U (unit box): a row within `tolerance`
// (max norm) of an earlier kept row joins it, and each kept site, in the
// order first seen, carries the mean of the values of the rows it holds.
struct DistinctSites {
  Eigen::MatrixXd sites;   // n x d
  Eigen::VectorXd values;  // n means
};

inline DistinctSites MergeDuplicateSites(const Eigen::MatrixXd& U,
                                         const Eigen::VectorXd& values,
                                         double tolerance) {
  std::vector<int> rep, count;
  std::vector<double> sum;
  for (int i = 0; i < U.rows(); ++i) {
    int found = -1;
    for (size_t s = 0; s < rep.size() && found < 0; ++s) {
      if ((U.row(i) - U.row(rep[s])).cwiseAbs().maxCoeff() <= tolerance) found = int(s);
    }
    if (found < 0) {
      rep.push_back(i);
      sum.push_back(values(i));
      count.push_back(1);
    } else {
      sum[found] += values(i);
      ++count[found];
    }
  }
  DistinctSites out;
  out.sites.resize(rep.size(), U.cols());
  out.values.resize(rep.size());
  for (size_t s = 0; s < rep.size(); ++s) {
    out.sites.row(s) = U.row(rep[s]);
    out.values(s) = sum[s] / count[s];
  }
  return out;
}

}  // namespace fowtccd

#endif  // FOWTCCD_SURROGATE_UNIT_BOX_H_
