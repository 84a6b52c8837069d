// The surrogate-guided optimizer of the outer loop: minimize an expensive
// objective f(x) over a box of R^d (the plant space) in a few dozen
// evaluations, by efficient global optimization (EGO) on surrogates of what
// is smooth. Independent of the turbine: the caller supplies the
// evaluation (for fowtccd, a plant evaluation through the results store).
//
// Loop. The initial design (GridDesign or LatinHypercube) minus the points
// the known constraint rejects is evaluated as iteration 0. Then, per
// iteration: fit the model (below) to every evaluation so far, propose a
// batch of q points, stop if converged, else evaluate the batch. The
// budget counts every evaluation the optimizer asks for, whether the
// caller computed it or reused a stored one, so a rerun asks for the same
// points in the same order (every fit and search is deterministic).
//
// Constraints, three kinds:
// - known (problem.admissible(x), cheap: for a plant, static stability and
//   trim): a search-space constraint. Rejected points are never evaluated
//   nor used as data; every infill merit is -1 there.
// - an evaluation whose objective is not finite (no energy at all): its
//   objective is not data; a classifier's PF multiplies EI.
// - per-case verdicts (kCases below).
// Classifiers. The data at each evaluated point is its signed distance to
// the other class: +d infeasible, -d feasible, d the unit-box distance to
// the nearest point of the other class (+-1 while a class is empty); the
// surrogate is a kriging with a linear trend and length scales >= 0.1, and
// PF(x) = Phi(-mu(x) / s(x)) (RBF: [mu <= 0]). Its zero level passes
// between opposite points and it grows away from them, so PF is small deep
// inside an infeasible region. (Kriging of +-1 labels, tried first, keeps
// |mu| <~ 1 with s ~ 1 away from the points, PF ~ 0.2 everywhere: on the
// edge problem of optimizer_test it spent half the budget deep in the
// infeasible region and ended 0.19 % above the optimum.)
//
// Models.
// kSingle: one surrogate of f over the evaluations with finite f (the naive
//   choice: across a jump of f it is poor). Infill: EI times the classifier's
//   PF, batches by kriging believer (after each pick the surrogate is
//   refitted with the predicted mean there, hyperparameters held, and
//   f* = min(f*, that mean)).
// kCases: f has the structure
//     f(x) = N(x) / E(x),   E(x) = sum_k w_k Z_k(x) P_k(x),
//   with N(x) > 0 known exactly and cheaply (for fowtccd: the annual cost
//   (fcr C_F(x) + opex) P_rated, so that f is the LCOE), w_k > 0 known, and
//   per case k a verdict Z_k in {0, 1} and a value P_k (the case's average
//   power) from the evaluation. Per case k, over the evaluated points:
//     every verdict 1: a surrogate of P_k, PF_k = 1;
//     every verdict 0: the case contributes nothing (Z_k = 0);
//     mixed: a surrogate of P_k over the points where Z_k = 1 and a
//       classifier of Z_k over all points, PF_k(x) = P(Z_k(x) = 1).
//   The P_k surrogates' inputs are x and, when the problem gives them,
//   its features phi(x) (normalized in the box spanned by phi over the
//   admissible Sobol candidates and the initial design, widened by 5 %).
//   (A surrogate of P_k with fewer than 3 sites is the mean of its values,
//   variance 0.) Treating the Z_k as independent Bernoulli(PF_k) and P_k as
//   independent N(mu_k, s_k^2), the expected improvement over the
//   incumbent f* is exact over the verdict combinations c (the cases with
//   PF in (1e-9, 1 - 1e-9), at most 10 of them, the others at their rounded
//   verdict):
//     EI(x) = sum_c pi_c I(m_c, v_c),   pi_c = prod_k PF_k^Z_k (1-PF_k)^(1-Z_k),
//     m_c = sum_k w_k Z_k mu_k,   v_c = sum_k w_k^2 Z_k s_k^2,
//     I(m, v) = E[max(f* - N / E, 0)],  E ~ N(m, v),
//   and with E_0 = N / f*, phi the standard normal density, s = sqrt v,
//     I = int_{max(E_0, m - 8s)}^{m + 8s} (f* - N / E) phi((E - m)/s) / s dE
//   by 24-point Gauss-Legendre (the integrand is smooth there; the tails
//   beyond 8 s are below 1e-15), and I = max(f* - N / m, 0) for s <= 1e-12 m.
//   The prediction reported for x is that of the most probable combination
//   c*: mean N / m_c*, sd N s_c* / m_c*^2 (first order; the verdicts'
//   uncertainty is in EI, not in this sd).
//   Batches: kriging believer on every component (after each pick, the
//   power surrogates get the predicted mean, the classifiers the most likely
//   label, hyperparameters held; f* = min(f*, predicted mean)).
//
// Edge refinement. Where f jumps (kCases: a case turns infeasible as N
// falls; kSingle: the energy vanishes) the optimum sits on the edge and EI
// alone may bracket it slowly. A bracket: the incumbent x* and an evaluated
// point x_b with
//   kCases: N(x_b) < N(x*) with N(x*) / N(x_b) - 1 > tolerance, f(x_b) >
//     f(x*) (finite or not), and a case k feasible at x* but not at x_b (the
//     first such case);
//   kSingle: f(x_b) infinite and f* - mu(x_b) > tolerance |f*| (mu: the
//     objective surrogate, as if x_b had energy).
// The edge near x_b is bracketed by x_b and x_a, the evaluated point
// nearest to x_b (unit box) where the verdict (case k's; kSingle: some
// energy) is kept (x* is one such point). Stepping across the edge there
// changes f by about the ratio r = N(x_b) / N(x_a) (kSingle:
// mu(x_b) / mu(x_a)), so the bracket is resolved once
//   f(x_a) r >= f* - tolerance |f*|
// (no step across it can beat the incumbent by the tolerance; for x_a = x*
// this is the selection rule above) or |x_a - x_b| < 1e-4 (unit box). The nearest x_b whose bracket is
// unresolved proposes the point of [x_a, x_b] where the verdict's
// classifier crosses 0 (mu = 0, by bisection; the midpoint if it does not
// change sign there, or if that point is within 1 % of the segment of an
// end). A kept new point replaces x_a (it is nearer to x_b); a lost one is
// a new x_b nearer to x_a. It takes the
// last slot of a batch of q > 1, and the slot of every other iteration for
// q = 1 (EI's pick in between).
//
// RBF (no variance): the infill is the candidate-based score of Regis &
// Shoemaker (2007) over the admissible Sobol candidates (rbf_interpolator.h)
//   score = w (s(x) - s_min) / (s_max - s_min)
//         + (1 - w) (d_max - d(x)) / (d_max - d_min),
// s the predicted f (kCases: the most probable combination, PF rounded),
// d the unit-box distance to the nearest evaluated or already picked point,
// minimized, w cycling through (0.3, 0.5, 0.8, 0.95) over the picks. Its
// "expected improvement" is the degenerate max(f* - s(x), 0), maximized
// over the box and reported, but not a stopping rule: without a variance it
// says nothing of what is unexplored, so the RBF runs to its budget.
//
// Stopping. OptimizerStop::kTolerance (kriging only): at two consecutive
// searches the maximum of EI over the box is below tolerance |f*| and no
// bracket is unresolved (one search is not enough: where f* creeps along a
// flat valley, EI hovers about the tolerance from one step to the next
// while the optimum is still several steps away); kBudget: the budget is
// spent; kNoCandidate: no admissible
// point is farther than 1e-6 (unit box) from the evaluated ones. Until 3
// evaluations have a finite f (fewer sites fit only a constant, whose EI
// vanishes: a false "tolerance"), each pick is the admissible candidate
// farthest from the evaluated and picked points.
//
// Steps. RunOptimizer is a loop over the named steps of
// core/outer/internal/optimizer_steps.h (each tested on its own), where
// every constant above (1e-9, 10, 8 s, 1e-4, 0.01, 50 bisections, 5 %,
// 1e-3 of the tolerance for a negligible EI, 5 likelihood starts) is named
// with its reason.
//
// LOO. loo_rmse: the root mean square, over the evaluated points with
// finite f, of f_i minus its prediction from the others (each surrogate
// refitted without point i, hyperparameters held; kCases: the case
// surrogates' leave-one-out values with point i's own verdicts).
#ifndef FOWTCCD_CORE_OUTER_OPTIMIZER_H_
#define FOWTCCD_CORE_OUTER_OPTIMIZER_H_

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace fowtccd {

enum class OptimizerModel { kSingle, kCases };
// Why the loop stopped (the header's Stopping); its text ("tolerance",
// "budget", "no_candidate") is OptimizerStopName's, for files.
enum class OptimizerStop { kTolerance, kBudget, kNoCandidate };
const char* OptimizerStopName(OptimizerStop stop);
enum class OptimizerSurrogate { kKriging, kRbf };
// "kriging" / "rbf"; throws InputError otherwise.
OptimizerSurrogate ParseOptimizerSurrogate(const std::string& name);

// What one evaluation gives.
struct Outcome {
  double objective = 0;  // f(x); +infinity where there is no energy at all
  // kCases: per case, the verdict and the value (used where feasible).
  std::vector<bool> case_feasible;
  std::vector<double> case_value;
  bool reused = false;  // the caller found it stored rather than computing it
};

struct OptimizerProblem {
  Eigen::VectorXd lower, upper;  // the box, lower < upper
  std::function<bool(const Eigen::VectorXd&)> admissible;  // null: all
  // kCases: N(x) > 0 and w_k > 0 (case_weights.size() cases).
  std::function<double(const Eigen::VectorXd&)> numerator;
  std::vector<double> case_weights;
  // kCases, optional: cheap known functions of x appended to the inputs of
  // the case-power surrogates (for fowtccd, the platform's static pitch
  // compliance), so that powers that vary steeply in x but smoothly in the
  // features are fitted as such. Null: x alone.
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> features;
  // Evaluates the points of one batch (in order); may throw (the optimizer
  // stops and rethrows).
  std::function<std::vector<Outcome>(const std::vector<Eigen::VectorXd>&)> evaluate;
};

// One evaluation as the history records it.
struct OptimizerSample {
  int iteration = 0;  // 0: the initial design
  Eigen::VectorXd x;
  Outcome outcome;
  // The model's prediction and merit when the point was proposed (NaN for
  // the initial design).
  double predicted = 0, predicted_sd = 0, expected_improvement = 0;
};

// Called after every iteration's evaluations (and once for the initial
// design), and when the loop stops.
struct OptimizerProgress {
  int iteration = 0;
  int evaluations = 0;
  double incumbent = 0;  // +infinity while nothing finite is known
  double max_ei = 0;     // NaN for the initial design
};

struct OptimizerOptions {
  OptimizerModel model = OptimizerModel::kCases;
  OptimizerSurrogate surrogate = OptimizerSurrogate::kKriging;
  Eigen::MatrixXd initial;  // rows: the initial design
  int budget = 40;          // evaluations, the initial design included
  int batch = 1;            // q >= 1
  double tolerance = 1e-4;  // > 0, relative to |f*|
  int candidates = 2048;    // Sobol candidates of each infill search
  int refine = 6;           // local searches from the best candidates
  int max_local_evaluations = 150;
  std::function<void(const OptimizerProgress&)> on_progress;

  // False, with *error naming the field and what it must be, for a budget,
  // batch or max_local_evaluations below 1, a tolerance not > 0 and finite,
  // an empty initial design, candidates < 1 or refine < 1.
  bool IsValid(std::string* error) const;
};

struct OptimizerResult {
  Eigen::VectorXd x;       // the best evaluated point with finite f (empty
  double objective = 0;    // if none; objective +infinity then)
  std::vector<OptimizerSample> history;
  int iterations = 0;      // infill iterations evaluated
  int reused = 0;          // evaluations with outcome.reused
  int inadmissible_initial = 0;  // initial-design points the known constraint rejected
  double max_ei = 0;       // at the last search (NaN if none ran)
  double loo_rmse = 0;     // NaN with fewer than 3 finite evaluations
  OptimizerStop stop = OptimizerStop::kBudget;
  // The final model's predicted f (kCases: the most probable verdicts),
  // valid while the problem and options given to RunOptimizer live; null if
  // nothing finite was evaluated.
  std::function<double(const Eigen::VectorXd&)> predict;
  // The final model's surrogates (those with a fit; each surrogate's
  // report(), surrogate.h): how many, how many had their nugget raised for
  // conditioning, the largest nugget, the merged duplicate sites, the least
  // reciprocal condition estimate (NaN with no fit); and how many had
  // enough sites but a fit that failed (too few distinct or collinear
  // sites), so that they predict the mean of their values, variance 0.
  struct FitHealth {
    int surrogates = 0, nugget_raised = 0, merged_duplicates = 0, failed_fits = 0;
    double max_nugget = 0, min_rcond = 0;
  } fits;

  // One line: evaluations (reused), iterations, stop, best f, max EI, LOO.
  std::string BriefReport() const;
};

// The n1 x n2 grid of the box's corners-included lattice (axis values
// lower + (upper - lower) i / (n - 1), the last exactly upper; n = 1: lower),
// axis 0 outer. d = 2 only. Throws InputError for counts < 1.
Eigen::MatrixXd GridDesign(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                           int n1, int n2);
// n points of a Latin hypercube in the box: per axis a random permutation
// of the n strata, a uniform point in each stratum (std::mt19937_64 seeded
// by `seed`, so fixed). Throws InputError for n < 2.
Eigen::MatrixXd LatinHypercube(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                               int n, std::uint64_t seed);

// Throws InputError for a bad box, options that are not IsValid, an
// initial design of another dimension or outside the box, one with more admissible
// points than the budget, an objective that is NaN or -infinity, a feasible
// case with a non-finite value, a missing evaluate (or,
// for kCases, numerator or weights), an outcome of the wrong case count, a
// non-positive N(x) at an evaluated point, and (kCases) an objective that
// is not N / sum_k w_k Z_k P_k of its own cases (1e-9 relative).
OptimizerResult RunOptimizer(const OptimizerProblem& problem, const OptimizerOptions& options);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OUTER_OPTIMIZER_H_
