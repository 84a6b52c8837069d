// Scalar-type helpers shared by the templated model code.
//
// The model is written once for any scalar T (double, or ceres::Jet for exact
// Jacobians). Control flow such as table-cell lookup needs the plain value of
// a T: ScalarValue() gives it. core/model/jet_scalar.h specializes
// ScalarTraits for ceres::Jet; include it before instantiating with Jets.
#ifndef FOWTCCD_CORE_MODEL_SCALAR_H_
#define FOWTCCD_CORE_MODEL_SCALAR_H_

namespace fowtccd {

template <class T>
struct ScalarTraits {
  static double Value(const T& x) { return static_cast<double>(x); }
};

template <class T>
double ScalarValue(const T& x) {
  return ScalarTraits<T>::Value(x);
}

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_MODEL_SCALAR_H_
