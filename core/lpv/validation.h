// The paper's LPV validation checks (its Sec. 2.2 and 3):
//   P1 identical state/input/output structure at every wind;
//   P2 similar sparsity patterns (how many entries change pattern);
//   P3 stationarity of the interpolated operating points: with a nonlinear
//      model, max |f(xi_o(w), u_o(w), w)| on a fine wind grid; without one,
//      the largest interpolated rate state (they must stay ~0);
//   P4 alternate-point test: train on every other wind, predict the rest
//      (operating points, platform-pitch and tower mode frequencies of A,
//      normalized entries of B);
//   P5 H-infinity error of the predicted models at the left-out winds for
//      the channels (gen speed, platform pitch) x (gen torque, blade pitch);
//   P6 time domain (nonlinear model needed): nonlinear ROM vs LPV vs one LTI
//      model at the average wind under the same step-like wind and inputs;
// and the plant-direction check: interpolate over (c_s, c_d) at 12 m/s and
// compare with models linearized at left-out plant designs.
#ifndef FOWTCCD_CORE_LPV_VALIDATION_H_
#define FOWTCCD_CORE_LPV_VALIDATION_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/lpv/frequency_response.h"
#include "core/lpv/lpv_model.h"
#include "core/lpv/plant_grid.h"
#include "core/model/fowt_model.h"

namespace fowtccd {

// Frequencies per channel and wind in ValidationReport::responses, log-spaced
// over SweepOptions' range.
inline constexpr int kResponsePoints = 200;

struct ValidationOptions {
  LpvOptions lpv;
  SweepOptions sweep;
  double p3_wind_step_mps = 0.1;
};

struct HinfRow {
  double wind_mps;
  std::string channel;  // "<state>/<input>"
  double hinf_err;      // absolute, in the channel's SI units
  double hinf_err_db;   // 20 log10(hinf_err)
  double hinf_rel;      // hinf_err / ||G_true||_inf
  double omega_radps;   // where the error peaks
  bool training;        // true: a training wind (error ~0 by construction)
};

// |G(j omega)| of one channel at a left-out wind: the true model and the
// LPV model trained without that wind (P5's two models), on a log grid.
struct ResponseRow {
  double wind_mps;
  std::string channel;
  double omega_radps;
  double mag_true;
  double mag_lpv;
};

struct AlternateRow {
  double wind_mps;
  std::string quantity;
  double truth;
  double predicted;
};

struct TimeDomainResult {
  double w_avg_mps = 0;
  std::vector<double> t, wind, pitch_nl, pitch_lpv, pitch_lti, speed_nl,
      speed_lpv, speed_lti;
  double pitch_rms_lpv = 0, pitch_rms_lti = 0, pitch_max_lpv = 0,
         pitch_max_lti = 0;
  double speed_rms_lpv = 0, speed_rms_lti = 0, speed_max_lpv = 0,
         speed_max_lti = 0;
};

struct PlantCheckRow {
  double column_spacing_m, column_diameter_m;
  std::string channel;
  double hinf_err, hinf_err_db, hinf_rel;
};

struct ValidationReport {
  std::string source;
  int n_models = 0;
  SparsityReport sparsity;
  std::string p3_kind;  // "nonlinear residual" or "rate states"
  double p3_max = 0;
  double p3_worst_wind_mps = 0;
  std::vector<AlternateRow> alternate;
  std::vector<HinfRow> hinf;
  std::vector<ResponseRow> responses;  // left-out winds, kResponsePoints each
  double max_hinf_err_db = -1e300;  // over left-out winds and channels
  double worst_wind_mps = 0;
  std::string worst_channel;
};

// P1-P5 on `set`; P3 uses `nonlinear` when given (its plant must be the
// set's). Throws InputError when the set is not a valid LPV source or lacks
// the channels' states/inputs.
ValidationReport ValidateLpv(const LinearModelSet& set,
                             const FowtModel* nonlinear,
                             const ValidationOptions& options = {});

// P6 with the step-like wind of the paper's Sec. 3.3 (steps 8, 10, 12, 14,
// 16, 17 m/s every 100 s with 5 s cosine ramps; w_avg = 12.83 m/s) and the
// scheduled inputs u_o(w(t)) plus small sinusoids, simulated by RK4.
TimeDomainResult TimeDomainCheck(const FowtModel& nonlinear,
                                 const LpvModel& lpv, double dt_s = 0.02);

// Plant direction at `wind`: models interpolated over the config's plant grid
// at the centres of its feasible cells (up to `max_points`) against the ROM
// linearized there.
std::vector<PlantCheckRow> PlantDirectionCheck(
    const StudyConfig& config, std::shared_ptr<const RotorPerformance> rotor,
    double wind_mps, PlantInterpolation method, int max_points,
    const SweepOptions& sweep = {});

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_LPV_VALIDATION_H_
