// Deterministic multistart maximization of a cheap merit over the unit box
// [0, 1]^d, the search behind every infill of the outer loop's optimizer.
//
//   1. The merit at `candidates` Sobol points of the unit box (sobol.h).
//   2. If the best candidate scores > 0: NLopt BOBYQA (bounded, derivative-
//      free, initial step 0.02, x tolerance 1e-10, at most
//      max_local_evaluations merit calls) from the `refine` best candidates
//      with positive merit that lie more than 0.05 apart (Euclidean); the
//      best point seen wins.
// A negative merit marks an inadmissible point (never chosen while an
// admissible one exists); 0 means admissible but worthless. The merit sees
// points clamped to [0, 1]^d.
#ifndef FOWTCCD_SURROGATE_MULTISTART_H_
#define FOWTCCD_SURROGATE_MULTISTART_H_

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace fowtccd {

// No defaults of its own: the caller sets every field (the outer loop's are
// OptimizerOptions', core/outer/optimizer.h). MaximizeOverUnitBox throws
// std::invalid_argument for candidates < 1, refine < 1 or
// max_local_evaluations < 1.
struct MultistartOptions {
  int candidates = 0;
  int refine = 0;
  int max_local_evaluations = 0;
};

struct MultistartResult {
  Eigen::VectorXd u;        // the best point found (unit box)
  double merit = -1;        // its merit; < 0: no candidate was admissible
  Eigen::MatrixXd candidates;          // the Sobol candidates, one per row
  std::vector<double> candidate_merit; // their merits
};

MultistartResult MaximizeOverUnitBox(
    const std::function<double(const Eigen::VectorXd& u)>& merit, int d,
    const MultistartOptions& options);

}  // namespace fowtccd

#endif  // FOWTCCD_SURROGATE_MULTISTART_H_
