#include "apps/mpi/plant_pool.h"

#include <chrono>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#include "core/util/error.h"

namespace fowtccd {

namespace {

enum Tag : int {
  kReady = 1,   // r -> 0, empty: the first request
  kResult = 2,  // r -> 0, a plant message, and the next request
  kAssign = 3,  // 0 -> r, a plant assignment
  kStop = 4,    // 0 -> r, empty: the pool is closed
};

[[noreturn]] void Unexpected(int tag, int from) {
  throw std::runtime_error("work queue: unexpected message tag " + std::to_string(tag) +
                           " from rank " + std::to_string(from));
}

}  // namespace

void AbortJob(const MpiSession& mpi, const std::string& what, const std::exception& e) {
  const int code = dynamic_cast<const InputError*>(&e) != nullptr ? 1 : 3;
  mpi.Abort(what + ": rank " + std::to_string(mpi.rank()) + ": " + e.what(), code);
}

PlantPool::PlantPool(const MpiSession& mpi, std::string what)
    : mpi_(mpi), what_(std::move(what)), idle_(mpi.size(), false), assigned_(mpi.size(), -1) {
  if (mpi.rank() != 0) throw std::logic_error("PlantPool: rank 0 only");
}

void PlantPool::Run(const std::vector<PlantKey>& keys, const PlantJob& local,
                    const std::function<void(const PlantMessage&, int rank)>& on_done) {
  if (closed_) throw std::logic_error("PlantPool::Run after Close");
  const std::size_t n = keys.size();
  // Guards next, done and error; done holds rank 0's own finished plants.
  std::mutex mu;
  std::size_t next = 0;
  std::deque<PlantMessage> done;
  std::exception_ptr error;
  const auto take = [&](std::size_t* j) {
    std::lock_guard<std::mutex> lock(mu);
    if (next == n) return false;
    *j = next++;
    return true;
  };
  std::thread worker([&] {
    try {
      std::size_t j = 0;
      while (take(&j)) {
        PlantMessage m = local(j, keys[j]);
        m.index = j;
        std::lock_guard<std::mutex> lock(mu);
        done.push_back(std::move(m));
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      error = std::current_exception();
    }
  });
  try {
    const auto hand_out = [&](int r) {
      std::size_t j = 0;
      if (take(&j)) {
        idle_[r] = false;
        assigned_[r] = static_cast<long long>(j);
        mpi_.Send(r, kAssign, PackPlantAssignment({j, keys[j]}));
      } else {
        idle_[r] = true;
      }
    };
    for (int r = 1; r < mpi_.size(); ++r) {
      if (idle_[r]) hand_out(r);
    }
    std::size_t finished = 0;
    while (finished < n) {
      bool busy = false;
      std::deque<PlantMessage> mine;
      {
        std::lock_guard<std::mutex> lock(mu);
        if (error) std::rethrow_exception(error);
        mine.swap(done);
      }
      for (const PlantMessage& m : mine) {
        on_done(m, 0);
        ++finished;
        busy = true;
      }
      MpiSession::Message msg;
      while (mpi_.Poll(&msg)) {
        busy = true;
        const int r = msg.source;
        if (msg.tag == kResult) {
          const PlantMessage m = UnpackPlantMessage(msg.bytes);
          if (assigned_[r] < 0 || m.index != static_cast<std::size_t>(assigned_[r])) {
            throw std::runtime_error("work queue: rank " + std::to_string(r) +
                                     " returned job " + std::to_string(m.index) +
                                     ", not the one it was given");
          }
          assigned_[r] = -1;
          on_done(m, r);
          ++finished;
        } else if (msg.tag != kReady || idle_[r] || assigned_[r] >= 0) {
          Unexpected(msg.tag, r);
        }
        hand_out(r);
      }
      if (!busy) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    worker.join();
    if (error) std::rethrow_exception(error);
  } catch (const std::exception& e) {
    AbortJob(mpi_, what_, e);
  }
}

void PlantPool::Close() {
  try {
    if (closed_) return;
    closed_ = true;
    for (int r = 1; r < mpi_.size(); ++r) {
      while (!idle_[r]) {
        const MpiSession::Message msg = mpi_.Receive(r);
        if (msg.tag != kReady || assigned_[r] >= 0) Unexpected(msg.tag, r);
        idle_[r] = true;
      }
      mpi_.Send(r, kStop, "");
    }
  } catch (const std::exception& e) {
    AbortJob(mpi_, what_, e);
  }
}

void ServePlants(const MpiSession& mpi, const PlantJob& job, const std::string& what) {
  try {
    mpi.Send(0, kReady, "");
    while (true) {
      const MpiSession::Message msg = mpi.Receive(0);
      if (msg.tag == kStop) return;
      if (msg.tag != kAssign) Unexpected(msg.tag, 0);
      const PlantAssignment a = UnpackPlantAssignment(msg.bytes);
      PlantMessage m = job(a.index, a.key);
      m.index = a.index;
      mpi.Send(0, kResult, PackPlantMessage(m));
    }
  } catch (const std::exception& e) {
    AbortJob(mpi, what, e);
  }
}

}  // namespace fowtccd
