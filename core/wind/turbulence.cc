#include "core/wind/turbulence.h"

#include <unsupported/Eigen/FFT>
#include <cmath>
#include <complex>
#include <vector>

#include "core/util/error.h"

namespace fowtccd {

namespace {
uint64_t SplitMix64(uint64_t* state) {
  uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double Uniform01(uint64_t* state) {
  return (SplitMix64(state) >> 11) * (1.0 / 9007199254740992.0);
}
}  // namespace

bool TurbulenceOptions::IsValid(std::string* e) const {
  auto bad = [&](const std::string& m) {
    if (e) *e = m;
    return false;
  };
  if (!(mean_speed_mps > 0 && mean_speed_mps < 80)) return bad("mean_speed_mps must be in (0, 80)");
  if (!(reference_intensity >= 0 && reference_intensity < 1)) return bad("reference_intensity must be in [0, 1)");
  if (!(scale_parameter_m > 0)) return bad("scale_parameter_m must be positive");
  if (!(rotor_radius_m > 0)) return bad("rotor_radius_m must be positive");
  if (!(time_step_s > 0) || !(duration_s >= 4 * time_step_s)) {
    return bad("duration_s must hold at least 4 time steps of time_step_s > 0");
  }
  if (disk_rings < 1 || disk_sectors < 1) return bad("disk grid needs >= 1 ring and sector");
  return true;
}

double IecSigma1(double iref, double v) { return iref * (0.75 * v + 5.6); }

double KaimalSpectrum(double f, double sigma, double L, double v) {
  return sigma * sigma * 4 * L / v / std::pow(1 + 6 * f * L / v, 5.0 / 3.0);
}

namespace {

// The distances (m) between all ordered pairs of the disk's quadrature
// points: `rings` rings of equal area, `sectors` points each, alternate
// rings staggered by half a sector.
std::vector<double> DiskPairDistances(double R, int rings, int sectors) {
  std::vector<double> x, y;
  for (int i = 0; i < rings; ++i) {
    const double r = R * std::sqrt((i + 0.5) / rings);
    for (int j = 0; j < sectors; ++j) {
      const double a = 2 * M_PI * (j + 0.5 * (i % 2)) / sectors;
      x.push_back(r * std::cos(a));
      y.push_back(r * std::sin(a));
    }
  }
  std::vector<double> d;
  d.reserve(x.size() * x.size());
  for (size_t a = 0; a < x.size(); ++a) {
    for (size_t b = 0; b < x.size(); ++b)
      d.push_back(std::hypot(x[a] - x[b], y[a] - y[b]));
  }
  return d;
}

double AdmittanceFromDistances(const std::vector<double>& d, double f, double v,
                               double lc) {
  double sum = 0;
  for (double di : d) {
    sum += std::exp(
        -12 * std::sqrt(std::pow(f * di / v, 2) + std::pow(0.12 * di / lc, 2)));
  }
  return sum / static_cast<double>(d.size());
}

}  // namespace

double RotorAdmittance(double f, double v, double R, double lc, int rings,
                       int sectors) {
  return AdmittanceFromDistances(DiskPairDistances(R, rings, sectors), f, v,
                                 lc);
}

WindSeries GenerateRotorEffectiveWind(const TurbulenceOptions& o) {
  std::string err;
  if (!o.IsValid(&err)) throw InputError("turbulence: " + err);
  int N = static_cast<int>(std::round(o.duration_s / o.time_step_s));
  if (N % 2) ++N;
  const double T = N * o.time_step_s, df = 1.0 / T;
  const double sigma = IecSigma1(o.reference_intensity, o.mean_speed_mps);
  const double L = 8.1 * o.scale_parameter_m;
  // Admittance on a log grid, interpolated in log f (it is smooth).
  const int nf = 120;
  const double f0 = df, f1 = 0.5 / o.time_step_s;
  std::vector<double> lf(nf), chi(nf);
  const std::vector<double> pairs =
      DiskPairDistances(o.rotor_radius_m, o.disk_rings, o.disk_sectors);
  for (int k = 0; k < nf; ++k) {
    lf[k] = std::log(f0) + (std::log(f1) - std::log(f0)) * k / (nf - 1);
    chi[k] =
        AdmittanceFromDistances(pairs, std::exp(lf[k]), o.mean_speed_mps, L);
  }
  auto admittance = [&](double f) {
    const double q = std::log(f);
    if (q <= lf.front()) return chi.front();
    if (q >= lf.back()) return chi.back();
    const double p = (q - lf[0]) / (lf[1] - lf[0]);
    const int i = std::min(nf - 2, static_cast<int>(p));
    const double a = p - i;
    return chi[i] + a * (chi[i + 1] - chi[i]);
  };
  std::vector<std::complex<double>> spec(N / 2 + 1, 0.0);
  uint64_t state = o.seed;
  for (int k = 1; k < N / 2; ++k) {
    const double f = k * df;
    const double amp = std::sqrt(2 * KaimalSpectrum(f, sigma, L, o.mean_speed_mps) *
                                 admittance(f) * df);
    const double phase = 2 * M_PI * Uniform01(&state);
    spec[k] = 0.5 * N * amp * std::complex<double>(std::cos(phase), std::sin(phase));
  }
  std::vector<double> u;
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  fft.inv(u, spec, N);
  WindSeries w;
  w.source = "IEC NTM Kaimal, V=" + Num(o.mean_speed_mps) + " m/s, seed " +
             std::to_string(o.seed);
  const int samples = static_cast<int>(std::round(o.duration_s / o.time_step_s)) + 1;
  for (int n = 0; n < samples; ++n) {
    w.t_s.push_back(n * o.time_step_s);
    w.speed_mps.push_back(o.mean_speed_mps + u[n % N]);
  }
  ValidateWindSeries(w);  // a negative sample is an error, never clamped
  return w;
}

TurbulenceOptions WindCaseOptions(const StudyConfig& c, int index) {
  const int n = static_cast<int>(c.wind_cases.mean_speeds_mps.size());
  if (index < 1 || index > n) {
    throw InputError("wind case: expected 1.." + std::to_string(n) + ", got " +
                     std::to_string(index));
  }
  TurbulenceOptions o;
  o.mean_speed_mps = c.wind_cases.mean_speeds_mps[index - 1];
  o.seed = static_cast<uint64_t>(c.wind_cases.seeds[index - 1]);
  o.reference_intensity = c.wind_cases.turbulence_reference_intensity;
  o.scale_parameter_m = c.wind_cases.turbulence_scale_parameter_m;
  o.rotor_radius_m = c.rotor.tip_radius_m;
  o.duration_s = c.wind_cases.horizon_s;
  o.time_step_s = c.wind_cases.time_step_s;
  return o;
}

}  // namespace fowtccd
