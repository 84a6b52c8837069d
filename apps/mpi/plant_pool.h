// The processes of an MPI job as a pool of plant evaluators working for
// rank 0, in rounds: the sweep is one round over its pending plants, the
// optimizer one round per batch.
//
//   rank 0, calling thread  PlantPool::Run(keys, ...): hands the jobs
//                           0 .. n-1 (job j evaluates keys[j]) out in
//                           order, one at a time, to whichever process
//                           asks, and passes every finished plant to
//                           on_done, on this thread, as it arrives (so the
//                           store has one writer); waits are MPI_Iprobe
//                           and 1 ms sleeps, no core spent waiting;
//   rank 0, one thread      evaluates jobs of the same round with `local`
//                           (rank 0 is a worker too: on a 2-core host with
//                           2 ranks a pure coordinator would idle a core);
//   rank r > 0              ServePlants: asks for a job, evaluates it,
//                           sends the plant (plant_message.h) with the
//                           next request; between rounds it waits in a
//                           receive that does not spin; returns when rank 0
//                           calls Close().
// Which process evaluates which job depends on timing; each job's result
// must not (for results independent of the order, evaluate cold).
//
// Failures. An exception on rank 0 inside Run (a job, on_done, an MPI
// call, a malformed or unexpected message) or in a worker ends the job:
// MPI_Abort after one line "<what>: rank R: <message>" on stderr, exit
// status 1 for InputError and 3 otherwise. A process that dies is reported
// by the launcher, which ends the others (OpenMPI's mpirun does; under
// Slurm use srun --kill-on-bad-exit=1).
#ifndef FOWTCCD_APPS_MPI_PLANT_POOL_H_
#define FOWTCCD_APPS_MPI_PLANT_POOL_H_

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "apps/mpi/mpi_session.h"
#include "apps/mpi/plant_message.h"
#include "core/outer/plant_record.h"

namespace fowtccd {

// Evaluates job `index` (the plant `key`); the pool sets the message's
// index to `index`. Called on one thread per process.
using PlantJob = std::function<PlantMessage(std::size_t index, const PlantKey& key)>;

// Writes "<what>: rank R: <e.what()>" and ends the job, exit status 1 for
// an InputError and 3 otherwise.
[[noreturn]] void AbortJob(const MpiSession& mpi, const std::string& what, const std::exception& e);

class PlantPool {
 public:
  // Rank 0 only (std::logic_error elsewhere). `what` names the program in
  // the abort line.
  PlantPool(const MpiSession& mpi, std::string what);

  // One round: every job evaluated once, by `local` on rank 0's second
  // thread or by a worker; on_done(message, rank) on the calling thread for
  // each. Returns when every job is done. Aborts the job on failure.
  void Run(const std::vector<PlantKey>& keys, const PlantJob& local,
           const std::function<void(const PlantMessage&, int rank)>& on_done);

  // Waits until every worker has asked for work, then stops them. Aborts
  // the job on failure.
  void Close();

 private:
  const MpiSession& mpi_;
  std::string what_;
  std::vector<bool> idle_;            // per rank: asked for work, none given
  std::vector<long long> assigned_;   // per rank: its job in this round, or -1
  bool closed_ = false;
};

// Ranks r > 0: serves rank 0's pool until it closes. Aborts the job on
// failure.
void ServePlants(const MpiSession& mpi, const PlantJob& job, const std::string& what);

}  // namespace fowtccd

#endif  // FOWTCCD_APPS_MPI_PLANT_POOL_H_
