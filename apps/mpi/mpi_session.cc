#include "apps/mpi/mpi_session.h"

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "core/util/error.h"

namespace fowtccd {

namespace {

// Throws "call: the library's message" unless rc is MPI_SUCCESS.
void Check(int rc, const char* call) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  if (MPI_Error_string(rc, text, &len) != MPI_SUCCESS) len = 0;
  throw std::runtime_error(std::string(call) + ": " +
                           (len > 0 ? std::string(text, len) : "error " + std::to_string(rc)));
}

void Nap() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

}  // namespace

bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

MpiSession::MpiSession() {
  if (!LaunchedByMpi()) return;
  int provided = 0;
  Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  initialized_ = true;
  Check(MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
  if (provided < MPI_THREAD_FUNNELED) {
    throw std::runtime_error("MPI_Init_thread: the MPI library does not provide "
                             "MPI_THREAD_FUNNELED");
  }
  Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  Check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
  MPI_Comm local;
  Check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local),
        "MPI_Comm_split_type");
  Check(MPI_Comm_size(local, &local_size_), "MPI_Comm_size");
  Check(MPI_Comm_free(&local), "MPI_Comm_free");
}

MpiSession::~MpiSession() {
  if (initialized_) MPI_Finalize();
}

void MpiSession::Abort(const std::string& line, int code) const {
  std::cerr << line << "\n" << std::flush;
  if (initialized_) MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

void MpiSession::Send(int dest, int tag, const std::string& bytes) const {
  if (!initialized_) throw std::logic_error("MpiSession::Send: MPI is not initialized");
  Check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag,
                 MPI_COMM_WORLD),
        "MPI_Send");
}

namespace {

// Receives one message from `source` (or MPI_ANY_SOURCE) if one has arrived.
bool TryReceive(int source, MpiSession::Message* m) {
  int flag = 0;
  MPI_Status st;
  Check(MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
  if (!flag) return false;
  int n = 0;
  Check(MPI_Get_count(&st, MPI_BYTE, &n), "MPI_Get_count");
  m->source = st.MPI_SOURCE;
  m->tag = st.MPI_TAG;
  m->bytes.assign(static_cast<size_t>(n), '\0');
  Check(MPI_Recv(m->bytes.data(), n, MPI_BYTE, m->source, m->tag, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE),
        "MPI_Recv");
  return true;
}

}  // namespace

bool MpiSession::Poll(Message* message) const {
  return initialized_ && TryReceive(MPI_ANY_SOURCE, message);
}

MpiSession::Message MpiSession::Receive(int source) const {
  if (!initialized_) throw std::logic_error("MpiSession::Receive: MPI is not initialized");
  Message m;
  while (!TryReceive(source, &m)) Nap();
  return m;
}

MpiSession::SetupVerdict MpiSession::AgreeOnSetup(bool failed) const {
  SetupVerdict v;
  v.root_failed = failed && rank_ == 0;
  v.any_failed = failed;
  if (!initialized_ || size_ == 1) return v;
  int mine[2] = {failed && rank_ == 0 ? 1 : 0, failed ? 1 : 0}, all[2] = {0, 0};
  Check(MPI_Allreduce(mine, all, 2, MPI_INT, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
  v.root_failed = all[0] != 0;
  v.any_failed = all[1] != 0;
  return v;
}

void MpiSession::Broadcast(std::vector<std::size_t>* values) const {
  if (!initialized_ || size_ == 1) return;
  std::uint64_t n = values->size();
  Check(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::vector<std::uint64_t> buf(values->begin(), values->end());
  buf.resize(n);
  if (n > 0) {
    Check(MPI_Bcast(buf.data(), static_cast<int>(n), MPI_UINT64_T, 0, MPI_COMM_WORLD),
          "MPI_Bcast");
  }
  values->assign(buf.begin(), buf.end());
}

std::optional<int> SetUpOnEveryRank(const MpiSession& mpi, const std::string& what,
                                    const std::function<void()>& setup) {
  std::exception_ptr error;
  try {
    setup();
  } catch (...) {
    if (mpi.size() == 1) throw;
    error = std::current_exception();
  }
  if (mpi.size() == 1) return std::nullopt;
  const MpiSession::SetupVerdict v = mpi.AgreeOnSetup(error != nullptr);
  if (mpi.rank() == 0 && error) std::rethrow_exception(error);
  if (!v.any_failed) return std::nullopt;
  // One line from rank 0 if it failed, else from each rank that did.
  if (mpi.rank() == 0 || !error || v.root_failed) return 1;
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    std::cerr << what << ": rank " << mpi.rank() << ": " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << what << ": rank " << mpi.rank() << ": internal error: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace fowtccd
