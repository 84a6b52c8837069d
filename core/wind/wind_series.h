// Rotor-effective wind time series: readers and resampling.
//
// A WindSeries is a time grid t_s (strictly increasing) and the
// rotor-effective longitudinal wind speed w(t) (m/s). Sources:
//   - OpenFAST/InflowWind uniform-wind `.wnd` text files (`!` or `#`
//     comments; the first two columns are time (s) and horizontal wind speed
//     (m/s); every data row has as many columns as the first, each a finite
//     number, used or not);
//   - the WEIS `.mat` series (struct `Chan` with vectors `tt` and
//     `RtVAvgxh`, the rotor-disk average from OpenFAST);
//   - fowtccd's own turbulence generator (turbulence.h).
// Readers reject non-monotonic time, non-finite values, negative speeds and
// speeds above 100 m/s, naming the file and the line (or sample index).
#ifndef FOWTCCD_CORE_WIND_WIND_SERIES_H_
#define FOWTCCD_CORE_WIND_WIND_SERIES_H_

#include <Eigen/Core>
#include <string>
#include <vector>

namespace fowtccd {

struct WindSeries {
  std::string source;
  std::vector<double> t_s;
  std::vector<double> speed_mps;

  double Duration() const { return t_s.back() - t_s.front(); }
  double Mean() const;
  double StandardDeviation() const;
  // Linear interpolation at t (clamped to the ends).
  double At(double t) const;
};

// Checks the invariants above; throws InputError naming `source`.
void ValidateWindSeries(const WindSeries& w);

WindSeries ReadWndFile(const std::string& path);
WindSeries ReadWeisWindMat(const std::string& path);
// Reads by extension: .wnd or .mat.
WindSeries ReadWindFile(const std::string& path);

// w and dw/dt on `nodes` equidistant points over [t0, t0 + horizon]. w by
// linear interpolation of the series; dw/dt by central differences of the
// resampled values (one-sided at the ends). Throws if the horizon exceeds
// the series.
struct WindOnMesh {
  Eigen::VectorXd t_s, w_mps, dw_dt_mps2;
};
WindOnMesh ResampleWind(const WindSeries& w, int nodes, double horizon_s,
                        double t0_s = 0.0);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_WIND_WIND_SERIES_H_
