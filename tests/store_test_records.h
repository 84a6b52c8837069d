// Deterministic plant records for the results-store tests and their writer
// program (store_writer_main.cc): plant i of a sweep and its m solves are a
// function of (i, m) alone, so a reader can check every stored value.
#ifndef FOWTCCD_TESTS_STORE_TEST_RECORDS_H_
#define FOWTCCD_TESTS_STORE_TEST_RECORDS_H_

#include <cmath>
#include <string>

#include "core/outer/plant_record.h"
#include "core/outer/results_store.h"

namespace fowtccd::testing {

// Plant i of a 20 x 20 x 20 grid, values with inexact binary fractions.
inline PlantKey StoreTestKey(int i) {
  PlantKey k;
  k.cs_m = 40.0 + 0.1 * (i % 20);
  k.cd_m = 10.0 + (i / 20 % 20) / 3.0;
  k.theta_max_deg = 4.0 + 0.7 * (i / 400);
  k.omega_max_radps = 0.79168 + 1e-3 * (i % 7);
  return k;
}

inline PlantRecord StoreTestPlant(int i, int solves) {
  PlantRecord r;
  r.key = StoreTestKey(i);
  r.design_feasible = i % 13 != 5;
  if (!r.design_feasible) {
    r.reason = "statically unstable (plant " + std::to_string(i) + ")";
    solves = 0;
  }
  for (int c = 1; c <= solves; ++c) {
    SolveRecord v;
    v.wind_case = c;
    v.wind_mean_mps = 2.0 + 2.0 * c;
    v.status = (i + c) % 9 == 0 ? OcpStatus::kInfeasible : OcpStatus::kOptimal;
    v.avg_power_W = 1.5e7 / (1.0 + i + c / 7.0);
    v.objective = -v.avg_power_W / 3.0 + 1e-9 * i;
    v.iterations = 10 + (i * 7 + c) % 40;
    v.solve_time_s = 0.01 * c + 1e-5 * i;
    const char* verdicts[] = {"consistent", "drifted", "stalled", "diverged"};
    const bool optimal = v.status == OcpStatus::kOptimal;
    v.replay_verdict = optimal ? verdicts[(i + c) % 4] : "none";
    v.replay_avg_power_W = optimal ? v.avg_power_W * (1 + 1e-3 / c) : std::nan("");
    v.power_ceiling_W = 2e7 / 3.0 * c + 1e-7 * i;
    r.solves.push_back(v);
  }
  r.elapsed_s = 0.123 * (i + 1);
  return r;
}

inline PlantSummary StoreTestSummary(int i) {
  PlantSummary s;
  s.aep_MWh = 6.0e4 + i / 3.0;
  s.capex_per_kW = 3.9e3 + i / 7.0;
  s.lcoe_per_MWh = 95.0 + i / 11.0;
  s.infeasible_cases = i % 3;
  return s;
}

}  // namespace fowtccd::testing

#endif  // FOWTCCD_TESTS_STORE_TEST_RECORDS_H_
