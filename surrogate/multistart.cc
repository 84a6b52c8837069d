#include "surrogate/multistart.h"

#include <algorithm>
#include <exception>
#include <nlopt.hpp>
#include <numeric>
#include <stdexcept>

#include "surrogate/sobol.h"

namespace fowtccd {

MultistartResult MaximizeOverUnitBox(
    const std::function<double(const Eigen::VectorXd& u)>& merit, int d,
    const MultistartOptions& options) {
  if (options.candidates < 1 || options.refine < 1 || options.max_local_evaluations < 1) {
    throw std::invalid_argument(
        "multistart: candidates >= 1, refine >= 1 and max_local_evaluations >= 1 expected");
  }
  MultistartResult r;
  const auto score = [&](const Eigen::VectorXd& u) {
    return merit(u.cwiseMax(0.0).cwiseMin(1.0));
  };
  r.candidates = SobolPoints(1, options.candidates, d);
  r.candidate_merit.resize(r.candidates.rows());
  for (int i = 0; i < r.candidates.rows(); ++i) {
    r.candidate_merit[i] = score(r.candidates.row(i).transpose());
  }
  std::vector<int> order(r.candidates.rows());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return r.candidate_merit[a] > r.candidate_merit[b];
  });
  r.u = r.candidates.row(order[0]).transpose();
  r.merit = r.candidate_merit[order[0]];
  if (r.merit <= 0) return r;

  std::vector<Eigen::VectorXd> starts;
  for (int i : order) {
    if (int(starts.size()) >= options.refine || r.candidate_merit[i] <= 0) break;
    const Eigen::VectorXd u = r.candidates.row(i).transpose();
    bool distinct = true;
    for (const auto& s : starts) distinct = distinct && (s - u).norm() > 0.05;
    if (distinct) starts.push_back(u);
  }
  struct Ctx {
    const decltype(score)* s;
    int d;
  } ctx{&score, d};
  for (const Eigen::VectorXd& u0 : starts) {
    nlopt::opt solver(nlopt::LN_BOBYQA, d);
    solver.set_lower_bounds(std::vector<double>(d, 0.0));
    solver.set_upper_bounds(std::vector<double>(d, 1.0));
    solver.set_max_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* data) {
          const Ctx* c = static_cast<const Ctx*>(data);
          return (*c->s)(Eigen::Map<const Eigen::VectorXd>(x.data(), c->d));
        },
        &ctx);
    solver.set_maxeval(options.max_local_evaluations);
    solver.set_xtol_abs(1e-10);
    solver.set_initial_step(0.02);
    std::vector<double> x(u0.data(), u0.data() + d);
    double value = 0;
    try {
      solver.optimize(x, value);
    } catch (const std::exception&) {
      // roundoff-limited: x holds the best point found.
    }
    const Eigen::VectorXd u =
        Eigen::Map<const Eigen::VectorXd>(x.data(), d).cwiseMax(0.0).cwiseMin(1.0);
    const double m = score(u);
    if (m > r.merit) {
      r.merit = m;
      r.u = u;
    }
  }
  return r;
}

}  // namespace fowtccd
