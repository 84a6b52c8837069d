#include "core/outer/internal/optimizer_steps.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

#include "core/util/error.h"
#include "surrogate/expected_improvement.h"
#include "surrogate/kriging.h"
#include "surrogate/rbf_interpolator.h"

namespace fowtccd::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n, to 1e-15).
struct GaussLegendre {
  std::vector<double> x, w;
  explicit GaussLegendre(int n) : x(n), w(n) {
    constexpr int kMaxNewton = 100;
    constexpr double kNodeTolerance = 1e-15;
    for (int i = 0; i < n; ++i) {
      double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
      for (int it = 0; it < kMaxNewton; ++it) {
        double p0 = 1, p1 = 0;
        for (int j = 0; j < n; ++j) {
          const double p2 = p1;
          p1 = p0;
          p0 = ((2.0 * j + 1) * z * p1 - j * p2) / (j + 1);
        }
        dp = n * (z * p0 - p1) / (z * z - 1);
        const double dz = p0 / dp;
        z -= dz;
        if (std::abs(dz) < kNodeTolerance) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
  }
};
const GaussLegendre& EnergyQuadrature() {
  static const GaussLegendre gl(kEnergyQuadratureNodes);
  return gl;
}

void Check(bool ok, const std::string& message) {
  if (!ok) throw InputError("optimizer: " + message);
}

std::unique_ptr<Surrogate> NewSurrogate(OptimizerSurrogate kind, const UnitBox& box,
                                        bool classifier) {
  if (kind == OptimizerSurrogate::kKriging) {
    KrigingOptions o;
    o.lower = box.lower;
    o.upper = box.upper;
    o.starts = kKrigingStarts;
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

// The same surrogate on (X, Z, y), hyperparameters held.
ScalarFit Refit(const ScalarFit& s, Eigen::MatrixXd X, Eigen::MatrixXd Z, Eigen::VectorXd y) {
  ScalarFit r;
  r.inputs = s.inputs;
  r.X = std::move(X);
  r.Z = std::move(Z);
  r.y = std::move(y);
  r.constant = r.y.size() ? r.y.mean() : 0.0;
  if (s.model && r.y.size() >= kMinSurrogateSites) {
    try {
      r.model = s.model->RefitWithSameHyperparameters(r.Z, r.y);
    } catch (const std::invalid_argument&) {
      r.fit_failed = true;  // too few distinct or collinear sites: the mean
    }
  }
  return r;
}

ScalarFit WithoutRow(const ScalarFit& s, int row) {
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

// P(label <= 0) of a classifier.
double Feasibility(const ScalarFit& c, const Eigen::VectorXd& x) {
  const SurrogatePrediction p = c.Predict(x);
  const double sd = std::sqrt(std::max(p.variance, 0.0));
  if (!(sd > 0)) return p.mean <= 0 ? 1.0 : 0.0;
  return NormalCdf(-p.mean / sd);
}

}  // namespace

double MinDistance(const std::vector<Eigen::VectorXd>& sites, const Eigen::VectorXd& u) {
  double d = kInf;
  for (const auto& s : sites) d = std::min(d, (s - u).norm());
  return d;
}

double CaseEnergyImprovement(double fstar, double numerator, double m, double s) {
  if (!(m > 0) && !(s > 0)) return 0;
  if (!(s > kDegenerateSdFraction * std::abs(m))) {
    return m > 0 ? std::max(fstar - numerator / m, 0.0) : 0.0;
  }
  if (!(fstar > 0)) return 0;
  const double e0 = numerator / fstar;
  const double a = std::max(e0, m - kTailSigmas * s), b = m + kTailSigmas * s;
  if (!(a < b)) return 0;
  const GaussLegendre& gl = EnergyQuadrature();
  double sum = 0;
  for (size_t i = 0; i < gl.x.size(); ++i) {
    const double e = 0.5 * (a + b) + 0.5 * (b - a) * gl.x[i];
    const double z = (e - m) / s;
    sum += gl.w[i] * (fstar - numerator / e) * std::exp(-0.5 * z * z);
  }
  return std::max(0.0, 0.5 * (b - a) * sum / (s * std::sqrt(2 * M_PI)));
}

Eigen::VectorXd SurrogateInputs::Of(const Eigen::VectorXd& x) const {
  if (!features) return x;
  const Eigen::VectorXd f = features(x);
  Eigen::VectorXd z(x.size() + f.size());
  z << x, f;
  return z;
}

Eigen::MatrixXd SurrogateInputs::OfRows(const Eigen::MatrixXd& X) const {
  if (!features) return X;
  Eigen::MatrixXd Z(X.rows(), box.lower.size());
  for (int i = 0; i < X.rows(); ++i) Z.row(i) = Of(X.row(i).transpose()).transpose();
  return Z;
}

std::shared_ptr<const SurrogateInputs> FeatureInputs(const OptimizerProblem& problem,
                                                     const UnitBox& box,
                                                     const std::vector<Eigen::VectorXd>& points) {
  const int d = box.lower.size();
  std::vector<Eigen::VectorXd> fs;
  for (const Eigen::VectorXd& x : points) fs.push_back(problem.features(x));
  const int m = fs.front().size();
  Eigen::VectorXd lo = fs.front(), hi = fs.front();
  for (const Eigen::VectorXd& f : fs) {
    Check(f.size() == m && f.allFinite(), "the features must be finite, of one size");
    lo = lo.cwiseMin(f);
    hi = hi.cwiseMax(f);
  }
  const Eigen::VectorXd pad = kFeaturePad * (hi - lo).cwiseMax(kFeatureMinSpan);
  auto aug = std::make_shared<SurrogateInputs>();
  aug->features = problem.features;
  aug->box.lower.resize(d + m);
  aug->box.upper.resize(d + m);
  aug->box.lower << box.lower, lo - pad;
  aug->box.upper << box.upper, hi + pad;
  return aug;
}

SurrogatePrediction ScalarFit::At(const Eigen::VectorXd& z) const {
  if (model) return model->Predict(z);
  return {constant, 0.0};
}

ScalarFit FitScalar(OptimizerSurrogate kind, std::shared_ptr<const SurrogateInputs> inputs,
                    const Eigen::MatrixXd& X, const Eigen::VectorXd& y, bool classifier) {
  ScalarFit s;
  s.inputs = inputs;
  s.X = X;
  s.Z = inputs->OfRows(X);
  s.y = y;
  if (!y.allFinite()) throw std::logic_error("optimizer: a surrogate's data is not finite");
  s.constant = y.size() ? y.mean() : 0.0;
  if (y.size() >= kMinSurrogateSites) {
    auto m = NewSurrogate(kind, inputs->box, classifier);
    try {
      m->Fit(s.Z, y);
      s.model = std::move(m);
    } catch (const std::invalid_argument&) {
      s.fit_failed = true;  // too few distinct or collinear sites: the mean
    }
  }
  return s;
}

ScalarFit WithPoint(const ScalarFit& s, const Eigen::VectorXd& x, double value) {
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

double LeaveOneOutMean(const ScalarFit& s, int row) {
  return WithoutRow(s, row).At(s.Z.row(row).transpose()).mean;
}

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

IterationModel::IterationModel(const OptimizerProblem& problem, const OptimizerOptions& options,
                               std::shared_ptr<const SurrogateInputs> plain,
                               std::shared_ptr<const SurrogateInputs> powers,
                               const std::vector<OptimizerSample>& samples)
    : problem_(problem), options_(options), plain_(plain), powers_(powers) {
  const int d = plain->box.lower.size();
  const int n = samples.size();
  Eigen::MatrixXd Xa(n, d);
  for (int i = 0; i < n; ++i) Xa.row(i) = samples[i].x.transpose();
  if (options.model == OptimizerModel::kCases) {
    FitCases(samples, Xa);
    return;
  }
  std::vector<bool> finite_flag(n);
  std::vector<int> finite;
  for (int i = 0; i < n; ++i) {
    finite_flag[i] = std::isfinite(samples[i].outcome.objective);
    if (finite_flag[i]) finite.push_back(i);
  }
  Eigen::MatrixXd X(finite.size(), d);
  Eigen::VectorXd y(finite.size());
  for (size_t j = 0; j < finite.size(); ++j) {
    X.row(j) = samples[finite[j]].x.transpose();
    y(j) = samples[finite[j]].outcome.objective;
  }
  objective_ = FitScalar(options.surrogate, plain, X, y);
  if (int(finite.size()) < n) {
    const Eigen::VectorXd label = SignedDistanceLabels(plain->box, Xa, finite_flag);
    classifier_ = FitScalar(options.surrogate, plain, Xa, label, true);
  }
}

void IterationModel::FitCases(const std::vector<OptimizerSample>& samples,
                              const Eigen::MatrixXd& Xa) {
  const int n = samples.size(), d = Xa.cols();
  const int K = problem_.case_weights.size();
  cases_.resize(K);
  for (int k = 0; k < K; ++k) {
    Case& c = cases_[k];
    std::vector<int> ok;
    std::vector<bool> flag(n);
    for (int i = 0; i < n; ++i) {
      flag[i] = samples[i].outcome.case_feasible[k];
      if (flag[i]) ok.push_back(i);
    }
    c.state = ok.empty() ? Case::kNone : int(ok.size()) == n ? Case::kAll : Case::kMixed;
    if (c.state == Case::kNone) continue;
    Eigen::MatrixXd X(ok.size(), d);
    Eigen::VectorXd y(ok.size());
    for (size_t j = 0; j < ok.size(); ++j) {
      X.row(j) = samples[ok[j]].x.transpose();
      y(j) = samples[ok[j]].outcome.case_value[k];
    }
    c.rows = ok;
    c.power = FitScalar(options_.surrogate, powers_, X, y);
    if (c.state == Case::kMixed) {
      const Eigen::VectorXd lab = SignedDistanceLabels(plain_->box, Xa, flag);
      c.label = FitScalar(options_.surrogate, plain_, Xa, lab, true);
    }
  }
}

Prediction IterationModel::Predict(const Eigen::VectorXd& x, double fstar) const {
  if (options_.model == OptimizerModel::kCases) return PredictCases(x, fstar);
  Prediction p;
  const SurrogatePrediction s = objective_.Predict(x);
  p.mean = s.mean;
  p.sd = std::sqrt(std::max(s.variance, 0.0));
  p.ei = ExpectedImprovement(fstar, p.mean, p.sd);
  if (classifier_.X.rows()) p.ei *= Feasibility(classifier_, x);
  return p;
}

Prediction IterationModel::PredictCases(const Eigen::VectorXd& x, double fstar) const {
  Prediction p;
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
    if (f > 1 - kCertainVerdict || f < kCertainVerdict || int(pf.size()) >= kMaxUncertainCases) {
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
    p.ei += pi * CaseEnergyImprovement(fstar, N, m, s);
    if (pi > best_pi) {
      best_pi = pi;
      p.mean = m > 0 ? N / m : kInf;
      p.sd = m > 0 ? N * s / (m * m) : kInf;
    }
  }
  return p;
}

void IterationModel::Believe(const Eigen::VectorXd& x, const Prediction& p) {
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

std::optional<double> IterationModel::LabelMean(int k, const Eigen::VectorXd& x) const {
  if (options_.model == OptimizerModel::kSingle) {
    if (k != -1 || !classifier_.X.rows()) return std::nullopt;
    return classifier_.Predict(x).mean;
  }
  if (k < 0 || cases_[k].state != Case::kMixed) return std::nullopt;
  return cases_[k].label.Predict(x).mean;
}

OptimizerResult::FitHealth IterationModel::Health() const {
  OptimizerResult::FitHealth h;
  h.min_rcond = kNaN;
  const auto add = [&](const ScalarFit& sc) {
    h.failed_fits += sc.fit_failed ? 1 : 0;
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

double IterationModel::LooRmse(const std::vector<OptimizerSample>& samples) const {
  double sum = 0;
  int count = 0;
  if (options_.model == OptimizerModel::kSingle) {
    if (objective_.y.size() < kMinSurrogateSites) return kNaN;
    for (int j = 0; j < objective_.y.size(); ++j) {
      const double r = objective_.y(j) - LeaveOneOutMean(objective_, j);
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
      const int row = std::find(c.rows.begin(), c.rows.end(), int(i)) - c.rows.begin();
      // A case with one site has nothing left to predict it from: its own value.
      const double value = c.rows.size() > 1 ? LeaveOneOutMean(c.power, row) : c.power.y(row);
      e += problem_.case_weights[k] * value;
    }
    if (!(e > 0)) continue;
    const double r = o.objective - problem_.numerator(samples[i].x) / e;
    sum += r * r;
    ++count;
  }
  return count >= kMinSurrogateSites ? std::sqrt(sum / count) : kNaN;
}

bool AdmissibleCache::operator()(const Eigen::VectorXd& x) {
  if (!f_) return true;
  std::vector<double> key(x.data(), x.data() + x.size());
  const auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  const bool ok = f_(x);
  cache_.emplace(std::move(key), ok);
  return ok;
}

void ValidateOutcome(const OptimizerProblem& problem, bool cases, const Eigen::VectorXd& x,
                     const Outcome& out) {
  Check(!std::isnan(out.objective) && out.objective != -kInf,
        std::string("an outcome's objective is ") +
            (std::isnan(out.objective) ? "NaN" : "-infinity") +
            ", expected a number or +infinity (no energy)");
  if (!cases) return;
  const int K = problem.case_weights.size();
  Check(int(out.case_feasible.size()) == K && int(out.case_value.size()) == K,
        "an outcome has " + std::to_string(out.case_feasible.size()) + " cases, expected " +
            std::to_string(K));
  const double n = problem.numerator(x);
  Check(n > 0, "the numerator must be > 0");
  double e = 0;
  for (int k = 0; k < K; ++k) {
    if (!out.case_feasible[k]) continue;
    Check(std::isfinite(out.case_value[k]),
          "a feasible case's value is " + std::to_string(out.case_value[k]));
    e += problem.case_weights[k] * out.case_value[k];
  }
  const double f = e > 0 ? n / e : kInf;
  Check(f == out.objective ||
            std::abs(f - out.objective) <= kObjectiveConsistency * std::abs(out.objective),
        "an outcome's objective " + std::to_string(out.objective) +
            " is not N / sum w_k P_k = " + std::to_string(f));
}

std::optional<Eigen::VectorXd> FarthestCandidate(
    const Eigen::MatrixXd& candidates, const std::vector<Eigen::VectorXd>& taken,
    const std::function<bool(const Eigen::VectorXd& u)>& admissible) {
  std::vector<std::pair<double, int>> by;
  for (int i = 0; i < candidates.rows(); ++i) {
    by.emplace_back(-MinDistance(taken, candidates.row(i).transpose()), i);
  }
  std::sort(by.begin(), by.end());
  for (const auto& [negd, i] : by) {
    if (-negd < kMinSiteDistance) break;
    const Eigen::VectorXd u = candidates.row(i).transpose();
    if (admissible(u)) return u;
  }
  return std::nullopt;
}

std::vector<EdgeBracket> FindEdgeBrackets(const EdgeContext& c) {
  std::vector<EdgeBracket> brackets;
  const OptimizerSample& inc = c.samples[c.best];
  const double tolerance = c.options.tolerance;
  if (c.options.model == OptimizerModel::kSingle) {
    for (size_t j = 0; j < c.samples.size(); ++j) {
      const OptimizerSample& s = c.samples[j];
      if (std::isfinite(s.outcome.objective)) continue;
      const double gain = inc.outcome.objective - c.model.ObjectiveMean(s.x);
      if (!(gain > tolerance * std::abs(inc.outcome.objective))) continue;
      brackets.push_back({(c.sites[j] - c.sites[c.best]).norm(), int(j), -1});
    }
  } else {
    const int K = c.problem.case_weights.size();
    const double n_inc = c.problem.numerator(inc.x);
    for (size_t j = 0; j < c.samples.size(); ++j) {
      const OptimizerSample& s = c.samples[j];
      if (!(s.outcome.objective > inc.outcome.objective)) continue;
      const double n_j = c.problem.numerator(s.x);
      if (!(n_j < n_inc) || !(n_inc / n_j - 1 > tolerance)) continue;
      int first = -1;
      for (int k = 0; k < K && first < 0; ++k) {
        if (inc.outcome.case_feasible[k] && !s.outcome.case_feasible[k]) first = k;
      }
      if (first >= 0) brackets.push_back({(c.sites[j] - c.sites[c.best]).norm(), int(j), first});
    }
  }
  std::sort(brackets.begin(), brackets.end(), [](const EdgeBracket& a, const EdgeBracket& b) {
    return std::tie(a.distance, a.lost, a.verdict_case) <
           std::tie(b.distance, b.lost, b.verdict_case);
  });
  return brackets;
}

std::optional<Eigen::VectorXd> EdgeProposal(const EdgeContext& c,
                                            const std::vector<EdgeBracket>& brackets,
                                            double fstar, AdmissibleCache* admissible) {
  const bool cases = c.options.model == OptimizerModel::kCases;
  const auto verdict = [&](int i, int k) {
    return k < 0 ? std::isfinite(c.samples[i].outcome.objective)
                 : bool(c.samples[i].outcome.case_feasible[k]);
  };
  for (const EdgeBracket& b : brackets) {
    const int j = b.lost, flip = b.verdict_case;
    // x_a, the evaluated point nearest to x_b (unit box) where the verdict
    // is kept (x* is one), and the segment u(t) = u_a + t (u_b - u_a).
    int a = c.best;
    for (size_t i = 0; i < c.samples.size(); ++i) {
      if (verdict(i, flip) && (c.sites[i] - c.sites[j]).norm() < (c.sites[a] - c.sites[j]).norm()) {
        a = i;
      }
    }
    const Eigen::VectorXd ua = c.sites[a], dir = c.sites[j] - c.sites[a];
    const auto at = [&](double t) { return c.box.FromUnit(ua + t * dir); };
    // Resolved once a step across the edge at x_a cannot beat f* by the
    // tolerance.
    const double ratio =
        cases ? c.problem.numerator(c.samples[j].x) / c.problem.numerator(c.samples[a].x)
              : c.model.ObjectiveMean(c.samples[j].x) / c.model.ObjectiveMean(c.samples[a].x);
    const double promise = c.samples[a].outcome.objective * ratio;
    if (!(promise < fstar - c.options.tolerance * std::abs(fstar)) ||
        dir.norm() < kResolvedBracketLength) {
      continue;
    }
    // Where the verdict's classifier crosses 0 (bisection), else the midpoint.
    const auto g = [&](double t) { return c.model.LabelMean(flip, at(t)).value_or(0.0); };
    double lo = 0, hi = 1, t = 0.5;
    if (g(lo) <= 0 && g(hi) > 0) {
      for (int it = 0; it < kEdgeBisections; ++it) {
        const double mid = 0.5 * (lo + hi);
        (g(mid) <= 0 ? lo : hi) = mid;
      }
      t = 0.5 * (lo + hi);
    }
    if (t < kEdgeEndFraction || t > 1 - kEdgeEndFraction) t = 0.5;
    const Eigen::VectorXd x = at(t);
    if ((*admissible)(x) && MinDistance(c.sites, c.box.ToUnit(x)) >= kMinSiteDistance) return x;
  }
  return std::nullopt;
}

std::optional<Eigen::VectorXd> RbfScorePick(
    const Eigen::MatrixXd& candidates, const std::vector<Eigen::VectorXd>& taken, double w,
    const std::function<double(const Eigen::VectorXd& u)>& predicted,
    const std::function<bool(const Eigen::VectorXd& u)>& admissible) {
  std::vector<int> ok;
  std::vector<double> s, dist;
  for (int i = 0; i < candidates.rows(); ++i) {
    const Eigen::VectorXd v = candidates.row(i).transpose();
    const double dd = MinDistance(taken, v);
    if (dd < kMinSiteDistance) continue;
    const double mean = predicted(v);
    if (!std::isfinite(mean) || !admissible(v)) continue;
    ok.push_back(i);
    s.push_back(mean);
    dist.push_back(dd);
  }
  if (ok.empty()) return std::nullopt;
  const auto [smin, smax] = std::minmax_element(s.begin(), s.end());
  const auto [dmin, dmax] = std::minmax_element(dist.begin(), dist.end());
  const double sr = *smax - *smin, dr = *dmax - *dmin;
  double best_score = kInf;
  Eigen::VectorXd u;
  for (size_t j = 0; j < ok.size(); ++j) {
    const double score = w * (sr > 0 ? (s[j] - *smin) / sr : 0) +
                         (1 - w) * (dr > 0 ? (*dmax - dist[j]) / dr : 0);
    if (score < best_score) {
      best_score = score;
      u = candidates.row(ok[j]).transpose();
    }
  }
  return u;
}

bool StopRule::Update(double max_ei, double fstar, bool bracket_open) {
  const bool met = max_ei < tolerance_ * std::abs(fstar) && !bracket_open;
  converged_ = met ? converged_ + 1 : 0;
  return converged_ >= kConvergedSearches;
}

}  // namespace fowtccd::internal
