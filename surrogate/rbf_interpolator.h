// Radial-basis-function interpolation, a Surrogate without variance.
//
// In the unit box u of the inputs (unit_box.h, so axes of different ranges
// weigh alike):
//   s(u) = sum_i w_i phi(||u - u_i||) + c_0 + sum_k c_k u_k,
// with the thin-plate spline phi(r) = r^2 log r or the cubic phi(r) = r^3,
// both conditionally positive definite of order 2, so with the linear tail
// the system
//   [Phi + lambda I  P] [w]   [f]
//   [P'              0] [c] = [0],   Phi_ij = phi(||u_i - u_j||), P = [1 u_i']
// is nonsingular for distinct sites not all on one hyperplane; s reproduces
// linear functions exactly (and interpolates, s(u_i) = f_i, for lambda = 0).
// Guards: exact duplicates (max-norm distance <= duplicate_tolerance) are
// merged into one site with the mean value; the system is solved by full-
// pivot LU, and while its reciprocal condition estimate is below min_rcond
// the smoothing lambda is raised by factors of 10 from max(lambda, 1e-12)
// up to 1 (reported as the nugget); sites on one hyperplane (P rank
// deficient) or fewer than d + 1 distinct sites are bad input
// (std::invalid_argument). Predict before Fit throws std::logic_error.
//
// Infill without variance: Predict reports variance 0. An infill on this
// model uses the distance to the nearest site, d(x) =
// DistanceToNearestSite(x) (unit box), as its exploration term, e.g. the
// weighted score of Regis & Shoemaker (2007) over candidates:
//   minimize  w (s(x) - s_min) / (s_max - s_min)
//           + (1 - w) (d_max - d(x)) / (d_max - d_min),
// with w cycling through (0.3, 0.5, 0.8, 0.95) over iterations; the
// expected improvement of expected_improvement.h degenerates to
// max(f* - s(x), 0) here and is pure exploitation.
#ifndef FOWTCCD_SURROGATE_RBF_INTERPOLATOR_H_
#define FOWTCCD_SURROGATE_RBF_INTERPOLATOR_H_

#include <Eigen/Core>
#include <memory>

#include "surrogate/surrogate.h"
#include "surrogate/unit_box.h"

namespace fowtccd {

enum class RbfKernel { kThinPlateSpline, kCubic };

struct RbfOptions {
  RbfKernel kernel = RbfKernel::kThinPlateSpline;
  Eigen::VectorXd lower, upper;  // input box; empty: the data's bounding box
  double smoothing = 0;          // lambda requested
  double min_rcond = 1e-12;
  double duplicate_tolerance = 1e-12;
};

class RbfInterpolator : public Surrogate {
 public:
  explicit RbfInterpolator(RbfOptions options = {});

  void Fit(const Eigen::MatrixXd& points, const Eigen::VectorXd& values) override;
  SurrogatePrediction Predict(const Eigen::VectorXd& x) const override;
  bool fitted() const override { return fitted_; }
  bool has_variance() const override { return false; }
  const SurrogateFitReport& report() const override { return report_; }
  double DistanceToNearestSite(const Eigen::VectorXd& x) const override;
  std::unique_ptr<Surrogate> RefitWithSameHyperparameters(
      const Eigen::MatrixXd& points, const Eigen::VectorXd& values) const override;

  // s(x); throws std::logic_error before Fit.
  double Evaluate(const Eigen::VectorXd& x) const;

 private:
  RbfOptions opt_;
  bool fitted_ = false;
  UnitBox box_;
  Eigen::MatrixXd U_;       // distinct sites, unit box
  Eigen::VectorXd weights_;
  Eigen::VectorXd poly_;    // c_0, c_1..c_d
  SurrogateFitReport report_;
};

}  // namespace fowtccd

#endif  // FOWTCCD_SURROGATE_RBF_INTERPOLATOR_H_
