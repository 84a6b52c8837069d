// Rotor-effective turbulent wind for the DLC 1.1 cases: IEC 61400-1 ed. 3
// normal turbulence model (NTM), Kaimal spectrum, rotor-disk averaging.
//
// Longitudinal spectrum (IEC 61400-1 ed. 3, Annex B, Kaimal):
//   f S(f) / sigma^2 = 4 f L / V / (1 + 6 f L / V)^(5/3),
//   sigma = I_ref (0.75 V + 5.6),  L = 8.1 Lambda_1  (Lambda_1 = 42 m for
//   hub heights above 60 m).
// The rotor-effective (disk-averaged) wind has the spectrum chi^2(f) S(f),
// with the aerodynamic admittance of the disk computed from the IEC
// exponential coherence
//   Coh(r, f) = exp(-12 sqrt((f r / V)^2 + (0.12 r / L_c)^2)),  L_c = 8.1 Lambda_1,
// as chi^2(f) = (1/A^2) int_A int_A Coh(|x1 - x2|, f) dA1 dA2, evaluated on
// an equal-area polar grid of the disk (the usual construction of a
// rotor-averaging filter, e.g. Veers 1988, SAND88-0152; Schlipf et al. 2013).
// The series is synthesized by the spectral (random-phase) method with an
// inverse FFT; phases come from a SplitMix64 stream of the seed, so a seed
// gives the same series on every platform (up to floating-point rounding).
#ifndef FOWTCCD_CORE_WIND_TURBULENCE_H_
#define FOWTCCD_CORE_WIND_TURBULENCE_H_

#include <cstdint>

#include "core/config/study_config.h"
#include "core/wind/wind_series.h"

namespace fowtccd {

struct TurbulenceOptions {
  double mean_speed_mps = 10;
  double reference_intensity = 0.14;  // I_ref, class B
  double scale_parameter_m = 42;      // Lambda_1
  double rotor_radius_m = 120.97;
  double duration_s = 600;
  double time_step_s = 0.05;
  uint64_t seed = 1;
  int disk_rings = 8;      // equal-area rings of the disk grid
  int disk_sectors = 16;   // points per ring
  // Checks ranges; the message names the field.
  bool IsValid(std::string* error) const;
};

double IecSigma1(double reference_intensity, double mean_speed_mps);
double KaimalSpectrum(double f_hz, double sigma, double length_m, double v_mps);
// chi^2(f) of the disk, 1 at f -> 0 (for L_c >> R) falling with f.
double RotorAdmittance(double f_hz, double v_mps, double radius_m,
                       double coherence_length_m, int rings, int sectors);

WindSeries GenerateRotorEffectiveWind(const TurbulenceOptions& options);

// The config's wind case `index` (1-based, as the paper numbers them).
TurbulenceOptions WindCaseOptions(const StudyConfig& config, int index);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_WIND_TURBULENCE_H_
