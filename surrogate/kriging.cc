#include "surrogate/kriging.h"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "surrogate/sobol.h"

namespace fowtccd {

struct Kriging::Factor {
  Eigen::LLT<Eigen::MatrixXd> llt;  // R = C + tau I = L L'
  double tau = 0, rcond = 0;
  Eigen::MatrixXd RiF;              // R^-1 F
  Eigen::LLT<Eigen::MatrixXd> A;    // F' R^-1 F
  Eigen::VectorXd beta, alpha;      // alpha = R^-1 (y - F beta)
  double sigma2 = 0;                // standardized units
  double logdet = 0;                // log det R
};

namespace {

constexpr double kSqrt5 = 2.23606797749978969641;
constexpr double kSigma2Floor = 1e-14;  // standardized; constant data
constexpr double kTauFloor = 1e-12;

// Kernel value at r^2 and the factor q with dc/dlog l_k = q h_k^2.
void Kernel(KrigingKernel k, double r2, double* c, double* q) {
  if (k == KrigingKernel::kSquaredExponential) {
    *c = std::exp(-0.5 * r2);
    *q = *c;
  } else {
    const double r = std::sqrt(r2), e = std::exp(-kSqrt5 * r);
    *c = (1 + kSqrt5 * r + 5.0 * r2 / 3.0) * e;
    *q = 5.0 / 3.0 * (1 + kSqrt5 * r) * e;
  }
}

double Corr(KrigingKernel k, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
            const Eigen::VectorXd& ls) {
  const double r2 = ((a - b).array() / ls.array()).square().sum();
  double c, q;
  Kernel(k, r2, &c, &q);
  return c;
}

Eigen::VectorXd TrendBasis(KrigingTrend t, const Eigen::VectorXd& u) {
  if (t == KrigingTrend::kConstant) return Eigen::VectorXd::Ones(1);
  Eigen::VectorXd g(u.size() + 1);
  g(0) = 1;
  g.tail(u.size()) = u;
  return g;
}

}  // namespace

Kriging::Kriging(KrigingOptions options) : opt_(std::move(options)) {}

void Kriging::RequireFitted(const char* what) const {
  if (!fitted_) {
    throw std::logic_error(std::string("Kriging::") + what +
                           " called before a successful Fit");
  }
}

bool Kriging::Factorize(const Eigen::VectorXd& log_ls, double tau,
                        Factor* f) const {
  const int n = U_.rows();
  const Eigen::VectorXd ls = log_ls.array().exp();
  Eigen::MatrixXd C(n, n);
  for (int i = 0; i < n; ++i) {
    C(i, i) = 1.0;
    for (int j = 0; j < i; ++j) {
      C(i, j) = C(j, i) = Corr(opt_.kernel, U_.row(i).transpose(),
                               U_.row(j).transpose(), ls);
    }
  }
  tau = std::max(tau, 0.0);
  for (;;) {
    Eigen::MatrixXd R = C;
    R.diagonal().array() += tau;
    f->llt.compute(R);
    f->rcond = f->llt.info() == Eigen::Success ? f->llt.rcond() : 0.0;
    if (f->rcond >= opt_.min_rcond && std::isfinite(f->rcond)) break;
    if (tau >= 1.0) break;  // rcond >= ~1/(n+1) here: cannot fail
    tau = std::min(1.0, std::max(tau * 10, kTauFloor));
  }
  f->tau = tau;
  f->RiF = f->llt.solve(F_);
  f->A.compute(F_.transpose() * f->RiF);
  if (f->A.info() != Eigen::Success || !(f->A.rcond() > 1e-14)) return false;
  f->beta = f->A.solve(f->RiF.transpose() * y_);
  const Eigen::VectorXd e = y_ - F_ * f->beta;
  f->alpha = f->llt.solve(e);
  f->sigma2 = std::max(e.dot(f->alpha) / n, kSigma2Floor);
  f->logdet = 2 * f->llt.matrixLLT().diagonal().array().log().sum();
  return true;
}

double Kriging::LogLikStd(const Factor& f) const {
  const int n = U_.rows();
  return -0.5 * (n * std::log(2 * M_PI * f.sigma2) + f.logdet + n);
}

void Kriging::Gradient(const Eigen::VectorXd& log_ls, const Factor& f,
                       bool nugget_gradient, Eigen::VectorXd* g) const {
  const int n = U_.rows(), d = U_.cols();
  const Eigen::VectorXd ls = log_ls.array().exp();
  const Eigen::MatrixXd Ri = f.llt.solve(Eigen::MatrixXd::Identity(n, n));
  // W = alpha alpha' / sigma^2 - R^-1; dlogL = 1/2 sum_ij W_ij dR_ij.
  const Eigen::MatrixXd W = f.alpha * f.alpha.transpose() / f.sigma2 - Ri;
  g->setZero(d + (nugget_gradient ? 1 : 0));
  Eigen::VectorXd h2(d);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j) {
      h2 = ((U_.row(i) - U_.row(j)).transpose().array() / ls.array()).square();
      double c, q;
      Kernel(opt_.kernel, h2.sum(), &c, &q);
      g->head(d) += W(i, j) * q * h2;  // (i,j) and (j,i): 2 x 1/2
    }
  }
  if (nugget_gradient) (*g)(d) = 0.5 * f.tau * W.trace();
}

double Kriging::LogLikelihood(const Eigen::VectorXd& log_length_scales,
                              double nugget, Eigen::VectorXd* gradient,
                              bool nugget_gradient) const {
  RequireFitted("LogLikelihood");
  if (log_length_scales.size() != U_.cols()) {
    throw std::invalid_argument("Kriging::LogLikelihood: need " +
                                std::to_string(U_.cols()) + " log length scales");
  }
  Factor f;
  if (!Factorize(log_length_scales, nugget, &f)) {
    return -std::numeric_limits<double>::infinity();
  }
  if (gradient) Gradient(log_length_scales, f, nugget_gradient, gradient);
  return LogLikStd(f) - U_.rows() * std::log(y_sd_);
}

void Kriging::Fit(const Eigen::MatrixXd& points, const Eigen::VectorXd& values) {
  FitImpl(points, values, nullptr, nullptr);
}

void Kriging::FitImpl(const Eigen::MatrixXd& points,
                      const Eigen::VectorXd& values,
                      const Eigen::VectorXd* fixed_log_ls,
                      const double* fixed_tau) {
  fitted_ = false;
  factor_.reset();
  const int n_in = points.rows(), d = points.cols();
  if (n_in < 1 || d < 1 || values.size() != n_in) {
    throw std::invalid_argument("Kriging::Fit: need n >= 1 points (n x d, d >= 1) "
                                "and n values; got " + std::to_string(n_in) + " x " +
                                std::to_string(d) + " and " +
                                std::to_string(values.size()));
  }
  if (!points.allFinite() || !values.allFinite()) {
    throw std::invalid_argument("Kriging::Fit: points and values must be finite");
  }
  if (opt_.length_scales.size() != 0 &&
      (opt_.length_scales.size() != d || !(opt_.length_scales.array() > 0).all())) {
    throw std::invalid_argument("Kriging::Fit: options.length_scales must have " +
                                std::to_string(d) + " positive entries");
  }
  if (!(opt_.length_scale_min > 0 && opt_.length_scale_max >= opt_.length_scale_min) ||
      !(opt_.nugget >= 0) || (opt_.fit_nugget && !(opt_.nugget_max > 0))) {
    throw std::invalid_argument("Kriging::Fit: need 0 < length_scale_min <= "
                                "length_scale_max, nugget >= 0, nugget_max > 0");
  }
  box_ = UnitBox::FromData(opt_.lower, opt_.upper, points);

  // Distinct sites; exact duplicates (max-norm distance <= tolerance in the
  // unit box) carry the mean of their values.
  DistinctSites distinct =
      MergeDuplicateSites(box_.RowsToUnit(points), values, opt_.duplicate_tolerance);
  const int n = distinct.sites.rows();
  const int p = opt_.trend == KrigingTrend::kConstant ? 1 : d + 1;
  if (n < p + 1) {
    throw std::invalid_argument("Kriging::Fit: " + std::to_string(n) +
                                " distinct sites; the trend needs at least " +
                                std::to_string(p + 1));
  }
  U_ = std::move(distinct.sites);
  const Eigen::VectorXd f = std::move(distinct.values);
  y_mean_ = f.mean();
  y_sd_ = n > 1 ? std::sqrt((f.array() - y_mean_).square().sum() / (n - 1)) : 0.0;
  if (!(y_sd_ > 0)) y_sd_ = 1.0;
  y_ = (f.array() - y_mean_) / y_sd_;
  F_.resize(n, p);
  for (int s = 0; s < n; ++s) F_.row(s) = TrendBasis(opt_.trend, U_.row(s).transpose());

  // Hyperparameters.
  double tau = fixed_tau ? *fixed_tau : opt_.nugget;
  if (fixed_log_ls) {
    log_ls_ = *fixed_log_ls;
  } else if (opt_.length_scales.size() == d) {
    log_ls_ = opt_.length_scales.array().log();
  } else {
    const bool fit_tau = opt_.fit_nugget;
    const int m = d + (fit_tau ? 1 : 0);
    std::vector<double> lo(m, std::log(opt_.length_scale_min)),
        hi(m, std::log(opt_.length_scale_max));
    if (fit_tau) {
      lo[d] = std::log(std::max(opt_.nugget, kTauFloor));
      hi[d] = std::log(std::max(opt_.nugget_max, std::exp(lo[d])));
    }
    struct Ctx {
      const Kriging* k;
      int d;
      bool fit_tau;
      double tau;
      double best = -std::numeric_limits<double>::infinity();
      std::vector<double> best_x;
    } ctx{this, d, fit_tau, tau, -std::numeric_limits<double>::infinity(), {}};
    auto objective = [](const std::vector<double>& x, std::vector<double>& grad,
                        void* data) -> double {
      Ctx* c = static_cast<Ctx*>(data);
      const Eigen::VectorXd lls = Eigen::Map<const Eigen::VectorXd>(x.data(), c->d);
      const double t = c->fit_tau ? std::exp(x[c->d]) : c->tau;
      Factor fac;
      if (!c->k->Factorize(lls, t, &fac)) {
        if (!grad.empty()) std::fill(grad.begin(), grad.end(), 0.0);
        return -1e300;
      }
      const double v = c->k->LogLikStd(fac);
      if (!grad.empty()) {
        Eigen::VectorXd g;
        c->k->Gradient(lls, fac, c->fit_tau, &g);
        for (size_t i = 0; i < grad.size(); ++i) grad[i] = std::isfinite(g(i)) ? g(i) : 0.0;
      }
      if (std::isfinite(v) && v > c->best) {
        c->best = v;
        c->best_x = x;
      }
      return std::isfinite(v) ? v : -1e300;
    };
    const int starts = std::max(1, opt_.starts);
    // Start 0: l = 0.3 on every axis (tau at its lower bound); start s > 0:
    // Sobol point s of the log box (axes beyond the 10th reuse coordinates).
    const Eigen::MatrixXd sob = SobolPoints(1, starts, std::min(m, kSobolMaxDimension));
    for (int s = 0; s < starts; ++s) {
      std::vector<double> x(m);
      for (int k = 0; k < m; ++k) {
        x[k] = s == 0 ? (k < d ? std::log(0.3) : lo[k])
                      : lo[k] + sob(s - 1, k % sob.cols()) * (hi[k] - lo[k]);
        x[k] = std::clamp(x[k], lo[k], hi[k]);
      }
      nlopt::opt solver(nlopt::LD_LBFGS, m);
      solver.set_lower_bounds(lo);
      solver.set_upper_bounds(hi);
      solver.set_max_objective(objective, &ctx);
      solver.set_maxeval(std::max(1, opt_.max_evaluations_per_start));
      solver.set_xtol_rel(1e-6);
      solver.set_ftol_abs(1e-9);
      double value;
      try {
        solver.optimize(x, value);
      } catch (const std::exception&) {
        // roundoff-limited or failed line search: the best point seen stands.
      }
    }
    if (ctx.best_x.empty()) {  // every evaluation failed: the centre of the box
      ctx.best_x.resize(m);
      for (int k = 0; k < m; ++k) ctx.best_x[k] = 0.5 * (lo[k] + hi[k]);
    }
    log_ls_ = Eigen::Map<const Eigen::VectorXd>(ctx.best_x.data(), d);
    if (fit_tau) tau = std::exp(ctx.best_x[d]);
  }
  auto fac = std::make_shared<Factor>();
  if (!Factorize(log_ls_, tau, fac.get())) {
    throw std::invalid_argument(
        "Kriging::Fit: the trend matrix F' R^-1 F is singular (a linear trend "
        "needs sites spanning every axis)");
  }
  factor_ = fac;
  ls_ = log_ls_.array().exp();
  report_ = {};
  report_.points = n_in;
  report_.sites = n;
  report_.merged_duplicates = n_in - n;
  report_.nugget_requested = tau;
  report_.nugget = fac->tau;
  report_.nugget_raised = fac->tau > tau;
  report_.rcond = fac->rcond;
  std::ostringstream os;
  os << "kriging: " << n << " sites (" << n_in - n << " duplicates merged), nugget "
     << fac->tau << (report_.nugget_raised ? " (raised for conditioning)" : "")
     << ", rcond " << fac->rcond << ", length scales";
  for (int k = 0; k < d; ++k) os << " " << std::exp(log_ls_(k));
  report_.summary = os.str();
  fitted_ = true;
}

SurrogatePrediction Kriging::Predict(const Eigen::VectorXd& x) const {
  RequireFitted("Predict");
  if (x.size() != U_.cols()) {
    throw std::invalid_argument("Kriging::Predict: x needs " +
                                std::to_string(U_.cols()) + " entries");
  }
  const Factor& f = *factor_;
  const Eigen::VectorXd u = box_.ToUnit(x), ls = log_ls_.array().exp();
  const int n = U_.rows();
  Eigen::VectorXd r(n);
  for (int i = 0; i < n; ++i) r(i) = Corr(opt_.kernel, u, U_.row(i).transpose(), ls);
  const Eigen::VectorXd g = TrendBasis(opt_.trend, u);
  const double mean = g.dot(f.beta) + r.dot(f.alpha);
  const Eigen::VectorXd v = f.llt.matrixL().solve(r);
  const Eigen::VectorXd w = g - f.RiF.transpose() * r;
  double var = f.sigma2 * (1.0 - v.squaredNorm() + w.dot(f.A.solve(w)));
  if (!(var > 0)) var = 0;
  return {y_mean_ + y_sd_ * mean, var * y_sd_ * y_sd_};
}

double Kriging::DistanceToNearestSite(const Eigen::VectorXd& x) const {
  RequireFitted("DistanceToNearestSite");
  const Eigen::VectorXd u = box_.ToUnit(x);
  return (U_.rowwise() - u.transpose()).rowwise().norm().minCoeff();
}

std::unique_ptr<Surrogate> Kriging::RefitWithSameHyperparameters(
    const Eigen::MatrixXd& points, const Eigen::VectorXd& values) const {
  RequireFitted("RefitWithSameHyperparameters");
  auto k = std::make_unique<Kriging>(opt_);
  k->opt_.lower = box_.lower;
  k->opt_.upper = box_.upper;
  const double tau = report_.nugget_requested;
  k->FitImpl(points, values, &log_ls_, &tau);
  return k;
}

const Eigen::VectorXd& Kriging::length_scales() const {
  RequireFitted("length_scales");
  return ls_;
}
double Kriging::nugget() const {
  RequireFitted("nugget");
  return factor_->tau;
}
double Kriging::process_variance() const {
  RequireFitted("process_variance");
  return factor_->sigma2 * y_sd_ * y_sd_;
}
double Kriging::log_likelihood() const {
  RequireFitted("log_likelihood");
  return LogLikStd(*factor_) - U_.rows() * std::log(y_sd_);
}

Eigen::VectorXd Kriging::LeaveOneOutResiduals() const {
  RequireFitted("LeaveOneOutResiduals");
  const Factor& f = *factor_;
  const int n = U_.rows();
  const Eigen::MatrixXd Ri = f.llt.solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd Q = Ri - f.RiF * f.A.solve(f.RiF.transpose());
  return y_sd_ * (f.alpha.array() / Q.diagonal().array()).matrix();
}

Eigen::VectorXd Kriging::LeaveOneOutVariances() const {
  RequireFitted("LeaveOneOutVariances");
  const Factor& f = *factor_;
  const int n = U_.rows();
  const Eigen::MatrixXd Ri = f.llt.solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd Q = Ri - f.RiF * f.A.solve(f.RiF.transpose());
  return (f.sigma2 * y_sd_ * y_sd_ / Q.diagonal().array()).matrix();
}

Eigen::MatrixXd Kriging::sites() const {
  RequireFitted("sites");
  Eigen::MatrixXd X(U_.rows(), U_.cols());
  for (int i = 0; i < U_.rows(); ++i) X.row(i) = box_.FromUnit(U_.row(i).transpose());
  return X;
}

}  // namespace fowtccd
