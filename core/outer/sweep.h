// A sweep of the outer loop: every plant of a c_s x c_d grid at one or
// several control limits, evaluated once and stored in the results store,
// resumable after a kill at any moment.
//
// Grid. An axis (min, max, count) has the values
//   v_i = min + (max - min) i / (count - 1),  i = 0 .. count - 1,
// with v_{count-1} = max exactly (the formula can miss it by an ulp), and
// count = 1 meaning the single value min (max is then ignored, as in the
// study config). The store compares keys as exact doubles, so the values
// are computed by this same arithmetic on every run.
//
// Order. For each (Theta_max, omega_max) pair, theta outer, omega inner, a
// serpentine (boustrophedon) walk: c_s index i ascending, and along each
// c_s row the c_d index j ascending for even i, descending for odd i, so
// consecutive plants of a block differ by one step of one index.
//
// Warm starts. A plant is warm-started from the nearest plant of the same
// limits already evaluated in this run by the same process
// (core/outer/warm_starts.h has the distance); ties go to the plant
// earliest in the order. Plants reused from the store are not candidates:
// the store keeps no warm-start payload.
//
// Resume rule (docs/store-format.md). A plant already stored under the
// settings hash is skipped (reused); every other plant is evaluated and
// stored by one PutPlant as soon as it is done, so after a kill the store
// holds complete plants only and a rerun of the same order evaluates
// exactly the rest.
#ifndef FOWTCCD_CORE_OUTER_SWEEP_H_
#define FOWTCCD_CORE_OUTER_SWEEP_H_

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/config/study_config.h"
#include "core/outer/plant_record.h"
#include "core/outer/progress.h"
#include "core/outer/results_store.h"
#include "core/outer/warm_starts.h"

namespace fowtccd {

// One axis of the grid: the config's AxisGrid (min, max, count), whose
// Values() are the grid values.
using AxisSpec = AxisGrid;

struct PlantGrid {
  AxisSpec cs;  // column spacing c_s [m]
  AxisSpec cd;  // outer column diameter c_d [m]
};

// axis.Values() (see the header comment) after checking the axis. Throws
// InputError naming `name` for count < 1, non-finite bounds, or min > max
// (count > 1 needs min < max).
std::vector<double> AxisValues(const AxisSpec& axis, const std::string& name);

// Plant evaluations one sweep may hold (grid x pitch limits x speed
// limits): the bookkeeping holds ~70 bytes a plant before any is evaluated
// (66 MB measured at 10^6), and 10^6 plants are ~220 core-hours at 0.8 s
// each. A 10^4 x 10^4 grid took 2.7 GB in 25 s before this bound.
inline constexpr double kMaxSweepPlants = 1e6;

// Every plant of the grid at every (theta, omega) pair, in sweep order.
// Throws InputError for an empty, non-finite, non-positive or repeated
// limit, a bad axis, or more than kMaxSweepPlants plants.
std::vector<PlantKey> SweepOrder(const PlantGrid& grid,
                                 const std::vector<double>& theta_max_degs,
                                 const std::vector<double>& omega_max_radps);

// What evaluating one plant gives the sweep: the record and economics to
// store, and an opaque warm-start payload that the evaluator alone reads
// (for a neighbour it is handed back unchanged; null for none).
struct EvaluatedPlant {
  PlantRecord record;
  PlantSummary summary;
  std::shared_ptr<const void> warm_start;
};

// Evaluates the plant `key`; `neighbour` is the nearest plant finished in
// this run (see NearestDone) or null. Must return a record whose key equals
// `key`. May throw: the sweep stops, stores what finished, and rethrows.
using Evaluate = std::function<EvaluatedPlant(const PlantKey& key,
                                              const EvaluatedPlant* neighbour)>;

struct SweepOptions {
  // Plants evaluated concurrently. 1: every evaluate call runs on the
  // calling thread, in order. W > 1: W worker threads take plants in sweep
  // order, each warm-started from the nearest plant finished when it
  // starts, and the calling thread stores results as they arrive. Each
  // evaluate call may itself use threads: the caller divides its cores
  // (workers x threads per evaluation <= cores).
  int workers = 1;
};

struct SweepSummary {
  int plants = 0;              // in the order
  int evaluated = 0;           // evaluated and stored by this run
  int reused = 0;              // already in the store
  int infeasible_designs = 0;  // over all plants, reused ones included
  int infeasible_cases = 0;    // sum of PlantSummary::infeasible_cases
  int solves = 0;              // solve records of the plants evaluated
  double elapsed_s = 0;        // wall clock of RunSweep
  double mean_plant_s = 0;     // mean wall clock of one evaluate call
};

// The writing side of a sweep: the one thread that owns the store (the
// calling thread of RunSweep; under MPI, rank 0's main thread). Plants of
// any worker or process arrive here and are stored one PutPlant each.
class SweepWriter {
 public:
  // Checks that the plants of `order` are distinct (InputError otherwise),
  // tells `progress` (may be null) the total and counts every plant already
  // stored under `settings_hash` as reused. `order`, `store` and `progress`
  // must outlive the writer.
  SweepWriter(const std::vector<PlantKey>& order, ResultsStore* store,
              std::string settings_hash, Progress* progress);

  // The plants not in the store, as indices into the order, ascending.
  const std::vector<std::size_t>& pending() const { return pending_; }

  // Stores the evaluation of order[i] (one PutPlant) and counts it;
  // `evaluate_s` is its wall clock. std::logic_error when record.key is not
  // order[i] (nothing stored); the store's errors propagate.
  void Store(std::size_t i, const PlantRecord& record, const PlantSummary& summary,
             double evaluate_s);

  // The counts, elapsed since construction; tells progress it finished.
  SweepSummary Finish();

 private:
  const std::vector<PlantKey>& order_;
  ResultsStore* store_;
  std::string hash_;
  Progress* progress_;
  double t_start_ = 0;
  double evaluate_total_s_ = 0;
  std::vector<std::size_t> pending_;
  SweepSummary summary_;
};

// Runs the sweep over `order` (plants must be distinct: InputError
// otherwise) into `store` under `settings_hash`, in one process (a
// SweepWriter on the calling thread). `progress` may be null; it is told
// the total, every reused and evaluated plant, and finished.
// A warm-start payload is kept only while it is the nearest finished plant
// of a plant not yet started, or the neighbour of a running evaluation
// (about two grid rows of payloads in a serpentine order); then it is
// dropped and the plant's record stays.
SweepSummary RunSweep(const std::vector<PlantKey>& order, ResultsStore* store,
                      const std::string& settings_hash,
                      const Evaluate& evaluate, const SweepOptions& options,
                      Progress* progress);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OUTER_SWEEP_H_
