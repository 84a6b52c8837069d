#include "apps/mpi/distributed_sweep.h"

#include <chrono>
#include <cstdint>
#include <cstring>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "apps/mpi/plant_message.h"
#include "core/outer/warm_starts.h"
#include "core/util/error.h"

namespace fowtccd {

namespace {

enum Tag : int {
  kReady = 1,   // r -> 0, empty: the first request
  kResult = 2,  // r -> 0, a plant message, and the next request
  kAssign = 3,  // 0 -> r, u64 position of the plant in the pending list
  kStop = 4,    // 0 -> r, empty: every plant is stored
};

double Seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::string IndexBytes(std::size_t i) {
  const std::uint64_t v = i;
  return std::string(reinterpret_cast<const char*>(&v), sizeof v);
}

std::size_t BytesIndex(const std::string& b) {
  if (b.size() != sizeof(std::uint64_t)) {
    throw std::runtime_error("work queue: an assignment of " + std::to_string(b.size()) +
                             " bytes, expected 8");
  }
  std::uint64_t v = 0;
  std::memcpy(&v, b.data(), sizeof v);
  return static_cast<std::size_t>(v);
}

// One process's evaluations and warm starts, fed plants by their position
// in `pending` (ascending: the queue hands them out in order).
class LocalEvaluator {
 public:
  LocalEvaluator(const std::vector<PlantKey>& order, const std::vector<std::size_t>& pending,
                 const Evaluate& evaluate)
      : order_(order), pending_(pending), evaluate_(evaluate), results_(order.size()),
        warm_(order, pending, &results_) {}

  // Evaluates pending[n]; the plants between the last one evaluated here
  // and n went to other processes.
  PlantMessage Run(std::size_t n) {
    if (n >= pending_.size() || n < seen_) {
      throw std::runtime_error("work queue: plant position " + std::to_string(n) +
                               " out of turn");
    }
    for (std::size_t m = seen_; m < n; ++m) warm_.Taken(pending_[m]);
    seen_ = n + 1;
    const std::size_t i = pending_[n];
    const EvaluatedPlant* neighbour = warm_.Start(i);
    const double t0 = Seconds();
    EvaluatedPlant e = evaluate_(order_[i], neighbour);
    PlantMessage m{i, e.record, e.summary, Seconds() - t0};
    results_[i] = std::make_unique<EvaluatedPlant>(std::move(e));
    warm_.Returned(i);
    return m;
  }

 private:
  const std::vector<PlantKey>& order_;
  const std::vector<std::size_t>& pending_;
  const Evaluate& evaluate_;
  std::vector<std::unique_ptr<EvaluatedPlant>> results_;
  WarmStarts warm_;
  std::size_t seen_ = 0;
};

int ExitCode(const std::exception& e) {
  return dynamic_cast<const InputError*>(&e) != nullptr ? 1 : 3;
}

DistributedSweepSummary Coordinate(const MpiSession& mpi, const std::vector<PlantKey>& order,
                                   SweepWriter* writer, const Evaluate& evaluate,
                                   const std::string& what) {
  DistributedSweepSummary out;
  out.evaluated_by_rank.assign(mpi.size(), 0);
  std::vector<std::size_t> pending = writer->pending();
  mpi.Broadcast(&pending);

  // Guards next, done and error; done holds rank 0's own finished plants.
  std::mutex mu;
  std::size_t next = 0;  // position in pending of the next plant to hand out
  std::deque<PlantMessage> done;
  std::exception_ptr error;
  const auto take = [&](std::size_t* n) {
    std::lock_guard<std::mutex> lock(mu);
    if (next == pending.size()) return false;
    *n = next++;
    return true;
  };

  std::thread local([&] {
    try {
      LocalEvaluator ev(order, pending, evaluate);
      std::size_t n = 0;
      while (take(&n)) {
        PlantMessage m = ev.Run(n);
        std::lock_guard<std::mutex> lock(mu);
        done.push_back(std::move(m));
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      error = std::current_exception();
    }
  });

  try {
    // assigned[r]: the order index rank r is evaluating, or -1.
    std::vector<long long> assigned(mpi.size(), -1);
    std::vector<int> idle;
    std::size_t stored = 0;
    const auto hand_out = [&](int r) {
      std::size_t n = 0;
      if (take(&n)) {
        assigned[r] = static_cast<long long>(pending[n]);
        mpi.Send(r, kAssign, IndexBytes(n));
      } else {
        idle.push_back(r);
      }
    };
    while (stored < pending.size() || static_cast<int>(idle.size()) < mpi.size() - 1) {
      bool busy = false;
      std::deque<PlantMessage> mine;
      {
        std::lock_guard<std::mutex> lock(mu);
        if (error) std::rethrow_exception(error);
        mine.swap(done);
      }
      for (const PlantMessage& m : mine) {
        writer->Store(m.index, m.record, m.summary, m.evaluate_s);
        ++stored;
        ++out.evaluated_by_rank[0];
        busy = true;
      }
      MpiSession::Message msg;
      while (mpi.Poll(&msg)) {
        busy = true;
        const int r = msg.source;
        if (msg.tag == kResult) {
          const PlantMessage m = UnpackPlantMessage(msg.bytes);
          if (assigned[r] != static_cast<long long>(m.index)) {
            throw std::runtime_error("work queue: rank " + std::to_string(r) +
                                     " returned plant " + std::to_string(m.index) +
                                     ", not the one it was given");
          }
          assigned[r] = -1;
          writer->Store(m.index, m.record, m.summary, m.evaluate_s);
          ++stored;
          ++out.evaluated_by_rank[r];
        } else if (msg.tag != kReady) {
          throw std::runtime_error("work queue: unexpected message tag " +
                                   std::to_string(msg.tag) + " from rank " + std::to_string(r));
        }
        hand_out(r);
      }
      if (!busy) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    local.join();
    {
      std::lock_guard<std::mutex> lock(mu);
      if (error) std::rethrow_exception(error);
    }
    for (int r : idle) mpi.Send(r, kStop, "");
    out.sweep = writer->Finish();
    return out;
  } catch (const std::exception& e) {
    mpi.Abort(what + ": rank 0: " + e.what(), ExitCode(e));
  }
}

void Work(const MpiSession& mpi, const std::vector<PlantKey>& order, const Evaluate& evaluate) {
  std::vector<std::size_t> pending;
  mpi.Broadcast(&pending);
  LocalEvaluator ev(order, pending, evaluate);
  mpi.Send(0, kReady, "");
  while (true) {
    const MpiSession::Message msg = mpi.Receive(0);
    if (msg.tag == kStop) return;
    if (msg.tag != kAssign) {
      throw std::runtime_error("work queue: unexpected message tag " + std::to_string(msg.tag) +
                               " from rank 0");
    }
    mpi.Send(0, kResult, PackPlantMessage(ev.Run(BytesIndex(msg.bytes))));
  }
}

}  // namespace

DistributedSweepSummary RunDistributedSweep(const MpiSession& mpi,
                                            const std::vector<PlantKey>& order,
                                            SweepWriter* writer, const Evaluate& evaluate,
                                            const std::string& what) {
  if (mpi.rank() == 0 && writer == nullptr) {
    throw std::logic_error("RunDistributedSweep: rank 0 needs the writer");
  }
  try {
    if (mpi.rank() == 0) return Coordinate(mpi, order, writer, evaluate, what);
    Work(mpi, order, evaluate);
  } catch (const std::exception& e) {
    mpi.Abort(what + ": rank " + std::to_string(mpi.rank()) + ": " + e.what(), ExitCode(e));
  }
  return DistributedSweepSummary{};
}

}  // namespace fowtccd
