// The named steps of the outer loop's optimizer (core/outer/optimizer.h has
// the maths of each; internal, exposed for the tests). RunOptimizer is the
// loop that calls them in this order per iteration:
//   FeatureInputs        (once) the inputs of the case-power surrogates;
//   ValidateOutcome      every evaluation's outcome against the problem;
//   FarthestCandidate    exploration while fewer than kMinFinite
//                        evaluations have a finite f;
//   IterationModel       the fit of every surrogate to the evaluations;
//   FindEdgeBrackets, EdgeProposal   the edge refinement;
//   StopRule             the two-search tolerance rule;
//   IterationModel::Predict (kriging: the case-energy EI,
//                        CaseEnergyImprovement) or RbfScorePick (RBF);
//   IterationModel::LooRmse on the final model.
// Units: x in the problem's units, u in the unit box of the problem's box
// (surrogate/unit_box.h); f and EI in f's units.
#ifndef FOWTCCD_CORE_OUTER_INTERNAL_OPTIMIZER_STEPS_H_
#define FOWTCCD_CORE_OUTER_INTERNAL_OPTIMIZER_STEPS_H_

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "core/outer/optimizer.h"
#include "surrogate/surrogate.h"
#include "surrogate/unit_box.h"

namespace fowtccd::internal {

// Points closer than this (unit box) are one site: never proposed again.
constexpr double kMinSiteDistance = 1e-6;
// The classifiers' shortest length scale (unit box): a signed-distance
// label varies on the scale of the point spacing, not below it.
constexpr double kClassifierMinLength = 0.1;
// Finite evaluations before any fit: fewer sites fit only a constant, whose
// EI vanishes (a false "tolerance").
constexpr int kMinFinite = 3;
// Sites below which a surrogate is the mean of its values (variance 0).
constexpr int kMinSurrogateSites = 3;
// The stop rule met at this many consecutive searches (header: one is not
// enough along a flat valley).
constexpr int kConvergedSearches = 2;
// A case's PF within this of 0 or 1 is taken as certain (its verdict
// rounded), so that the exact EI sums only over uncertain cases.
constexpr double kCertainVerdict = 1e-9;
// At most this many uncertain cases in the exact EI (2^10 combinations);
// the others at their rounded verdict.
constexpr int kMaxUncertainCases = 10;
// The case-energy integral's upper limit m + kTailSigmas s: the normal tail
// beyond 8 sd is below 1e-15.
constexpr double kTailSigmas = 8;
// Gauss-Legendre nodes of that integral (its integrand is smooth there).
constexpr int kEnergyQuadratureNodes = 24;
// An energy sd below this fraction of its mean counts as zero (the
// integral's scale would underflow).
constexpr double kDegenerateSdFraction = 1e-12;
// Bisections of an edge segment: 2^-50 of the unit box is rounding.
constexpr int kEdgeBisections = 50;
// An edge point within this fraction of the segment of an end: the midpoint
// instead (a point at an end teaches nothing new).
constexpr double kEdgeEndFraction = 0.01;
// A bracket shorter than this (unit box) is resolved: the edge is located
// far below any plant-design precision.
constexpr double kResolvedBracketLength = 1e-4;
// The features' box is widened by this fraction of its span per side
// (infill points lie slightly beyond the candidates' span).
constexpr double kFeaturePad = 0.05;
constexpr double kFeatureMinSpan = 1e-12;  // a constant feature's span
// An EI below this fraction of tolerance |f*| is worth nothing: the merit
// is 0 there, so the multistart does not polish rounding noise.
constexpr double kNegligibleEiFraction = 1e-3;
// Likelihood starts of every kriging fit (each costs a local L-BFGS).
constexpr int kKrigingStarts = 5;
// An outcome's objective may differ from N / sum w_k Z_k P_k of its own
// cases by this relative rounding.
constexpr double kObjectiveConsistency = 1e-9;
// Regis & Shoemaker's (2007) weight cycle of the RBF score.
constexpr double kRbfWeightCycle[] = {0.3, 0.5, 0.8, 0.95};
constexpr int kRbfWeightCount = 4;

// min_i ||sites_i - u|| (+infinity for no site).
double MinDistance(const std::vector<Eigen::VectorXd>& sites, const Eigen::VectorXd& u);

// E[max(f* - N / E, 0)], E ~ N(m, s^2) (the header's I(m, v), s = sqrt v):
// Gauss-Legendre over [max(N / f*, m - 8 s), m + 8 s]; max(f* - N / m, 0)
// for s <= 1e-12 m; 0 where m <= 0 and s <= 0 or f* <= 0.
double CaseEnergyImprovement(double fstar, double numerator, double m, double s);

// The inputs of a surrogate: x itself, or x followed by the problem's
// features of x (the case powers'), with the box they are normalized in.
struct SurrogateInputs {
  UnitBox box;
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> features;  // null: x alone

  Eigen::VectorXd Of(const Eigen::VectorXd& x) const;
  Eigen::MatrixXd OfRows(const Eigen::MatrixXd& X) const;
};

// The case powers' inputs: x and problem.features(x), the features' box
// spanning their values over `points` (the admissible candidates and the
// initial design), widened by kFeaturePad. Throws InputError for features
// that are not finite or not of one size.
std::shared_ptr<const SurrogateInputs> FeatureInputs(const OptimizerProblem& problem,
                                                     const UnitBox& box,
                                                     const std::vector<Eigen::VectorXd>& points);

// A scalar surrogate, or the mean of its values (variance 0) where there
// are fewer than kMinSurrogateSites sites or the fit is impossible (too few
// distinct or collinear sites: the surrogate's std::invalid_argument; then
// fit_failed, counted in the result's FitHealth). X holds the points (data
// units), the surrogate sees inputs->Of(x).
struct ScalarFit {
  std::unique_ptr<Surrogate> model;
  bool fit_failed = false;  // enough sites, but the fit threw: the mean
  std::shared_ptr<const SurrogateInputs> inputs;
  double constant = 0;
  Eigen::MatrixXd X;  // the points
  Eigen::MatrixXd Z;  // their inputs, inputs->OfRows(X)
  Eigen::VectorXd y;

  SurrogatePrediction Predict(const Eigen::VectorXd& x) const { return At(inputs->Of(x)); }
  // At the inputs z = inputs->Of(x), computed once by the caller.
  SurrogatePrediction At(const Eigen::VectorXd& z) const;
};
ScalarFit FitScalar(OptimizerSurrogate kind, std::shared_ptr<const SurrogateInputs> inputs,
                    const Eigen::MatrixXd& X, const Eigen::VectorXd& y, bool classifier = false);
// The same surrogate with (x, value) added, hyperparameters held.
ScalarFit WithPoint(const ScalarFit& s, const Eigen::VectorXd& x, double value);
// The leave-one-out prediction of row i: the surrogate refitted without
// row i (hyperparameters held), at row i's inputs.
double LeaveOneOutMean(const ScalarFit& s, int row);

// The classifiers' data: at each point the unit-box distance to the nearest
// point of the other class, +d infeasible, -d feasible (+-1 while one class
// is empty).
Eigen::VectorXd SignedDistanceLabels(const UnitBox& box, const Eigen::MatrixXd& X,
                                     const std::vector<bool>& feasible);

// f's prediction at a point and EI over an incumbent.
struct Prediction {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();
  double ei = 0;
};

// The fitted model of one iteration (kSingle or kCases), valid while the
// problem and options live.
class IterationModel {
 public:
  // plain: the inputs of the classifiers and of kSingle's objective;
  // powers: those of the case powers.
  IterationModel(const OptimizerProblem& problem, const OptimizerOptions& options,
                 std::shared_ptr<const SurrogateInputs> plain,
                 std::shared_ptr<const SurrogateInputs> powers,
                 const std::vector<OptimizerSample>& samples);

  // The prediction of f at x and (kriging) EI over `fstar`: kSingle, EI
  // times the classifier's PF; kCases, the exact sum over the uncertain
  // cases' verdict combinations of CaseEnergyImprovement.
  Prediction Predict(const Eigen::VectorXd& x, double fstar) const;
  // Kriging believer: the model as if f at x were its prediction.
  void Believe(const Eigen::VectorXd& x, const Prediction& p);
  // The classifier's mean at x: of case k's verdict (kCases, mixed cases),
  // of "some energy" for k = -1 (kSingle); nullopt where there is none.
  std::optional<double> LabelMean(int k, const Eigen::VectorXd& x) const;
  // kSingle: the objective surrogate's mean at x.
  double ObjectiveMean(const Eigen::VectorXd& x) const { return objective_.Predict(x).mean; }
  OptimizerResult::FitHealth Health() const;
  // The header's loo_rmse (NaN with fewer than 3 terms).
  double LooRmse(const std::vector<OptimizerSample>& samples) const;

 private:
  struct Case {
    enum State { kAll, kNone, kMixed } state = kNone;
    std::vector<int> rows;  // samples in `power`'s data
    ScalarFit power, label;
  };
  void FitCases(const std::vector<OptimizerSample>& samples, const Eigen::MatrixXd& Xa);
  Prediction PredictCases(const Eigen::VectorXd& x, double fstar) const;

  const OptimizerProblem& problem_;
  const OptimizerOptions& options_;
  std::shared_ptr<const SurrogateInputs> plain_, powers_;
  ScalarFit objective_, classifier_;  // kSingle
  std::vector<Case> cases_;           // kCases
};

// The known constraint, each point checked once.
class AdmissibleCache {
 public:
  explicit AdmissibleCache(const std::function<bool(const Eigen::VectorXd&)>& f) : f_(f) {}
  bool operator()(const Eigen::VectorXd& x);

 private:
  const std::function<bool(const Eigen::VectorXd&)>& f_;
  std::map<std::vector<double>, bool> cache_;
};

// Throws InputError unless `outcome`, evaluated at x, is what the problem
// allows (RunOptimizer's header lists the rules). cases: the kCases model.
void ValidateOutcome(const OptimizerProblem& problem, bool cases, const Eigen::VectorXd& x,
                     const Outcome& outcome);

// The row of `candidates` (unit box) farthest from `taken` with
// admissible(u) true, or nullopt if none lies kMinSiteDistance away.
std::optional<Eigen::VectorXd> FarthestCandidate(
    const Eigen::MatrixXd& candidates, const std::vector<Eigen::VectorXd>& taken,
    const std::function<bool(const Eigen::VectorXd& u)>& admissible);

// What the edge refinement reads of the loop.
struct EdgeContext {
  const OptimizerProblem& problem;
  const OptimizerOptions& options;
  const IterationModel& model;
  const UnitBox& box;
  const std::vector<OptimizerSample>& samples;
  const std::vector<Eigen::VectorXd>& sites;  // samples' x, unit box
  int best;                                   // the incumbent's index
};
// A bracket of the header: the evaluated point x_b that lost the verdict of
// `verdict_case` (-1: kSingle's "some energy"), `distance` from x* (unit
// box).
struct EdgeBracket {
  double distance = 0;
  int lost = 0;
  int verdict_case = -1;
};
// The brackets of the header's selection rule, nearest to x* first.
std::vector<EdgeBracket> FindEdgeBrackets(const EdgeContext& c);
// The point the first unresolved bracket proposes (admissible, a new
// site), or nullopt when every bracket is resolved (header: f(x_a) r >=
// f* - tolerance |f*|, or |x_a - x_b| < kResolvedBracketLength).
std::optional<Eigen::VectorXd> EdgeProposal(const EdgeContext& c,
                                            const std::vector<EdgeBracket>& brackets,
                                            double fstar, AdmissibleCache* admissible);

// Regis & Shoemaker's score (header) over the candidates (unit box) at
// least kMinSiteDistance from `taken` with a finite predicted(u) and
// admissible(u): the one of least score with weight w, or nullopt if none.
std::optional<Eigen::VectorXd> RbfScorePick(
    const Eigen::MatrixXd& candidates, const std::vector<Eigen::VectorXd>& taken, double w,
    const std::function<double(const Eigen::VectorXd& u)>& predicted,
    const std::function<bool(const Eigen::VectorXd& u)>& admissible);

// The tolerance stop (kriging only): met at a search where the maximum EI
// is below tolerance |f*| and no bracket is open; the loop stops once it is
// met at kConvergedSearches consecutive searches.
class StopRule {
 public:
  explicit StopRule(double tolerance) : tolerance_(tolerance) {}
  // One search; true when the loop stops by tolerance.
  bool Update(double max_ei, double fstar, bool bracket_open);

 private:
  double tolerance_;
  int converged_ = 0;  // consecutive searches that met the rule
};

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OUTER_INTERNAL_OPTIMIZER_STEPS_H_
