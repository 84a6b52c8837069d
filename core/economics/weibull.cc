#include "core/economics/weibull.h"

#include <cmath>

#include "core/util/error.h"

namespace fowtccd {

namespace {

void RequireFinite(double wind_mps) {
  if (!std::isfinite(wind_mps)) {
    throw InputError("Weibull: wind speed must be finite, got " +
                     Num(wind_mps));
  }
}

}  // namespace

Weibull::Weibull(double shape, double scale_mps)
    : shape_(shape), scale_mps_(scale_mps) {
  if (!(std::isfinite(shape) && shape > 0)) {
    throw InputError("Weibull: shape k must be finite and > 0, got " +
                     Num(shape));
  }
  if (!(std::isfinite(scale_mps) && scale_mps > 0)) {
    throw InputError("Weibull: scale must be finite and > 0 m/s, got " +
                     Num(scale_mps));
  }
}

double Weibull::Pdf(double wind_mps) const {
  RequireFinite(wind_mps);
  if (wind_mps < 0) return 0;
  const double x = wind_mps / scale_mps_;
  return shape_ / scale_mps_ * std::pow(x, shape_ - 1) *
         std::exp(-std::pow(x, shape_));
}

double Weibull::Cdf(double wind_mps) const {
  RequireFinite(wind_mps);
  if (wind_mps <= 0) return 0;
  return -std::expm1(-std::pow(wind_mps / scale_mps_, shape_));
}

}  // namespace fowtccd
