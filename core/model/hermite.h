// Local C1 cubic Hermite interpolation with finite-difference node slopes
// (Catmull-Rom on a uniform grid), for any scalar type (double or Jet).
// Used for the rotor surfaces and for smooth plant-grid interpolation.
#ifndef FOWTCCD_CORE_MODEL_HERMITE_H_
#define FOWTCCD_CORE_MODEL_HERMITE_H_

#include <algorithm>
#include <vector>

#include "core/model/scalar.h"

namespace fowtccd {

namespace internal {

// 1-D cubic Hermite interpolation through nodes x (strictly increasing, n>=2)
// with values value(k), linear continuation outside [x0, x_{n-1}].
template <class T, class ValueFn>
T HermiteInterp(const std::vector<double>& x, const T& xq, ValueFn&& value) {
  const int n = static_cast<int>(x.size());
  const double xv = ScalarValue(xq);
  int i;
  if (xv <= x[0]) {
    i = 0;
  } else if (xv >= x[n - 1]) {
    i = n - 2;
  } else {
    i = static_cast<int>(std::upper_bound(x.begin(), x.end(), xv) -
                         x.begin()) - 1;
  }
  const int idx[4] = {i - 1, i, i + 1, i + 2};
  T f[4];
  for (int j = 0; j < 4; ++j) {
    f[j] = (idx[j] >= 0 && idx[j] < n) ? T(value(idx[j])) : T(0.0);
  }
  auto slope = [&](int j) -> T {
    const int k = idx[j];
    if (k == 0) return (f[j + 1] - f[j]) / (x[1] - x[0]);
    if (k == n - 1) return (f[j] - f[j - 1]) / (x[n - 1] - x[n - 2]);
    return (f[j + 1] - f[j - 1]) / (x[k + 1] - x[k - 1]);
  };
  if (xv < x[0]) return f[1] + slope(1) * (xq - x[0]);
  if (xv > x[n - 1]) return f[2] + slope(2) * (xq - x[n - 1]);
  const double h = x[i + 1] - x[i];
  const T t = (xq - x[i]) / h;
  const T t2 = t * t;
  const T t3 = t2 * t;
  return (2.0 * t3 - 3.0 * t2 + 1.0) * f[1] + (t3 - 2.0 * t2 + t) * h * slope(1) +
         (-2.0 * t3 + 3.0 * t2) * f[2] + (t3 - t2) * h * slope(2);
}

}  // namespace internal

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_MODEL_HERMITE_H_
