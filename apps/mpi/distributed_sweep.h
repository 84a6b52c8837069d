// The sweep of core/outer/sweep.h over the processes of an MPI job: a
// dynamic work queue on rank 0, so a slow plant holds up only the process
// evaluating it.
//
//   rank 0, main thread   owns the SweepWriter (store, progress): hands
//                         out the pending plants in sweep order, one at a
//                         time, to whichever process asks (MPI_Iprobe and
//                         1 ms sleeps: no core spent waiting), and stores
//                         every finished plant with one PutPlant;
//   rank 0, one thread    evaluates plants from the same queue (rank 0 is a
//                         worker too: on a 2-core host with 2 ranks a pure
//                         coordinator would idle a core);
//   rank r > 0            asks, evaluates on its main thread, sends the
//                         plant's record and summary (plant_message.h) with
//                         the next request, until told to stop.
// Each process warm-starts a plant from the nearest plant it evaluated
// itself in this run (core/outer/warm_starts.h; a plant handed to another
// process is Taken). The stop message goes out once every plant is stored.
//
// Failures. An exception in any process (an evaluation, a store write, an
// MPI call, a malformed message) ends the job: MPI_Abort, after one line
// "<what>: rank R: <message>" on stderr, exit status 1 for InputError and 3
// otherwise. A process that dies is reported by the launcher, which ends
// the others (OpenMPI's mpirun does; under Slurm use srun
// --kill-on-bad-exit=1). Plants stored before stay complete (one
// transaction each), so a rerun resumes.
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
