// One process's view of an MPI job (OpenMPI 4.1; any MPI-3 library), with
// every MPI call checked and the MPI header kept out of the callers.
//
// Launch. MPI is initialized only when an MPI launcher started the process
// (mpirun/mpiexec or srun: the environment holds OMPI_COMM_WORLD_SIZE,
// PMIX_RANK, PMI_RANK or PMI_SIZE); a program run by hand is a job of one
// process without MPI, rank 0 of size 1. Threads: MPI_THREAD_FUNNELED, so
// only the thread that built the session may call its methods (other
// threads of the process may run anything that is not MPI).
//
// Errors. MPI_COMM_WORLD returns errors instead of aborting; a failing call
// throws std::runtime_error "MPI_Send: <the library's error string>"
// (one line, naming the call). Abort() ends every process of the job.
//
// Waiting. Receive() and Poll() never block in the library: a wait is
// MPI_Iprobe and 1 ms sleeps, so a process waiting for a message costs no
// core (OpenMPI's blocking receive spins).
#ifndef FOWTCCD_APPS_MPI_MPI_SESSION_H_
#define FOWTCCD_APPS_MPI_MPI_SESSION_H_

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace fowtccd {

// Whether an MPI launcher started this process (see the header comment).
bool LaunchedByMpi();

class MpiSession {
 public:
  // Initializes MPI if LaunchedByMpi(); throws std::runtime_error if MPI
  // cannot be initialized or lacks MPI_THREAD_FUNNELED.
  MpiSession();
  // MPI_Finalize (when initialized and not aborted).
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // Processes of the job on this host (MPI_COMM_TYPE_SHARED); 1 without MPI.
  int local_size() const { return local_size_; }

  // Writes `line` and a newline to stderr, then ends the job with exit
  // status `code` (MPI_Abort; without MPI, std::_Exit).
  [[noreturn]] void Abort(const std::string& line, int code) const;

  // One message: its sender, tag and bytes.
  struct Message {
    int source = -1;
    int tag = -1;
    std::string bytes;
  };
  void Send(int dest, int tag, const std::string& bytes) const;
  // Receives one message from any process if one has arrived.
  bool Poll(Message* message) const;
  // Waits (without spinning) for the next message from `source`.
  Message Receive(int source) const;

  // Collective: whether each rank's setup failed, agreed by all.
  struct SetupVerdict {
    bool root_failed = false;  // rank 0 failed
    bool any_failed = false;
  };
  SetupVerdict AgreeOnSetup(bool failed) const;

  // Collective: rank 0's `values` on every rank.
  void Broadcast(std::vector<std::size_t>* values) const;

 private:
  bool initialized_ = false;
  int rank_ = 0;
  int size_ = 1;
  int local_size_ = 1;
};

// Runs `setup` on this process; in a job of several processes they then
// agree on whether every setup succeeded, before any work is handed out.
// Returns nullopt when all did. A failure of rank 0 (or of the only
// process) is rethrown, for its caller to report as usual; another rank
// that failed writes one line "<what>: rank R: <message>" ("internal
// error: " before the message unless it is an InputError) and gets exit
// status 1 (InputError) or 3; a rank that did not fail gets 1, silently.
std::optional<int> SetUpOnEveryRank(const MpiSession& mpi, const std::string& what,
                                    const std::function<void()>& setup);

}  // namespace fowtccd

#endif  // FOWTCCD_APPS_MPI_MPI_SESSION_H_
