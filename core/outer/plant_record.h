// What one plant evaluation produces, as the outer loop stores and reports it.
//
// A plant evaluation (plant_evaluation.h) trims and linearizes the design
// x_p = (c_s, c_d), then solves Problem (OC) for every wind case of the
// study at one pitch limit Theta_max and one speed limit omega_max. A design
// that is statically unstable or cannot be trimmed is infeasible before any
// solve (design_feasible = false, `reason` says why, no solve records). The
// economics (core/economics) are computed from these records, never stored
// as their only copy: cost settings are post-processing.
#ifndef FOWTCCD_CORE_OUTER_PLANT_RECORD_H_
#define FOWTCCD_CORE_OUTER_PLANT_RECORD_H_

#include <string>
#include <vector>

#include "core/ocp/ocp_status.h"

namespace fowtccd {

// One point of the outer loop's design space and the limits of its control
// problems.
struct PlantKey {
  double cs_m = 0;             // column spacing c_s
  double cd_m = 0;             // outer column diameter c_d
  double theta_max_deg = 0;    // platform-pitch bound
  double omega_max_radps = 0;  // generator-speed bound
};

// One inner solve: Problem (OC) for one wind case of one plant.
struct SolveRecord {
  int wind_case = 0;           // 1-based, as in the config's wind_cases
  double wind_mean_mps = 0;    // the case's design mean speed
  OcpStatus status = OcpStatus::kFailed;  // its text only in the store and files
  double avg_power_W = 0;      // mean generator power (meaningful if optimal)
  double objective = 0;        // J / t_f of Problem (OC)
  int iterations = 0;          // the backend's iteration count
  double solve_time_s = 0;     // wall clock of the solve
  // The optimum replayed on the plant's nonlinear ROM (core/replay): its
  // verdict ("consistent", "drifted", "stalled", "diverged"; "none" when
  // nothing was replayed: the solve is not optimal, or the ROM has no trim
  // at the case's initial wind) and mean power (NaN when not replayed), and
  // the rotor's power ceiling in the case's wind.
  std::string replay_verdict = "none";
  double replay_avg_power_W = 0;
  double power_ceiling_W = 0;
};

struct PlantRecord {
  PlantKey key;
  bool design_feasible = true;  // false: unstable or untrimmable, no solves
  std::string reason;           // why the design is infeasible (else empty)
  std::vector<SolveRecord> solves;  // one per wind case, in case order
  double elapsed_s = 0;         // wall clock of the whole evaluation
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OUTER_PLANT_RECORD_H_
