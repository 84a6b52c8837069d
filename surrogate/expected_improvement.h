// Infill by expected improvement (EGO, Jones, Schonlau & Welch 1998).
//
// For a minimization with incumbent f* (the best feasible value) and a
// Gaussian prediction N(mu, sigma^2) at x,
//   EI(x) = E[max(f* - Y, 0)] = (f* - mu) Phi(z) + sigma phi(z),
//   z = (f* - mu) / sigma,
// and its limit max(f* - mu, 0) at sigma = 0 (so 0 at a site of an
// interpolating model, where mu = f_i >= f*). Evaluated with
// Phi(z) = erfc(-z / sqrt2) / 2 and clamped at 0 against cancellation.
//
// Constraints. Two kinds, handled differently:
// - known (cheap, checked before any evaluation, e.g. static stability):
//   `admissible(x)` false removes x from the search; never data for a fit;
// - found by evaluation (a point turns out infeasible): the rule is that
//   infeasible points are excluded from the objective's fit, and each
//   constraint j has its own surrogate g_j of a margin (feasible iff
//   g_j <= 0; with only a pass/fail flag, g = +1 infeasible / -1 feasible
//   fitted at every evaluated point, a kriging classifier). The infill then
//   maximizes the expected feasible improvement
//     EFI(x) = EI(x) prod_j PF_j(x),  PF_j = Phi(-mu_j / sigma_j)
//   (PF_j = [mu_j <= 0] where sigma_j = 0).
//
// Maximization over the box, deterministic (multistart.h): the merit at
// `candidates` Sobol points of the unit box, then NLopt BOBYQA from the
// `refine` best distinct candidates; points
// closer than min_site_distance (unit box) to a site score 0 (the duplicate
// guard). If every candidate scores 0 (EI underflows everywhere), the
// admissible candidate farthest from the sites is returned.
//
// Batches of q points (q parallel evaluations), by kriging believer or
// constant liar: after each pick x_k the model is refitted on the data plus
// (x_k, lie) with its hyperparameters held (RefitWithSameHyperparameters),
// f* = min(f*, lie), and the next point maximizes EI of the fantasized model;
// the lie is the prediction mu(x_k) (believer) or the min, mean or max of
// the data (constant liar). Constraint surrogates are not fantasized.
#ifndef FOWTCCD_SURROGATE_EXPECTED_IMPROVEMENT_H_
#define FOWTCCD_SURROGATE_EXPECTED_IMPROVEMENT_H_

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "surrogate/surrogate.h"

namespace fowtccd {

double ExpectedImprovement(double best, double mean, double sd);
// Phi(-mu / sigma) of a constraint surrogate g (feasible iff g <= 0).
double ProbabilityOfFeasibility(const Surrogate& constraint,
                                const Eigen::VectorXd& x);

struct InfillOptions {
  int candidates = 4096;
  int refine = 10;
  int max_local_evaluations = 300;
  double min_site_distance = 1e-6;
  std::function<bool(const Eigen::VectorXd&)> admissible;  // data units
  std::vector<const Surrogate*> constraints;               // g_j <= 0
};

struct InfillPoint {
  Eigen::VectorXd x;   // data units
  double merit = 0;    // EI prod PF
  double ei = 0, probability_feasible = 1, mean = 0, sd = 0;
};

// model: fitted, with variance. lower/upper: the search box. Throws
// std::invalid_argument on a bad box or an unfitted model, and
// std::runtime_error if no candidate is admissible.
InfillPoint MaximizeExpectedImprovement(const Surrogate& model, double best,
                                        const Eigen::VectorXd& lower,
                                        const Eigen::VectorXd& upper,
                                        const InfillOptions& options);

enum class BatchLie { kBeliever, kMinimum, kMean, kMaximum };

// q points; points/values: the data `model` was fitted to (feasible ones).
std::vector<InfillPoint> ProposeBatch(const Surrogate& model,
                                      const Eigen::MatrixXd& points,
                                      const Eigen::VectorXd& values, int q,
                                      const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper,
                                      const InfillOptions& options,
                                      BatchLie lie = BatchLie::kBeliever);

}  // namespace fowtccd

#endif  // FOWTCCD_SURROGATE_EXPECTED_IMPROVEMENT_H_
