#include "apps/mpi/distributed_sweep.h"

#include <memory>
#include <stdexcept>

#include "apps/mpi/plant_pool.h"
#include "core/outer/warm_starts.h"
#include "core/util/clock.h"

namespace fowtccd {

namespace {

// One process's evaluations and warm starts, fed plants by their position
// in `pending` (ascending: the pool hands them out in order).
class LocalEvaluator {
 public:
  LocalEvaluator(const std::vector<PlantKey>& order, const std::vector<std::size_t>& pending,
                 const Evaluate& evaluate)
      : order_(order), pending_(pending), evaluate_(evaluate), results_(order.size()),
        warm_(order, pending, &results_) {}

  // Evaluates pending[n] (the message's index is n); the plants between
  // the last one evaluated here and n went to other processes.
  PlantMessage Run(std::size_t n) {
    if (n >= pending_.size() || n < seen_) {
      throw std::runtime_error("work queue: plant position " + std::to_string(n) +
                               " out of turn");
    }
    for (std::size_t m = seen_; m < n; ++m) warm_.Taken(pending_[m]);
    seen_ = n + 1;
    const std::size_t i = pending_[n];
    const EvaluatedPlant* neighbour = warm_.Start(i);
    const double t0 = SteadySeconds();
    EvaluatedPlant e = evaluate_(order_[i], neighbour);
    PlantMessage m{n, e.record, e.summary, SteadySeconds() - t0};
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

}  // namespace

DistributedSweepSummary RunDistributedSweep(const MpiSession& mpi,
                                            const std::vector<PlantKey>& order,
                                            SweepWriter* writer, const Evaluate& evaluate,
                                            const std::string& what) {
  if (mpi.rank() == 0 && writer == nullptr) {
    throw std::logic_error("RunDistributedSweep: rank 0 needs the writer");
  }
  DistributedSweepSummary out;
  try {
    std::vector<std::size_t> pending;
    if (mpi.rank() == 0) pending = writer->pending();
    mpi.Broadcast(&pending);
    LocalEvaluator ev(order, pending, evaluate);
    const PlantJob job = [&](std::size_t n, const PlantKey&) { return ev.Run(n); };
    if (mpi.rank() != 0) {
      ServePlants(mpi, job, what);
      return out;
    }
    std::vector<PlantKey> keys;
    for (std::size_t i : pending) keys.push_back(order[i]);
    out.evaluated_by_rank.assign(mpi.size(), 0);
    PlantPool pool(mpi, what);
    pool.Run(keys, job, [&](const PlantMessage& m, int rank) {
      writer->Store(pending[m.index], m.record, m.summary, m.evaluate_s);
      ++out.evaluated_by_rank[rank];
    });
    pool.Close();
    out.sweep = writer->Finish();
  } catch (const std::exception& e) {
    AbortJob(mpi, what, e);
  }
  return out;
}

}  // namespace fowtccd
