// Expected improvement (EGO, Jones, Schonlau & Welch 1998), the infill
// merit of the outer loop's optimizer (core/outer/optimizer.h, which
// maximizes it over the box with multistart.h and builds batches from it).
//
// For a minimization with incumbent f* (the best value so far) and a
// Gaussian prediction N(mu, sigma^2) at x,
//   EI(x) = E[max(f* - Y, 0)] = (f* - mu) Phi(z) + sigma phi(z),
//   z = (f* - mu) / sigma,
// and its limit max(f* - mu, 0) at sigma = 0 (so 0 at a site of an
// interpolating model, where mu = f_i >= f*). Evaluated with
// Phi(z) = erfc(-z / sqrt2) / 2 and clamped at 0 against cancellation
// (so EI is 0, not negative, for z below about -8).
#ifndef FOWTCCD_SURROGATE_EXPECTED_IMPROVEMENT_H_
#define FOWTCCD_SURROGATE_EXPECTED_IMPROVEMENT_H_

namespace fowtccd {

// The standard normal distribution function Phi(z).
double NormalCdf(double z);

double ExpectedImprovement(double best, double mean, double sd);

}  // namespace fowtccd

#endif  // FOWTCCD_SURROGATE_EXPECTED_IMPROVEMENT_H_
