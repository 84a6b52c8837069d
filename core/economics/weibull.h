// The Weibull distribution of the hub-height 10-min mean wind speed.
//
//   f(W) = (k/c) (W/c)^(k-1) exp(-(W/c)^k)     for W >= 0, 0 for W < 0
//   F(W) = 1 - exp(-(W/c)^k)                   for W >= 0, 0 for W < 0
//
// with shape k > 0 and scale c > 0 [m/s] (cost.weibull_shape and
// cost.weibull_scale_mps; PAPER: k = 2, c = 11.28 m/s, IEC class I mean
// 10 m/s).
#ifndef FOWTCCD_CORE_ECONOMICS_WEIBULL_H_
#define FOWTCCD_CORE_ECONOMICS_WEIBULL_H_

namespace fowtccd {

class Weibull {
 public:
  // Throws InputError unless shape and scale are finite and > 0.
  Weibull(double shape, double scale_mps);

  // Density [1/(m/s)] and distribution function at `wind_mps`; throw
  // InputError for a NaN or infinite speed.
  double Pdf(double wind_mps) const;
  double Cdf(double wind_mps) const;

  double shape() const { return shape_; }
  double scale_mps() const { return scale_mps_; }

 private:
  double shape_;
  double scale_mps_;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_ECONOMICS_WEIBULL_H_
