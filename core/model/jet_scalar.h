// ScalarTraits for ceres::Jet (internal: include only in .cc files that
// instantiate the model with Jets, to keep Ceres out of public headers).
#ifndef FOWTCCD_CORE_MODEL_JET_SCALAR_H_
#define FOWTCCD_CORE_MODEL_JET_SCALAR_H_

#include <ceres/jet.h>

#include "core/model/scalar.h"

namespace fowtccd {

template <typename U, int N>
struct ScalarTraits<ceres::Jet<U, N>> {
  static double Value(const ceres::Jet<U, N>& x) { return ScalarValue(x.a); }
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_MODEL_JET_SCALAR_H_
