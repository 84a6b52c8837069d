// The sweep of core/outer/sweep.h over the processes of an MPI job: one
// round of the plant pool (plant_pool.h) over the plants not yet stored, a
// dynamic queue in sweep order, so a slow plant holds up only the process
// evaluating it. Rank 0 alone owns the SweepWriter (store, progress) and
// stores every finished plant with one PutPlant.
//
// Each process warm-starts a plant from the nearest plant it evaluated
// itself in this run (core/outer/warm_starts.h; a plant handed to another
// process is Taken).
//
// Failures: as the pool's (an exception in any process ends the job with
// one line "<what>: rank R: <message>"). Plants stored before stay complete
// (one transaction each), so a rerun resumes.
#ifndef FOWTCCD_APPS_MPI_DISTRIBUTED_SWEEP_H_
#define FOWTCCD_APPS_MPI_DISTRIBUTED_SWEEP_H_

#include <string>
#include <vector>

#include "apps/mpi/mpi_session.h"
#include "core/outer/plant_record.h"
#include "core/outer/sweep.h"

namespace fowtccd {

struct DistributedSweepSummary {
  SweepSummary sweep;                  // rank 0's writer->Finish()
  std::vector<int> evaluated_by_rank;  // plants each rank evaluated
};

// Collective over the job. `writer`: rank 0's (non-null there, ignored
// elsewhere); `evaluate` is called on one thread per process. Returns the
// summary on rank 0, an empty one elsewhere. `what` names the program in
// the abort line.
DistributedSweepSummary RunDistributedSweep(const MpiSession& mpi, const std::vector<PlantKey>& order,
                                            SweepWriter* writer, const Evaluate& evaluate,
                                            const std::string& what);

}  // namespace fowtccd

#endif  // FOWTCCD_APPS_MPI_DISTRIBUTED_SWEEP_H_
