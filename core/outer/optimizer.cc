#include "core/outer/optimizer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "core/outer/internal/optimizer_steps.h"
#include "core/util/error.h"
#include "surrogate/multistart.h"
#include "surrogate/sobol.h"
#include "surrogate/unit_box.h"

namespace fowtccd {
namespace {

using internal::AdmissibleCache;
using internal::IterationModel;
using internal::Prediction;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void Check(bool ok, const std::string& message) {
  if (!ok) throw InputError("optimizer: " + message);
}

// The n values of [lo, hi] with the arithmetic of AxisGrid::Values
// (core/config), the last exactly hi, so that a grid design's plants are
// the sweep's keys bit for bit.
std::vector<double> AxisValues(double lo, double hi, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = n == 1 ? lo : lo + (hi - lo) * i / (n - 1);
  if (n > 1) v.back() = hi;
  return v;
}

// One batch of proposals: the points, their predictions, and every site
// and pick so far (unit box).
struct Batch {
  std::vector<Eigen::VectorXd> picks;
  std::vector<Prediction> preds;
  std::vector<Eigen::VectorXd> taken;
};

// RunOptimizer's state and its steps (the header's loop).
class Loop {
 public:
  Loop(const OptimizerProblem& problem, const OptimizerOptions& options)
      : problem_(problem),
        options_(options),
        cases_(options.model == OptimizerModel::kCases),
        kriging_(options.surrogate == OptimizerSurrogate::kKriging),
        box_(UnitBox::FromData(problem.lower, problem.upper,
                               Eigen::MatrixXd(0, problem.lower.size()))),
        admissible_(problem.admissible),
        stop_rule_(options.tolerance) {
    result_.objective = kInf;
    result_.max_ei = kNaN;
  }

  OptimizerResult Run() {
    EvaluateInitialDesign();
    SetUpSearch();
    for (int iteration = 1;; ++iteration) {
      if (int(samples().size()) >= options_.budget) {
        result_.stop = OptimizerStop::kBudget;
        break;
      }
      const int q = std::min(options_.batch, options_.budget - int(samples().size()));
      const std::optional<OptimizerStop> stop =
          finite_ < internal::kMinFinite ? ExploreIteration(iteration, q)
                                         : InfillIteration(iteration, q);
      if (stop) {
        result_.stop = *stop;
        break;
      }
    }
    Finish();
    return std::move(result_);
  }

 private:
  std::vector<OptimizerSample>& samples() { return result_.history; }

  // Evaluates a batch, validates its outcomes, records them.
  void Evaluate(const std::vector<Eigen::VectorXd>& xs, const std::vector<Prediction>& preds,
                int iteration) {
    const std::vector<Outcome> out = problem_.evaluate(xs);
    if (out.size() != xs.size()) throw std::logic_error("optimizer: evaluate returned a wrong count");
    for (size_t i = 0; i < xs.size(); ++i) {
      internal::ValidateOutcome(problem_, cases_, xs[i], out[i]);
      samples().push_back({iteration, xs[i], out[i], preds[i].mean, preds[i].sd, preds[i].ei});
      sites_.push_back(box_.ToUnit(xs[i]));
      if (out[i].reused) ++result_.reused;
      const double f = out[i].objective;
      if (std::isfinite(f)) ++finite_;
      if (std::isfinite(f) && f < result_.objective) {
        result_.objective = f;
        best_ = samples().size() - 1;
      }
    }
  }

  void Progress(int iteration, double max_ei) {
    if (!options_.on_progress) return;
    options_.on_progress({iteration, int(samples().size()), result_.objective, max_ei});
  }

  // Iteration 0: the admissible points of the initial design.
  void EvaluateInitialDesign() {
    std::vector<Eigen::VectorXd> xs;
    for (int i = 0; i < options_.initial.rows(); ++i) {
      const Eigen::VectorXd x = options_.initial.row(i).transpose();
      Check(((x - problem_.lower).array() >= 0).all() && ((problem_.upper - x).array() >= 0).all(),
            "initial point " + std::to_string(i + 1) + " lies outside the box");
      if (!admissible_(x)) {
        ++result_.inadmissible_initial;
        continue;
      }
      xs.push_back(x);
    }
    Check(!xs.empty(), "no point of the initial design is admissible");
    Check(int(xs.size()) <= options_.budget,
          "the initial design has " + std::to_string(xs.size()) +
              " admissible points, more than the budget of " + std::to_string(options_.budget));
    Evaluate(xs, std::vector<Prediction>(xs.size()), 0);
    Progress(0, kNaN);
  }

  // The Sobol candidates and the surrogates' inputs (the features' box over
  // the admissible candidates and the evaluated points).
  void SetUpSearch() {
    const int d = box_.lower.size();
    search_ = {options_.candidates, options_.refine, options_.max_local_evaluations};
    candidates_ = SobolPoints(1, options_.candidates, d);
    auto plain = std::make_shared<internal::SurrogateInputs>();
    plain->box = box_;
    plain_ = plain;
    powers_ = plain_;
    if (!cases_ || !problem_.features) return;
    std::vector<Eigen::VectorXd> points;
    for (int i = 0; i < candidates_.rows(); ++i) {
      const Eigen::VectorXd x = box_.FromUnit(candidates_.row(i).transpose());
      if (admissible_(x)) points.push_back(x);
    }
    for (const OptimizerSample& s : samples()) points.push_back(s.x);
    powers_ = internal::FeatureInputs(problem_, box_, points);
  }

  std::optional<Eigen::VectorXd> Explore(const std::vector<Eigen::VectorXd>& taken) {
    return internal::FarthestCandidate(candidates_, taken, [&](const Eigen::VectorXd& u) {
      return admissible_(box_.FromUnit(u));
    });
  }

  // Too little to fit: the candidates farthest from everything taken.
  std::optional<OptimizerStop> ExploreIteration(int iteration, int q) {
    Batch b;
    b.taken = sites_;
    for (int k = 0; k < q; ++k) {
      const auto u = Explore(b.taken);
      if (!u) break;
      b.taken.push_back(*u);
      b.picks.push_back(box_.FromUnit(*u));
      b.preds.push_back({});
    }
    if (b.picks.empty()) return OptimizerStop::kNoCandidate;
    Evaluate(b.picks, b.preds, iteration);
    result_.iterations = iteration;
    Progress(iteration, kNaN);
    return std::nullopt;
  }

  // The infill merit at u: EI (kriging) or max(f* - mu, 0) (RBF), 0 near a
  // taken site or below the negligible EI, -1 where inadmissible.
  double Merit(const IterationModel& model, const std::vector<Eigen::VectorXd>& taken,
               const Eigen::VectorXd& u, double fstar, double negligible) {
    if (internal::MinDistance(taken, u) < internal::kMinSiteDistance) return 0.0;
    const Eigen::VectorXd x = box_.FromUnit(u);
    const double ei = kriging_ ? model.Predict(x, fstar).ei
                               : std::max(fstar - model.Predict(x, fstar).mean, 0.0);
    if (!(ei > negligible)) return 0.0;
    return admissible_(x) ? ei : -1.0;
  }

  // The model's prediction at a pick (RBF: its degenerate EI).
  Prediction PredictPick(const IterationModel& model, const Eigen::VectorXd& x, double fstar) {
    Prediction p = model.Predict(x, fstar);
    if (!kriging_) p.ei = std::max(fstar - p.mean, 0.0);
    return p;
  }

  // One kriging-EI or RBF-score pick (unit box); the farthest candidate if
  // neither finds one; nullopt if nothing is left.
  std::optional<Eigen::VectorXd> Pick(const IterationModel& model, const Batch& b, int k,
                                      const MultistartResult& top, double fstar,
                                      double negligible) {
    if (kriging_) {
      const MultistartResult r =
          k == 0 ? top
                 : MaximizeOverUnitBox(
                       [&](const Eigen::VectorXd& v) {
                         return Merit(model, b.taken, v, fstar, negligible);
                       },
                       box_.lower.size(), search_);
      if (r.merit > 0) return r.u;
    } else {
      const double w = internal::kRbfWeightCycle[rbf_pick_++ % internal::kRbfWeightCount];
      const std::optional<Eigen::VectorXd> u = internal::RbfScorePick(
          candidates_, b.taken, w,
          [&](const Eigen::VectorXd& v) { return model.Predict(box_.FromUnit(v), fstar).mean; },
          [&](const Eigen::VectorXd& v) { return admissible_(box_.FromUnit(v)); });
      if (u) return u;
    }
    return Explore(b.taken);
  }

  // Fit, edge bracket, stop rule, the batch's picks, their evaluation.
  std::optional<OptimizerStop> InfillIteration(int iteration, int q) {
    IterationModel model(problem_, options_, plain_, powers_, samples());
    double fstar = result_.objective;
    const double negligible =
        internal::kNegligibleEiFraction * options_.tolerance * std::abs(result_.objective);
    const internal::EdgeContext edges{problem_, options_, model, box_, samples(), sites_, best_};
    const std::optional<Eigen::VectorXd> edge =
        internal::EdgeProposal(edges, internal::FindEdgeBrackets(edges), fstar, &admissible_);
    const bool edge_slot = edge && (q > 1 || iteration % 2 == 1);
    const int ei_picks = edge_slot ? q - 1 : q;

    Batch b;
    b.taken = sites_;
    // Max EI over the box for the stopping rule (the first pick's, for kriging).
    const MultistartResult top = MaximizeOverUnitBox(
        [&](const Eigen::VectorXd& u) { return Merit(model, b.taken, u, fstar, negligible); },
        box_.lower.size(), search_);
    result_.max_ei = std::max(top.merit, 0.0);
    // RBF: without a variance a small degenerate EI says nothing of what is
    // unexplored; it runs to its budget.
    if (kriging_ && stop_rule_.Update(result_.max_ei, result_.objective, edge.has_value())) {
      Progress(iteration, result_.max_ei);
      return OptimizerStop::kTolerance;
    }
    for (int k = 0; k < ei_picks; ++k) {
      const std::optional<Eigen::VectorXd> u = Pick(model, b, k, top, fstar, negligible);
      if (!u) break;
      const Eigen::VectorXd x = box_.FromUnit(*u);
      const Prediction p = PredictPick(model, x, fstar);
      b.picks.push_back(x);
      b.preds.push_back(p);
      b.taken.push_back(*u);
      if (k + 1 < ei_picks || edge_slot) {
        model.Believe(x, p);
        if (std::isfinite(p.mean)) fstar = std::min(fstar, p.mean);
      }
    }
    if (edge_slot &&
        internal::MinDistance(b.taken, box_.ToUnit(*edge)) >= internal::kMinSiteDistance) {
      b.picks.push_back(*edge);
      b.preds.push_back(PredictPick(model, *edge, fstar));
    }
    if (b.picks.empty()) return OptimizerStop::kNoCandidate;
    Evaluate(b.picks, b.preds, iteration);
    result_.iterations = iteration;
    Progress(iteration, result_.max_ei);
    return std::nullopt;
  }

  // The final model: the incumbent, LOO, fit health, the predictor.
  void Finish() {
    if (best_ < 0) {
      result_.loo_rmse = kNaN;
      return;
    }
    result_.x = samples()[best_].x;
    auto model = std::make_shared<const IterationModel>(problem_, options_, plain_, powers_,
                                                        samples());
    result_.loo_rmse = model->LooRmse(samples());
    result_.fits = model->Health();
    const double fstar = result_.objective;
    result_.predict = [model, fstar](const Eigen::VectorXd& x) {
      return model->Predict(x, fstar).mean;
    };
  }

  const OptimizerProblem& problem_;
  const OptimizerOptions& options_;
  const bool cases_, kriging_;
  const UnitBox box_;
  AdmissibleCache admissible_;
  internal::StopRule stop_rule_;
  OptimizerResult result_;
  std::vector<Eigen::VectorXd> sites_;  // the samples' x, unit box
  int best_ = -1;                       // the incumbent's sample
  int finite_ = 0;                      // evaluations with a finite f
  MultistartOptions search_;
  Eigen::MatrixXd candidates_;  // Sobol points, unit box
  std::shared_ptr<const internal::SurrogateInputs> plain_, powers_;
  int rbf_pick_ = 0;  // RBF picks so far (the weight cycle's position)
};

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
  const std::vector<double> a = AxisValues(lower(0), upper(0), n1);
  const std::vector<double> b = AxisValues(lower(1), upper(1), n2);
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
  std::string why;
  Check(options.IsValid(&why), why);
  Check(options.initial.cols() == d,
        "the initial design needs >= 1 point of dimension " + std::to_string(d));
  Check(bool(problem.evaluate), "no evaluate function");
  if (options.model == OptimizerModel::kCases) {
    Check(bool(problem.numerator) && !problem.case_weights.empty(),
          "the cases model needs a numerator and weights");
    for (double w : problem.case_weights) Check(w > 0 && std::isfinite(w), "case weights must be > 0");
  }
  return Loop(problem, options).Run();
}

const char* OptimizerStopName(OptimizerStop stop) {
  switch (stop) {
    case OptimizerStop::kTolerance:
      return "tolerance";
    case OptimizerStop::kBudget:
      return "budget";
    case OptimizerStop::kNoCandidate:
      return "no_candidate";
  }
  return "unknown";
}

bool OptimizerOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (budget < 1) return fail("budget must be >= 1, got " + std::to_string(budget));
  if (batch < 1) return fail("batch must be >= 1, got " + std::to_string(batch));
  if (!(tolerance > 0) || !std::isfinite(tolerance)) return fail("tolerance must be > 0, finite");
  if (initial.rows() < 1) return fail("the initial design needs >= 1 point");
  if (candidates < 1) return fail("candidates must be >= 1, got " + std::to_string(candidates));
  if (refine < 1) return fail("refine must be >= 1, got " + std::to_string(refine));
  if (max_local_evaluations < 1) {
    return fail("max_local_evaluations must be >= 1, got " + std::to_string(max_local_evaluations));
  }
  return true;
}

std::string OptimizerResult::BriefReport() const {
  char b[200];
  std::snprintf(b, sizeof(b),
                "%zu evaluations (%d reused), %d iterations, stop %s, best %.10g, max EI %.3g, "
                "LOO RMSE %.3g, %d surrogates (%d failed fits)",
                history.size(), reused, iterations, OptimizerStopName(stop), objective, max_ei,
                loo_rmse, fits.surrogates, fits.failed_fits);
  return b;
}

}  // namespace fowtccd
