// Radial-basis-function interpolation over the plant space.
//
// s(x) = sum_i w_i phi(||x - x_i|| / scale) + p(x), with the thin-plate
// spline phi(r) = r^2 log r and a linear polynomial tail p, fitted so that
// s(x_i) = f_i exactly and sum_i w_i q(x_i) = 0 for every linear q. It
// reproduces linear functions exactly and is the smoothest interpolant in
// the thin-plate sense. Coordinates are scaled per axis by `axis_scale` so
// c_s and c_d (different ranges) weigh alike. Used by the outer loop to
// model LCOE(x_p) from a coarse plant grid.
#ifndef FOWTCCD_SURROGATE_RBF_INTERPOLATOR_H_
#define FOWTCCD_SURROGATE_RBF_INTERPOLATOR_H_

#include <Eigen/Core>
#include <string>

namespace fowtccd {

class RbfInterpolator {
 public:
  // points: n x d sites (n >= d + 1, not all on one hyperplane), values: n.
  // axis_scale: d positive lengths. Returns false with a message if the
  // system is singular (e.g. duplicate or collinear sites).
  bool Fit(const Eigen::MatrixXd& points, const Eigen::VectorXd& values,
           const Eigen::VectorXd& axis_scale, std::string* error);
  double Evaluate(const Eigen::VectorXd& x) const;

 private:
  Eigen::MatrixXd points_;  // scaled
  Eigen::VectorXd scale_;
  Eigen::VectorXd weights_;
  Eigen::VectorXd poly_;  // constant then linear coefficients
};

}  // namespace fowtccd

#endif  // FOWTCCD_SURROGATE_RBF_INTERPOLATOR_H_
