// A finished plant as bytes, from the rank that evaluated it to rank 0,
// which stores it (one PutPlant, as a plant evaluated on rank 0); and the
// assignment of a plant, from rank 0 to the rank that evaluates it.
//
// Layout (native byte order and IEEE doubles: every rank runs the same
// build on one kind of host, so a double crosses bit for bit):
//   u32 magic "FPM2" | u64 index into the sweep order | PlantKey (4 f64)
//   | u8 design_feasible | str reason | u32 n, n x SolveRecord
//     (i32 wind_case, f64 wind_mean_mps, str status, f64 avg_power_W,
//      f64 objective, i32 iterations, f64 solve_time_s, str replay_verdict,
//      f64 replay_avg_power_W, f64 power_ceiling_W)
//   | f64 record.elapsed_s | PlantSummary (f64 aep_MWh,
//     f64 capex_per_kW, f64 lcoe_per_MWh, i32 infeasible_cases)
//   | f64 evaluate_s (wall clock of the evaluate call)
// with str = u32 length and the bytes.
#ifndef FOWTCCD_APPS_MPI_PLANT_MESSAGE_H_
#define FOWTCCD_APPS_MPI_PLANT_MESSAGE_H_

#include <cstddef>
#include <string>

#include "core/outer/plant_record.h"
#include "core/outer/results_store.h"

namespace fowtccd {

struct PlantMessage {
  std::size_t index = 0;  // the assignment's index
  PlantRecord record;
  PlantSummary summary;
  double evaluate_s = 0;
};

std::string PackPlantMessage(const PlantMessage& m);

// Throws std::runtime_error "plant message: ..." for bytes that are not
// exactly one packed message (wrong magic, truncated, trailing bytes).
PlantMessage UnpackPlantMessage(const std::string& bytes);

// A plant handed out, from rank 0 to the rank that evaluates it:
//   u32 magic "FPA1" | u64 index (the caller's job number) | PlantKey (4 f64).
struct PlantAssignment {
  std::size_t index = 0;
  PlantKey key;
};
std::string PackPlantAssignment(const PlantAssignment& a);
// Throws std::runtime_error "plant assignment: ..." for bytes that are not
// exactly one packed assignment.
PlantAssignment UnpackPlantAssignment(const std::string& bytes);

}  // namespace fowtccd

#endif  // FOWTCCD_APPS_MPI_PLANT_MESSAGE_H_
