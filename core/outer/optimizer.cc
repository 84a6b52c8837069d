#include "core/outer/optimizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <stdexcept>
#include <tuple>

#include "core/config/study_config.h"
#include "core/util/error.h"
#include "core/util/text.h"
#include "surrogate/expected_improvement.h"
#include "surrogate/kriging.h"
#include "surrogate/multistart.h"
#include "surrogate/rbf_interpolator.h"
#include "surrogate/sobol.h"
#include "surrogate/unit_box.h"

namespace fowtccd {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMinSiteDistance = 1e-6;  // unit box
constexpr double kClassifierMinLength = 0.1;  // unit box
constexpr int kMinFinite = 3;  // finite evaluations before any fit
constexpr int kConvergedIterations = 2;  // the stopping rule met this many times in a row

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n).
struct GaussLegendre {
  std::vector<double> x, w;
  explicit GaussLegendre(int n) : x(n), w(n) {
    for (int i = 0; i < n; ++i) {
      double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = 0;
        for (int j = 0; j < n; ++j) {
          const double p2 = p1;
          p1 = p0;
          p0 = ((2.0 * j + 1) * z * p1 - j * p2) / (j + 1);
        }
        dp = n * (z * p0 - p1) / (z * z - 1);
        const double dz = p0 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-15) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
  }
};
const GaussLegendre& Gl24() {
  static const GaussLegendre gl(24);
  return gl;
}

// E[max(f* - N / E, 0)], E ~ N(m, s^2) (the header's I(m, v)).
double ImprovementOfEnergy(double fstar, double numerator, double m, double s) {
  if (!(m > 0) && !(s > 0)) return 0;
  if (!(s > 1e-12 * std::abs(m))) return m > 0 ? std::max(fstar - numerator / m, 0.0) : 0.0;
  if (!(fstar > 0)) return 0;
  const double e0 = numerator / fstar;
  const double a = std::max(e0, m - 8 * s), b = m + 8 * s;
  if (!(a < b)) return 0;
  const GaussLegendre& gl = Gl24();
  double sum = 0;
  for (size_t i = 0; i < gl.x.size(); ++i) {
    const double e = 0.5 * (a + b) + 0.5 * (b - a) * gl.x[i];
    const double z = (e - m) / s;
    sum += gl.w[i] * (fstar - numerator / e) * std::exp(-0.5 * z * z);
  }
  return std::max(0.0, 0.5 * (b - a) * sum / (s * std::sqrt(2 * M_PI)));
}

// The inputs of a surrogate: x itself, or x followed by the problem's
// features of x (the case powers'), with the box they are normalized in.
struct Inputs {
  UnitBox box;
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> features;  // null: x alone

  Eigen::VectorXd Of(const Eigen::VectorXd& x) const {
    if (!features) return x;
    const Eigen::VectorXd f = features(x);
    Eigen::VectorXd z(x.size() + f.size());
    z << x, f;
    return z;
  }
  Eigen::MatrixXd OfRows(const Eigen::MatrixXd& X) const {
    if (!features) return X;
    Eigen::MatrixXd Z(X.rows(), box.lower.size());
    for (int i = 0; i < X.rows(); ++i) Z.row(i) = Of(X.row(i).transpose()).transpose();
    return Z;
  }
};

// A scalar surrogate, or the mean of its values (variance 0) where there
// are too few sites for one. X holds the points (data units), the
// surrogate sees inputs->Of(x).
struct Scalar {
  std::unique_ptr<Surrogate> model;
  std::shared_ptr<const Inputs> inputs;
  double constant = 0;
  Eigen::MatrixXd X;  // the points
  Eigen::MatrixXd Z;  // their inputs, inputs->OfRows(X)
  Eigen::VectorXd y;

  SurrogatePrediction Predict(const Eigen::VectorXd& x) const { return At(inputs->Of(x)); }
  // At the inputs z = inputs->Of(x), computed once by the caller.
  SurrogatePrediction At(const Eigen::VectorXd& z) const {
    if (model) return model->Predict(z);
    return {constant, 0.0};
  }
};

std::unique_ptr<Surrogate> NewSurrogate(OptimizerSurrogate kind, const UnitBox& box,
                                        bool classifier) {
  if (kind == OptimizerSurrogate::kKriging) {
    KrigingOptions o;
    o.lower = box.lower;
    o.upper = box.upper;
    o.starts = 5;
    if (classifier) {
      o.trend = KrigingTrend::kLinear;
      o.length_scale_min = kClassifierMinLength;
    }
    return std::make_unique<Kriging>(o);
  }
  RbfOptions o;
  o.kernel = RbfKernel::kCubic;
  o.lower = box.lower;
  o.upper = box.upper;
  return std::make_unique<RbfInterpolator>(o);
}

Scalar FitScalar(OptimizerSurrogate kind, std::shared_ptr<const Inputs> inputs,
                 const Eigen::MatrixXd& X, const Eigen::VectorXd& y, bool classifier = false) {
  Scalar s;
  s.inputs = inputs;
  s.X = X;
  s.Z = inputs->OfRows(X);
  s.y = y;
  if (!y.allFinite()) throw std::logic_error("optimizer: a surrogate's data is not finite");
  s.constant = y.size() ? y.mean() : 0.0;
  if (y.size() >= 3) {
    auto m = NewSurrogate(kind, inputs->box, classifier);
    try {
      m->Fit(s.Z, y);
      s.model = std::move(m);
    } catch (const std::invalid_argument&) {
      // too few distinct or collinear sites for this surrogate: the mean.
    }
  }
  return s;
}

// The same surrogate on (X, Z, y) plus or minus rows, hyperparameters held.
Scalar Refit(const Scalar& s, Eigen::MatrixXd X, Eigen::MatrixXd Z, Eigen::VectorXd y) {
  Scalar r;
  r.inputs = s.inputs;
  r.X = std::move(X);
  r.Z = std::move(Z);
  r.y = std::move(y);
  r.constant = r.y.size() ? r.y.mean() : 0.0;
  if (s.model && r.y.size() >= 3) {
    try {
      r.model = s.model->RefitWithSameHyperparameters(r.Z, r.y);
    } catch (const std::invalid_argument&) {
    }
  }
  return r;
}

Scalar WithPoint(const Scalar& s, const Eigen::VectorXd& x, double value) {
  const int n = s.X.rows();
  Eigen::MatrixXd X(n + 1, x.size());
  Eigen::MatrixXd Z(n + 1, s.inputs->box.lower.size());
  Eigen::VectorXd y(n + 1);
  if (n) {
    X.topRows(n) = s.X;
    Z.topRows(n) = s.Z;
  }
  X.row(n) = x.transpose();
  Z.row(n) = s.inputs->Of(x).transpose();
  y << s.y, value;
  return Refit(s, std::move(X), std::move(Z), std::move(y));
}

Scalar WithoutRow(const Scalar& s, int row) {
  const int n = s.X.rows();
  Eigen::MatrixXd X(n - 1, s.X.cols()), Z(n - 1, s.Z.cols());
  Eigen::VectorXd y(n - 1);
  for (int i = 0, j = 0; i < n; ++i) {
    if (i == row) continue;
    X.row(j) = s.X.row(i);
    Z.row(j) = s.Z.row(i);
    y(j++) = s.y(i);
  }
  return Refit(s, std::move(X), std::move(Z), std::move(y));
}

// The classifier's data: at each point, the unit-box distance to the nearest
// point of the other class, positive where infeasible, negative where
// feasible (the header's signed distance; +1 / -1 while one class is empty).
Eigen::VectorXd SignedDistanceLabels(const UnitBox& box, const Eigen::MatrixXd& X,
                                     const std::vector<bool>& feasible) {
  const int n = X.rows();
  Eigen::VectorXd g(n);
  for (int i = 0; i < n; ++i) {
    double d = kInf;
    for (int j = 0; j < n; ++j) {
      if (feasible[j] != feasible[i]) {
        d = std::min(d, (box.ToUnit(X.row(i).transpose()) - box.ToUnit(X.row(j).transpose())).norm());
      }
    }
    if (!std::isfinite(d)) d = 1;
    g(i) = feasible[i] ? -d : d;
  }
  return g;
}

// P(label <= 0) of a classifier.
double Feasibility(const Scalar& c, const Eigen::VectorXd& x) {
  const SurrogatePrediction p = c.Predict(x);
  const double sd = std::sqrt(std::max(p.variance, 0.0));
  if (!(sd > 0)) return p.mean <= 0 ? 1.0 : 0.0;
  return NormalCdf(-p.mean / sd);
}

struct Prediction {
  double mean = kNaN, sd = kNaN, ei = 0;
};

// The fitted model of one iteration (kSingle or kCases).
class Model {
 public:
  // plain: the inputs of the classifiers and of kSingle's objective; powers:
  // those of the case powers.
  Model(const OptimizerProblem& problem, const OptimizerOptions& options,
        std::shared_ptr<const Inputs> plain, std::shared_ptr<const Inputs> powers,
        const std::vector<OptimizerSample>& samples)
      : problem_(problem), options_(options), powers_(powers) {
    const UnitBox& box = plain->box;
    const int d = box.lower.size();
    const int n = samples.size();
    Eigen::MatrixXd Xa(n, d);
    std::vector<bool> finite_flag(n);
    std::vector<int> finite;
    for (int i = 0; i < n; ++i) {
      Xa.row(i) = samples[i].x.transpose();
      finite_flag[i] = std::isfinite(samples[i].outcome.objective);
      if (finite_flag[i]) finite.push_back(i);
    }
    const Eigen::VectorXd label = SignedDistanceLabels(box, Xa, finite_flag);
    if (options.model == OptimizerModel::kSingle) {
      Eigen::MatrixXd X(finite.size(), d);
      Eigen::VectorXd y(finite.size());
      for (size_t j = 0; j < finite.size(); ++j) {
        X.row(j) = samples[finite[j]].x.transpose();
        y(j) = samples[finite[j]].outcome.objective;
      }
      objective_ = FitScalar(options.surrogate, plain, X, y);
      if (int(finite.size()) < n) classifier_ = FitScalar(options.surrogate, plain, Xa, label, true);
      return;
    }
    const int K = problem.case_weights.size();
    cases_.resize(K);
    for (int k = 0; k < K; ++k) {
      Case& c = cases_[k];
      std::vector<int> ok;
      std::vector<bool> flag(n);
      for (int i = 0; i < n; ++i) {
        flag[i] = samples[i].outcome.case_feasible[k];
        if (flag[i]) ok.push_back(i);
      }
      const Eigen::VectorXd lab = SignedDistanceLabels(box, Xa, flag);
      c.state = ok.empty() ? Case::kNone : int(ok.size()) == n ? Case::kAll : Case::kMixed;
      if (c.state == Case::kNone) continue;
      Eigen::MatrixXd X(ok.size(), d);
      Eigen::VectorXd y(ok.size());
      for (size_t j = 0; j < ok.size(); ++j) {
        X.row(j) = samples[ok[j]].x.transpose();
        y(j) = samples[ok[j]].outcome.case_value[k];
      }
      c.rows = ok;
      c.power = FitScalar(options.surrogate, powers, X, y);
      if (c.state == Case::kMixed) c.label = FitScalar(options.surrogate, plain, Xa, lab, true);
    }
  }

  // The prediction of f at x and EI over `fstar`.
  Prediction Predict(const Eigen::VectorXd& x, double fstar) const {
    Prediction p;
    if (options_.model == OptimizerModel::kSingle) {
      const SurrogatePrediction s = objective_.Predict(x);
      p.mean = s.mean;
      p.sd = std::sqrt(std::max(s.variance, 0.0));
      p.ei = ExpectedImprovement(fstar, p.mean, p.sd);
      if (classifier_.X.rows()) p.ei *= Feasibility(classifier_, x);
      return p;
    }
    const double N = problem_.numerator(x);
    const int K = cases_.size();
    double m0 = 0, v0 = 0;  // the certain cases
    std::vector<double> pf, mu, var;
    const Eigen::VectorXd z = powers_->Of(x);  // the power surrogates' inputs
    for (int k = 0; k < K; ++k) {
      const Case& c = cases_[k];
      if (c.state == Case::kNone) continue;
      const SurrogatePrediction s = c.power.At(z);
      const double w = problem_.case_weights[k];
      const double f = c.state == Case::kAll ? 1.0 : Feasibility(c.label, x);
      const double vk = std::max(s.variance, 0.0);
      if (f > 1 - 1e-9 || f < 1e-9 || int(pf.size()) >= 10) {
        if (f >= 0.5) {
          m0 += w * s.mean;
          v0 += w * w * vk;
        }
        continue;
      }
      pf.push_back(f);
      mu.push_back(w * s.mean);
      var.push_back(w * w * vk);
    }
    const int M = pf.size();
    double best_pi = -1;
    for (int c = 0; c < (1 << M); ++c) {
      double pi = 1, m = m0, v = v0;
      for (int j = 0; j < M; ++j) {
        if (c & (1 << j)) {
          pi *= pf[j];
          m += mu[j];
          v += var[j];
        } else {
          pi *= 1 - pf[j];
        }
      }
      const double s = std::sqrt(v);
      p.ei += pi * ImprovementOfEnergy(fstar, N, m, s);
      if (pi > best_pi) {
        best_pi = pi;
        p.mean = m > 0 ? N / m : kInf;
        p.sd = m > 0 ? N * s / (m * m) : kInf;
      }
    }
    return p;
  }

  // Kriging believer: the model as if f at x were its prediction.
  void Believe(const Eigen::VectorXd& x, const Prediction& p) {
    if (options_.model == OptimizerModel::kSingle) {
      if (std::isfinite(p.mean)) objective_ = WithPoint(objective_, x, p.mean);
      return;
    }
    for (Case& c : cases_) {
      if (c.state == Case::kNone) continue;
      const double g = c.state == Case::kMixed ? c.label.Predict(x).mean : -1.0;
      const bool feasible = g <= 0;
      if (c.state == Case::kMixed) c.label = WithPoint(c.label, x, g);
      if (feasible) c.power = WithPoint(c.power, x, c.power.Predict(x).mean);
    }
  }

  // The classifier's mean for case k (kMixed cases; else nullopt).
  // The classifier's mean at x: of case k's verdict (kCases), of "some
  // energy" for k = -1 (kSingle); nullopt where there is none.
  std::optional<double> LabelMean(int k, const Eigen::VectorXd& x) const {
    if (options_.model == OptimizerModel::kSingle) {
      if (k != -1 || !classifier_.X.rows()) return std::nullopt;
      return classifier_.Predict(x).mean;
    }
    if (k < 0 || cases_[k].state != Case::kMixed) return std::nullopt;
    return cases_[k].label.Predict(x).mean;
  }

  // kSingle: the objective surrogate's mean at x.
  double ObjectiveMean(const Eigen::VectorXd& x) const { return objective_.Predict(x).mean; }

  // The leave-one-out root mean square error (header).
  OptimizerResult::FitHealth Health() const {
    OptimizerResult::FitHealth h;
    h.min_rcond = kNaN;
    const auto add = [&](const Scalar& sc) {
      if (!sc.model) return;
      const SurrogateFitReport& r = sc.model->report();
      ++h.surrogates;
      h.nugget_raised += r.nugget_raised ? 1 : 0;
      h.merged_duplicates += r.merged_duplicates;
      h.max_nugget = std::max(h.max_nugget, r.nugget);
      h.min_rcond = std::isnan(h.min_rcond) ? r.rcond : std::min(h.min_rcond, r.rcond);
    };
    add(objective_);
    add(classifier_);
    for (const Case& c : cases_) {
      add(c.power);
      add(c.label);
    }
    return h;
  }

  double LooRmse(const std::vector<OptimizerSample>& samples) const {
    double sum = 0;
    int count = 0;
    if (options_.model == OptimizerModel::kSingle) {
      if (objective_.y.size() < 3) return kNaN;
      for (int j = 0; j < objective_.y.size(); ++j) {
        const double r = objective_.y(j) -
                         WithoutRow(objective_, j).At(objective_.Z.row(j).transpose()).mean;
        sum += r * r;
        ++count;
      }
      return std::sqrt(sum / count);
    }
    for (size_t i = 0; i < samples.size(); ++i) {
      const Outcome& o = samples[i].outcome;
      if (!std::isfinite(o.objective)) continue;
      double e = 0;
      for (size_t k = 0; k < cases_.size(); ++k) {
        if (!o.case_feasible[k]) continue;
        const Case& c = cases_[k];
        const auto at = std::find(c.rows.begin(), c.rows.end(), int(i));
        const int row = at - c.rows.begin();
        const double value =
            c.rows.size() > 1 ? WithoutRow(c.power, row).At(c.power.Z.row(row).transpose()).mean : c.power.y(row);
        e += problem_.case_weights[k] * value;
      }
      if (!(e > 0)) continue;
      const double r = o.objective - problem_.numerator(samples[i].x) / e;
      sum += r * r;
      ++count;
    }
    return count >= 3 ? std::sqrt(sum / count) : kNaN;
  }

 private:
  struct Case {
    enum State { kAll, kNone, kMixed } state = kNone;
    std::vector<int> rows;  // samples in `power`'s data
    Scalar power, label;
  };
  const OptimizerProblem& problem_;
  const OptimizerOptions& options_;
  std::shared_ptr<const Inputs> powers_;
  Scalar objective_, classifier_;  // kSingle
  std::vector<Case> cases_;        // kCases
};

// The known constraint, each point checked once.
class Admissible {
 public:
  explicit Admissible(const std::function<bool(const Eigen::VectorXd&)>& f) : f_(f) {}
  bool operator()(const Eigen::VectorXd& x) {
    if (!f_) return true;
    std::vector<double> key(x.data(), x.data() + x.size());
    const auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    const bool ok = f_(x);
    cache_.emplace(std::move(key), ok);
    return ok;
  }

 private:
  const std::function<bool(const Eigen::VectorXd&)>& f_;
  std::map<std::vector<double>, bool> cache_;
};

double MinDistance(const std::vector<Eigen::VectorXd>& sites, const Eigen::VectorXd& u) {
  double d = kInf;
  for (const auto& s : sites) d = std::min(d, (s - u).norm());
  return d;
}

void Check(bool ok, const std::string& message) {
  if (!ok) throw InputError("optimizer: " + message);
}

}  // namespace

OptimizerSurrogate ParseOptimizerSurrogate(const std::string& name) {
  if (name == "kriging") return OptimizerSurrogate::kKriging;
  if (name == "rbf") return OptimizerSurrogate::kRbf;
  throw InputError("expected kriging or rbf, got '" + name + "'");
}

Eigen::MatrixXd GridDesign(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int n1,
                           int n2) {
  if (lower.size() != 2 || upper.size() != 2 || n1 < 1 || n2 < 1) {
    throw InputError("grid design: a 2-D box and counts >= 1 expected");
  }
  const std::vector<double> a = AxisGrid{lower(0), upper(0), n1}.Values();
  const std::vector<double> b = AxisGrid{lower(1), upper(1), n2}.Values();
  Eigen::MatrixXd X(n1 * n2, 2);
  for (int i = 0; i < n1; ++i) {
    for (int j = 0; j < n2; ++j) X.row(i * n2 + j) << a[i], b[j];
  }
  return X;
}

Eigen::MatrixXd LatinHypercube(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                               int n, std::uint64_t seed) {
  if (n < 2 || lower.size() != upper.size() || lower.size() == 0) {
    throw InputError("Latin hypercube: n >= 2 points in a box expected, got " +
                     std::to_string(n));
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int d = lower.size();
  Eigen::MatrixXd X(n, d);
  for (int k = 0; k < d; ++k) {
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    for (int i = n - 1; i > 0; --i) {
      std::swap(perm[i], perm[std::uniform_int_distribution<int>(0, i)(rng)]);
    }
    for (int i = 0; i < n; ++i) {
      X(i, k) = lower(k) + (upper(k) - lower(k)) * (perm[i] + unit(rng)) / n;
    }
  }
  return X;
}

OptimizerResult RunOptimizer(const OptimizerProblem& problem, const OptimizerOptions& options) {
  const int d = problem.lower.size();
  Check(d >= 1 && problem.upper.size() == d && problem.lower.allFinite() &&
            problem.upper.allFinite() && ((problem.upper - problem.lower).array() > 0).all(),
        "the box needs lower < upper, finite");
  Check(options.budget >= 1, "budget must be >= 1");
  Check(options.batch >= 1, "batch must be >= 1");
  Check(options.tolerance > 0 && std::isfinite(options.tolerance), "tolerance must be > 0");
  Check(options.initial.rows() >= 1 && options.initial.cols() == d,
        "the initial design needs >= 1 point of dimension " + std::to_string(d));
  Check(bool(problem.evaluate), "no evaluate function");
  const bool cases = options.model == OptimizerModel::kCases;
  const int K = problem.case_weights.size();
  if (cases) {
    Check(bool(problem.numerator) && K >= 1, "the cases model needs a numerator and weights");
    for (double w : problem.case_weights) Check(w > 0 && std::isfinite(w), "case weights must be > 0");
  }
  const UnitBox box = UnitBox::FromData(problem.lower, problem.upper, Eigen::MatrixXd(0, d));
  Admissible admissible(problem.admissible);

  OptimizerResult result;
  result.objective = kInf;
  result.max_ei = kNaN;
  std::vector<OptimizerSample>& samples = result.history;
  std::vector<Eigen::VectorXd> sites;  // unit box
  int best = -1;
  int finite = 0;  // evaluations with a finite f

  const auto evaluate = [&](const std::vector<Eigen::VectorXd>& xs,
                            const std::vector<Prediction>& preds, int iteration) {
    const std::vector<Outcome> out = problem.evaluate(xs);
    if (out.size() != xs.size()) throw std::logic_error("optimizer: evaluate returned a wrong count");
    for (size_t i = 0; i < xs.size(); ++i) {
      Check(!std::isnan(out[i].objective) && out[i].objective != -kInf,
            std::string("an outcome's objective is ") +
                (std::isnan(out[i].objective) ? "NaN" : "-infinity") +
                ", expected a number or +infinity (no energy)");
      if (cases) {
        Check(int(out[i].case_feasible.size()) == K && int(out[i].case_value.size()) == K,
              "an outcome has " + std::to_string(out[i].case_feasible.size()) +
                  " cases, expected " + std::to_string(K));
        const double n = problem.numerator(xs[i]);
        Check(n > 0, "the numerator must be > 0");
        double e = 0;
        for (int k = 0; k < K; ++k) {
          if (!out[i].case_feasible[k]) continue;
          Check(std::isfinite(out[i].case_value[k]),
                "a feasible case's value is " + std::to_string(out[i].case_value[k]));
          e += problem.case_weights[k] * out[i].case_value[k];
        }
        const double f = e > 0 ? n / e : kInf;
        Check(f == out[i].objective ||
                  std::abs(f - out[i].objective) <= 1e-9 * std::abs(out[i].objective),
              "an outcome's objective " + std::to_string(out[i].objective) +
                  " is not N / sum w_k P_k = " + std::to_string(f));
      }
      OptimizerSample s{iteration, xs[i], out[i], preds[i].mean, preds[i].sd, preds[i].ei};
      samples.push_back(s);
      sites.push_back(box.ToUnit(xs[i]));
      if (out[i].reused) ++result.reused;
      const double f = out[i].objective;
      if (std::isfinite(f)) ++finite;
      if (std::isfinite(f) && f < result.objective) {
        result.objective = f;
        best = samples.size() - 1;
      }
    }
  };
  const auto progress = [&](int iteration, double max_ei) {
    if (!options.on_progress) return;
    options.on_progress({iteration, int(samples.size()), result.objective, max_ei});
  };

  // Iteration 0: the admissible points of the initial design.
  {
    std::vector<Eigen::VectorXd> xs;
    for (int i = 0; i < options.initial.rows(); ++i) {
      const Eigen::VectorXd x = options.initial.row(i).transpose();
      Check(((x - problem.lower).array() >= 0).all() && ((problem.upper - x).array() >= 0).all(),
            "initial point " + std::to_string(i + 1) + " lies outside the box");
      if (!admissible(x)) {
        ++result.inadmissible_initial;
        continue;
      }
      xs.push_back(x);
    }
    Check(!xs.empty(), "no point of the initial design is admissible");
    Check(int(xs.size()) <= options.budget,
          "the initial design has " + std::to_string(xs.size()) +
              " admissible points, more than the budget of " + std::to_string(options.budget));
    evaluate(xs, std::vector<Prediction>(xs.size()), 0);
    progress(0, kNaN);
  }

  const MultistartOptions ms{options.candidates, options.refine, options.max_local_evaluations};
  const Eigen::MatrixXd candidates = SobolPoints(1, std::max(1, options.candidates), d);
  // The surrogates' inputs; the features' box spans their values over the
  // admissible candidates and the evaluated points, widened by 5 %.
  auto plain = std::make_shared<Inputs>();
  plain->box = box;
  std::shared_ptr<const Inputs> powers = plain;
  if (cases && problem.features) {
    std::vector<Eigen::VectorXd> fs;
    for (int i = 0; i < candidates.rows(); ++i) {
      const Eigen::VectorXd x = box.FromUnit(candidates.row(i).transpose());
      if (admissible(x)) fs.push_back(problem.features(x));
    }
    for (const OptimizerSample& smp : samples) fs.push_back(problem.features(smp.x));
    const int m = fs.front().size();
    Eigen::VectorXd lo = fs.front(), hi = fs.front();
    for (const Eigen::VectorXd& f : fs) {
      Check(f.size() == m && f.allFinite(), "the features must be finite, of one size");
      lo = lo.cwiseMin(f);
      hi = hi.cwiseMax(f);
    }
    const Eigen::VectorXd pad = 0.05 * (hi - lo).cwiseMax(1e-12);
    auto aug = std::make_shared<Inputs>();
    aug->features = problem.features;
    aug->box.lower.resize(d + m);
    aug->box.upper.resize(d + m);
    aug->box.lower << box.lower, lo - pad;
    aug->box.upper << box.upper, hi + pad;
    powers = aug;
  }
  // The admissible candidate farthest from `taken`, or nullopt.
  const auto explore = [&](const std::vector<Eigen::VectorXd>& taken) -> std::optional<Eigen::VectorXd> {
    std::vector<std::pair<double, int>> by;
    for (int i = 0; i < candidates.rows(); ++i) {
      by.emplace_back(-MinDistance(taken, candidates.row(i).transpose()), i);
    }
    std::sort(by.begin(), by.end());
    for (const auto& [negd, i] : by) {
      if (-negd < kMinSiteDistance) break;
      const Eigen::VectorXd u = candidates.row(i).transpose();
      if (admissible(box.FromUnit(u))) return u;
    }
    return std::nullopt;
  };

  const double w_cycle[] = {0.3, 0.5, 0.8, 0.95};
  int converged = 0;  // consecutive searches that met the stopping rule
  int rbf_pick = 0;
  for (int iteration = 1;; ++iteration) {
    if (int(samples.size()) >= options.budget) {
      result.stop_reason = "budget";
      break;
    }
    const int q = std::min(options.batch, options.budget - int(samples.size()));
    std::vector<Eigen::VectorXd> picks;  // data units
    std::vector<Prediction> preds;
    std::vector<Eigen::VectorXd> taken = sites;

    if (finite < kMinFinite) {  // too little to fit: explore
      for (int k = 0; k < q; ++k) {
        const auto u = explore(taken);
        if (!u) break;
        taken.push_back(*u);
        picks.push_back(box.FromUnit(*u));
        preds.push_back({});
      }
      if (picks.empty()) {
        result.stop_reason = "no_candidate";
        break;
      }
      evaluate(picks, preds, iteration);
      result.iterations = iteration;
      progress(iteration, kNaN);
      continue;
    }

    Model model(problem, options, plain, powers, samples);
    double fstar = result.objective;
    const double negligible = 1e-3 * options.tolerance * std::abs(result.objective);

    // The edge brackets (header), nearest first: the first unresolved one
    // proposes the point where its classifier crosses zero.
    std::optional<Eigen::VectorXd> edge;
    const OptimizerSample& inc = samples[best];
    std::vector<std::tuple<double, int, int>> brackets;  // distance, x_b, case (kSingle: -1)
    if (!cases) {
      for (size_t j = 0; j < samples.size(); ++j) {
        const OptimizerSample& s = samples[j];
        if (std::isfinite(s.outcome.objective)) continue;
        const double gain = inc.outcome.objective - model.ObjectiveMean(s.x);
        if (!(gain > options.tolerance * std::abs(inc.outcome.objective))) continue;
        brackets.emplace_back((sites[j] - sites[best]).norm(), j, -1);
      }
    } else {
      const double n_inc = problem.numerator(inc.x);
      for (size_t j = 0; j < samples.size(); ++j) {
        const OptimizerSample& s = samples[j];
        if (!(s.outcome.objective > inc.outcome.objective)) continue;
        const double n_j = problem.numerator(s.x);
        if (!(n_j < n_inc) || !(n_inc / n_j - 1 > options.tolerance)) continue;
        int first = -1;
        for (int k = 0; k < K && first < 0; ++k) {
          if (inc.outcome.case_feasible[k] && !s.outcome.case_feasible[k]) first = k;
        }
        if (first >= 0) brackets.emplace_back((sites[j] - sites[best]).norm(), j, first);
      }
    }
    std::sort(brackets.begin(), brackets.end());
    const auto verdict = [&](int i, int k) {
      return k < 0 ? std::isfinite(samples[i].outcome.objective)
                   : bool(samples[i].outcome.case_feasible[k]);
    };
    for (const auto& [dist, j, flip] : brackets) {
      // The edge near x_b: x_a, the evaluated point nearest to x_b (unit
      // box) where the verdict is kept (x* is one), and the segment
      // u(t) = u_a + t (u_b - u_a), t in [0, 1].
      int a = best;
      for (size_t i = 0; i < samples.size(); ++i) {
        if (verdict(i, flip) && (sites[i] - sites[j]).norm() < (sites[a] - sites[j]).norm()) {
          a = i;
        }
      }
      const Eigen::VectorXd ua = sites[a], dir = sites[j] - sites[a];
      const auto at = [&](double t) { return box.FromUnit(ua + t * dir); };
      // Resolved once a step across the edge at x_a cannot beat f* by the
      // tolerance.
      const double ratio =
          cases ? problem.numerator(samples[j].x) / problem.numerator(samples[a].x)
                : model.ObjectiveMean(samples[j].x) / model.ObjectiveMean(samples[a].x);
      const double promise = samples[a].outcome.objective * ratio;
      if (!(promise < fstar - options.tolerance * std::abs(fstar)) || dir.norm() < 1e-4) continue;
      const auto g = [&](double t) { return model.LabelMean(flip, at(t)).value_or(0.0); };
      double lo = 0, hi = 1, t = 0.5;
      if (g(lo) <= 0 && g(hi) > 0) {
        for (int it = 0; it < 50; ++it) {
          const double mid = 0.5 * (lo + hi);
          (g(mid) <= 0 ? lo : hi) = mid;
        }
        t = 0.5 * (lo + hi);
      }
      if (t < 0.01 || t > 0.99) t = 0.5;
      const Eigen::VectorXd x = at(t);
      if (admissible(x) && MinDistance(sites, box.ToUnit(x)) >= kMinSiteDistance) {
        edge = x;
        break;
      }
    }
    const bool edge_slot = edge && (q > 1 || iteration % 2 == 1);
    const int ei_picks = edge_slot ? q - 1 : q;

    const auto merit = [&](const Eigen::VectorXd& u, double fs) {
      if (MinDistance(taken, u) < kMinSiteDistance) return 0.0;
      const Eigen::VectorXd x = box.FromUnit(u);
      double ei;
      if (options.surrogate == OptimizerSurrogate::kKriging) {
        ei = model.Predict(x, fs).ei;
      } else {
        ei = std::max(fs - model.Predict(x, fs).mean, 0.0);
      }
      if (!(ei > negligible)) return 0.0;
      return admissible(x) ? ei : -1.0;
    };
    // Max EI over the box for the stopping rule (the first pick's, for kriging).
    const MultistartResult top = MaximizeOverUnitBox(
        [&](const Eigen::VectorXd& u) { return merit(u, fstar); }, d, ms);
    result.max_ei = std::max(top.merit, 0.0);
    // RBF: no variance, so a small degenerate EI says nothing of what is
    // unexplored; it runs to its budget.
    const bool small = options.surrogate == OptimizerSurrogate::kKriging &&
                       result.max_ei < options.tolerance * std::abs(result.objective) && !edge;
    converged = small ? converged + 1 : 0;
    if (converged == kConvergedIterations) {
      result.stop_reason = "tolerance";
      progress(iteration, result.max_ei);
      break;
    }

    for (int k = 0; k < ei_picks; ++k) {
      Eigen::VectorXd u;
      bool found = false;
      if (options.surrogate == OptimizerSurrogate::kKriging) {
        const MultistartResult r =
            k == 0 ? top
                   : MaximizeOverUnitBox([&](const Eigen::VectorXd& v) { return merit(v, fstar); },
                                         d, ms);
        if (r.merit > 0) {
          u = r.u;
          found = true;
        }
      } else {
        // Regis & Shoemaker's weighted score over the admissible candidates.
        const double w = w_cycle[rbf_pick++ % 4];
        std::vector<int> ok;
        std::vector<double> s, dist;
        for (int i = 0; i < candidates.rows(); ++i) {
          const Eigen::VectorXd v = candidates.row(i).transpose();
          const double dd = MinDistance(taken, v);
          if (dd < kMinSiteDistance) continue;
          const double mean = model.Predict(box.FromUnit(v), fstar).mean;
          if (!std::isfinite(mean) || !admissible(box.FromUnit(v))) continue;
          ok.push_back(i);
          s.push_back(mean);
          dist.push_back(dd);
        }
        if (!ok.empty()) {
          const auto [smin, smax] = std::minmax_element(s.begin(), s.end());
          const auto [dmin, dmax] = std::minmax_element(dist.begin(), dist.end());
          const double sr = *smax - *smin, dr = *dmax - *dmin;
          double best_score = kInf;
          for (size_t j = 0; j < ok.size(); ++j) {
            const double score = w * (sr > 0 ? (s[j] - *smin) / sr : 0) +
                                 (1 - w) * (dr > 0 ? (*dmax - dist[j]) / dr : 0);
            if (score < best_score) {
              best_score = score;
              u = candidates.row(ok[j]).transpose();
            }
          }
          found = true;
        }
      }
      if (!found) {
        const auto e = explore(taken);
        if (!e) break;
        u = *e;
      }
      const Eigen::VectorXd x = box.FromUnit(u);
      Prediction p = model.Predict(x, fstar);
      if (options.surrogate == OptimizerSurrogate::kRbf) p.ei = std::max(fstar - p.mean, 0.0);
      picks.push_back(x);
      preds.push_back(p);
      taken.push_back(u);
      if (k + 1 < ei_picks || edge_slot) {
        model.Believe(x, p);
        if (std::isfinite(p.mean)) fstar = std::min(fstar, p.mean);
      }
    }
    if (edge_slot && MinDistance(taken, box.ToUnit(*edge)) >= kMinSiteDistance) {
      Prediction p = model.Predict(*edge, fstar);
      if (options.surrogate == OptimizerSurrogate::kRbf) p.ei = std::max(fstar - p.mean, 0.0);
      picks.push_back(*edge);
      preds.push_back(p);
    }
    if (picks.empty()) {
      result.stop_reason = "no_candidate";
      break;
    }
    evaluate(picks, preds, iteration);
    result.iterations = iteration;
    progress(iteration, result.max_ei);
  }

  if (best >= 0) {
    result.x = samples[best].x;
    auto model = std::make_shared<const Model>(problem, options, plain, powers, samples);
    result.loo_rmse = model->LooRmse(samples);
    result.fits = model->Health();
    const double fstar = result.objective;
    result.predict = [model, fstar](const Eigen::VectorXd& x) {
      return model->Predict(x, fstar).mean;
    };
  } else {
    result.loo_rmse = kNaN;
  }
  return result;
}

}  // namespace fowtccd
