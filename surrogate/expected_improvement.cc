#include "surrogate/expected_improvement.h"

#include <algorithm>
#include <cmath>

namespace fowtccd {

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double ExpectedImprovement(double best, double mean, double sd) {
  const double gap = best - mean;
  if (!(sd > 0)) return std::max(gap, 0.0);
  const double z = gap / sd;
  const double density = std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI);
  return std::max(0.0, gap * NormalCdf(z) + sd * density);
}

}  // namespace fowtccd
