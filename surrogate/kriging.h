// Kriging (Gaussian-process regression) with an unknown trend, fitted by
// maximum likelihood.
//
// Model, in the unit box u of the inputs (unit_box.h) and on standardized
// outputs y = (f - mean f) / sd f (sample sd; 1 if the data are constant):
//   y(u) = g(u)' beta + Z(u),  Cov[Z(u), Z(u')] = sigma^2 c(u, u'),
// with the trend basis g = (1) (ordinary kriging) or (1, u_1..u_d)
// (universal kriging, linear trend), and the anisotropic kernels of
// h_k = (u_k - u'_k) / l_k, r = ||h||:
//   squared exponential  c = exp(-r^2 / 2),
//   Matern 5/2           c = (1 + sqrt5 r + 5 r^2 / 3) exp(-sqrt5 r).
// On n distinct sites, R = C + tau I (tau: the nugget), F = [g(u_i)'].
//
// Concentrated (profile) likelihood: for fixed l and tau, beta and sigma^2
// have closed-form ML estimates
//   beta = (F' R^-1 F)^-1 F' R^-1 y,   e = y - F beta,   alpha = R^-1 e,
//   sigma^2 = e' alpha / n,
// and what is left to maximize is
//   log L(l, tau) = -1/2 [ n log(2 pi sigma^2) + log det R + n ].
// Since beta and sigma^2 are stationary, its gradient is
//   d log L / d theta = 1/2 [ alpha' dR alpha / sigma^2 - tr(R^-1 dR) ],
// with dR/d log l_k = c h_k^2 (SE) or (5/3)(1 + sqrt5 r) exp(-sqrt5 r) h_k^2
// (Matern 5/2) elementwise, and dR/d log tau = tau I. log L is reported for
// the data in their own units (the standardized value minus n log sd).
// Hyperparameters: theta = log l_k within [log l_min, log l_max] (bounds in
// unit-box lengths), and log tau within [log tau_min, log tau_max] when the
// nugget is fitted; maximized by NLopt's bound-constrained L-BFGS (LD_LBFGS)
// with this analytic gradient from `starts` deterministic starting points
// (l = 0.3 on every axis, then Sobol points of the log box), the best value
// seen kept. NLopt rather than a hand-written L-BFGS: a maintained,
// bound-constrained quasi-Newton method in a Debian package.
//
// Prediction at u, with r_i = c(u, u_i), w = g(u) - F' R^-1 r:
//   mean     m(u) = g(u)' beta + r' alpha,
//   variance s^2(u) = sigma^2 [1 - r' R^-1 r + w' (F' R^-1 F)^-1 w],
// the last term the variance of the estimated trend; clamped at 0; mapped
// back to the data's units (m sd + mean f, s^2 sd^2). It is the variance of
// the latent function: the nugget is treated as noise on the data, so
// with tau = 0 the mean interpolates the data and s^2 vanishes at sites.
//
// Leave-one-out (Dubrule 1983), hyperparameters held: with
// Q = R^-1 - R^-1 F (F' R^-1 F)^-1 F' R^-1 (so Q y = alpha), the residual
// of the prediction of site i from the others and its variance are
//   f_i - m_{-i}(u_i) = alpha_i / Q_ii,   s^2_{-i} = sigma^2 / Q_ii
// (sigma^2 of the full fit).
//
// Guards, so that no fit crashes or yields NaN:
// - sites closer than `duplicate_tolerance` (unit box, max norm) are merged
//   into one site carrying the mean of their values (reported);
// - R is factorized by Cholesky (LLT) and its reciprocal condition number
//   estimated; while the factorization fails or rcond < min_rcond, tau is
//   raised by factors of 10 (from max(tau, 1e-12)) up to 1, so it ends
//   within a factor 10 of the smallest such power that suffices; the final
//   tau and whether it was raised are in report();
// - a trend matrix F' R^-1 F that is not positive definite (e.g. a linear
//   trend on collinear sites, or fewer than p + 1 sites) is bad input.
// Errors: Fit throws std::invalid_argument (bad input), Predict before Fit
// throws std::logic_error.
#ifndef FOWTCCD_SURROGATE_KRIGING_H_
#define FOWTCCD_SURROGATE_KRIGING_H_

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <memory>

#include "surrogate/surrogate.h"
#include "surrogate/unit_box.h"

namespace fowtccd {

enum class KrigingKernel { kSquaredExponential, kMatern52 };
enum class KrigingTrend { kConstant, kLinear };

struct KrigingOptions {
  KrigingKernel kernel = KrigingKernel::kMatern52;
  KrigingTrend trend = KrigingTrend::kConstant;
  Eigen::VectorXd lower, upper;  // input box; empty: the data's bounding box
  double length_scale_min = 1e-2;  // unit-box lengths
  double length_scale_max = 10.0;
  Eigen::VectorXd length_scales;   // d entries: fixed, no ML; empty: ML
  double nugget = 1e-10;           // fixed value, or lower bound if fitted
  bool fit_nugget = false;
  double nugget_max = 1e-2;        // upper bound when fitted
  double min_rcond = 1e-12;
  double duplicate_tolerance = 1e-12;
  int starts = 10;
  int max_evaluations_per_start = 150;
};

class Kriging : public Surrogate {
 public:
  explicit Kriging(KrigingOptions options = {});

  void Fit(const Eigen::MatrixXd& points, const Eigen::VectorXd& values) override;
  SurrogatePrediction Predict(const Eigen::VectorXd& x) const override;
  bool fitted() const override { return fitted_; }
  bool has_variance() const override { return true; }
  const SurrogateFitReport& report() const override { return report_; }
  double DistanceToNearestSite(const Eigen::VectorXd& x) const override;
  std::unique_ptr<Surrogate> RefitWithSameHyperparameters(
      const Eigen::MatrixXd& points, const Eigen::VectorXd& values) const override;

  // After Fit: the chosen hyperparameters and estimates, in the data's units
  // except length scales (unit box) and nugget (relative to sigma^2).
  const Eigen::VectorXd& length_scales() const;
  double nugget() const;
  double process_variance() const;  // sigma^2 sd^2
  double log_likelihood() const;
  // Concentrated log-likelihood (data units) of the fitted data at other
  // hyperparameters and, if gradient is not null, its gradient w.r.t.
  // log l_1..d (and log tau as entry d if nugget_gradient). The nugget guard
  // applies: where tau has to be raised, the value is that of the raised tau.
  double LogLikelihood(const Eigen::VectorXd& log_length_scales, double nugget,
                       Eigen::VectorXd* gradient, bool nugget_gradient) const;
  // Dubrule's closed form, per distinct site (in the order of sites()).
  Eigen::VectorXd LeaveOneOutResiduals() const;
  Eigen::VectorXd LeaveOneOutVariances() const;
  Eigen::MatrixXd sites() const;  // distinct sites, data units

 private:
  struct Factor;
  // Factorizes R(l, tau) with the nugget guard; fills *f. Returns false only
  // if the trend matrix is not positive definite.
  bool Factorize(const Eigen::VectorXd& log_ls, double tau, Factor* f) const;
  double LogLikStd(const Factor& f) const;
  void Gradient(const Eigen::VectorXd& log_ls, const Factor& f,
                bool nugget_gradient, Eigen::VectorXd* g) const;
  void FitImpl(const Eigen::MatrixXd& points, const Eigen::VectorXd& values,
               const Eigen::VectorXd* fixed_log_ls, const double* fixed_tau);
  void RequireFitted(const char* what) const;

  KrigingOptions opt_;
  bool fitted_ = false;
  UnitBox box_;
  Eigen::MatrixXd U_;  // distinct sites, unit box
  Eigen::VectorXd y_;  // standardized values
  Eigen::MatrixXd F_;  // trend basis at the sites
  double y_mean_ = 0, y_sd_ = 1;
  Eigen::VectorXd log_ls_, ls_;
  std::shared_ptr<const Factor> factor_;
  SurrogateFitReport report_;
};

}  // namespace fowtccd

#endif  // FOWTCCD_SURROGATE_KRIGING_H_
