#include "surrogate/expected_improvement.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

#include "surrogate/multistart.h"
#include "surrogate/unit_box.h"

namespace fowtccd {
namespace {

double Phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }
double phi(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI); }

struct Scorer {
  const Surrogate& model;
  double best;
  const UnitBox& box;
  const InfillOptions& opt;

  // Merit at unit-box point u; fills *p if given.
  double operator()(const Eigen::VectorXd& u, InfillPoint* p) const {
    const Eigen::VectorXd x = box.FromUnit(u.cwiseMax(0.0).cwiseMin(1.0));
    if (opt.admissible && !opt.admissible(x)) return -1.0;
    if (model.DistanceToNearestSite(x) < opt.min_site_distance) return 0.0;
    const SurrogatePrediction pr = model.Predict(x);
    const double sd = std::sqrt(pr.variance);
    const double ei = ExpectedImprovement(best, pr.mean, sd);
    double pf = 1.0;
    for (const Surrogate* g : opt.constraints) pf *= ProbabilityOfFeasibility(*g, x);
    const double merit = ei * pf;
    if (p) *p = {x, merit, ei, pf, pr.mean, sd};
    return std::isfinite(merit) ? merit : 0.0;
  }
};

}  // namespace

double ExpectedImprovement(double best, double mean, double sd) {
  const double gap = best - mean;
  if (!(sd > 0)) return std::max(gap, 0.0);
  const double z = gap / sd;
  return std::max(0.0, gap * Phi(z) + sd * phi(z));
}

double ProbabilityOfFeasibility(const Surrogate& constraint,
                                const Eigen::VectorXd& x) {
  const SurrogatePrediction p = constraint.Predict(x);
  const double sd = std::sqrt(p.variance);
  if (!(sd > 0)) return p.mean <= 0 ? 1.0 : 0.0;
  return Phi(-p.mean / sd);
}

InfillPoint MaximizeExpectedImprovement(const Surrogate& model, double best,
                                        const Eigen::VectorXd& lower,
                                        const Eigen::VectorXd& upper,
                                        const InfillOptions& options) {
  if (!model.fitted()) {
    throw std::invalid_argument("MaximizeExpectedImprovement: model not fitted");
  }
  const int d = lower.size();
  const UnitBox box = UnitBox::FromData(lower, upper, Eigen::MatrixXd(0, d));
  const Scorer score{model, best, box, options};
  const MultistartResult r = MaximizeOverUnitBox(
      [&](const Eigen::VectorXd& u) { return score(u, nullptr); }, d,
      {options.candidates, options.refine, options.max_local_evaluations});
  if (r.merit < 0) {
    throw std::runtime_error("MaximizeExpectedImprovement: no admissible candidate");
  }
  InfillPoint best_point;
  if (r.merit == 0) {  // EI underflows everywhere: explore
    double far = -1;
    for (int i = 0; i < r.candidates.rows(); ++i) {
      if (r.candidate_merit[i] < 0) continue;
      const Eigen::VectorXd u = r.candidates.row(i).transpose();
      const double dist = model.DistanceToNearestSite(box.FromUnit(u));
      if (dist > far) {
        far = dist;
        score(u, &best_point);
        best_point.x = box.FromUnit(u);
      }
    }
    return best_point;
  }
  score(r.u, &best_point);
  return best_point;
}

std::vector<InfillPoint> ProposeBatch(const Surrogate& model,
                                      const Eigen::MatrixXd& points,
                                      const Eigen::VectorXd& values, int q,
                                      const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper,
                                      const InfillOptions& options, BatchLie lie) {
  if (q < 1 || points.rows() != values.size() || values.size() == 0) {
    throw std::invalid_argument("ProposeBatch: need q >= 1 and matching, "
                                "non-empty points and values");
  }
  double best = values.minCoeff();
  double constant = 0;
  switch (lie) {
    case BatchLie::kMinimum: constant = values.minCoeff(); break;
    case BatchLie::kMean: constant = values.mean(); break;
    case BatchLie::kMaximum: constant = values.maxCoeff(); break;
    case BatchLie::kBeliever: break;
  }
  std::vector<InfillPoint> batch;
  std::unique_ptr<Surrogate> fantasy;
  Eigen::MatrixXd X = points;
  Eigen::VectorXd f = values;
  for (int k = 0; k < q; ++k) {
    const Surrogate& m = fantasy ? *fantasy : model;
    InfillPoint p = MaximizeExpectedImprovement(m, best, lower, upper, options);
    batch.push_back(p);
    if (k + 1 == q) break;
    const double value = lie == BatchLie::kBeliever ? p.mean : constant;
    X.conservativeResize(X.rows() + 1, Eigen::NoChange);
    X.row(X.rows() - 1) = p.x.transpose();
    f.conservativeResize(f.size() + 1);
    f(f.size() - 1) = value;
    best = std::min(best, value);
    fantasy = model.RefitWithSameHyperparameters(X, f);
  }
  return batch;
}

}  // namespace fowtccd
