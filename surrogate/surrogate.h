// A surrogate model: a cheap function fitted to n samples (x_i, f_i) of an
// expensive one over a box of R^d, queried by an optimizer.
//
//   Fit(X, f)    X: n x d sites, f: n values (finite). Bad input (sizes,
//                non-finite numbers, too few distinct sites for the model)
//                throws std::invalid_argument with a one-line message.
//   Predict(x)   the model's mean m(x) and, where the model has one, the
//                variance s^2(x) of its error (kriging: the posterior
//                variance of the Gaussian process; RBF: none, reported 0
//                with has_variance() false). Called before a successful
//                Fit it throws std::logic_error.
//   report()     what the fit did to stay well posed: distinct sites after
//                merging exact duplicates, the nugget (diagonal term) put
//                on the factorized matrix and whether it had to be raised
//                above the one asked for, and the matrix's reciprocal
//                condition estimate.
//   DistanceToNearestSite(x)  min_i ||u(x) - u(x_i)||_2 in the unit box u
//                (see unit_box.h): the exploration term of an infill that
//                has no variance, and the duplicate guard of any infill.
//   RefitWithSameHyperparameters(X, f)  a copy fitted to new data without
//                re-estimating hyperparameters (the fantasized refit of a
//                batch infill, the kriging believer).
#ifndef FOWTCCD_SURROGATE_SURROGATE_H_
#define FOWTCCD_SURROGATE_SURROGATE_H_

#include <Eigen/Core>
#include <memory>
#include <string>

namespace fowtccd {

struct SurrogatePrediction {
  double mean = 0;
  double variance = 0;  // >= 0; 0 where the model has no variance
};

struct SurrogateFitReport {
  int points = 0;             // rows given to Fit
  int sites = 0;              // distinct sites used (exact duplicates merged)
  int merged_duplicates = 0;  // points - sites
  double nugget_requested = 0;
  double nugget = 0;          // on the diagonal of the factorized matrix
  bool nugget_raised = false; // nugget > nugget_requested, for conditioning
  double rcond = 0;           // reciprocal condition estimate (1-norm)
  std::string summary;        // one line with the above
};

class Surrogate {
 public:
  virtual ~Surrogate() = default;
  virtual void Fit(const Eigen::MatrixXd& points,
                   const Eigen::VectorXd& values) = 0;
  virtual SurrogatePrediction Predict(const Eigen::VectorXd& x) const = 0;
  virtual bool fitted() const = 0;
  virtual bool has_variance() const = 0;
  virtual const SurrogateFitReport& report() const = 0;
  virtual double DistanceToNearestSite(const Eigen::VectorXd& x) const = 0;
  virtual std::unique_ptr<Surrogate> RefitWithSameHyperparameters(
      const Eigen::MatrixXd& points, const Eigen::VectorXd& values) const = 0;
};

}  // namespace fowtccd

#endif  // FOWTCCD_SURROGATE_SURROGATE_H_
