#include "core/outer/sweep.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <utility>

#include "core/util/clock.h"
#include "core/util/error.h"

namespace fowtccd {

namespace {

std::string KeyText(const PlantKey& k) {
  return "(c_s " + Num(k.cs_m) + ", c_d " + Num(k.cd_m) + ", theta_max " +
         Num(k.theta_max_deg) + ", omega_max " + Num(k.omega_max_radps) + ")";
}

auto Tie(const PlantKey& k) {
  return std::tie(k.cs_m, k.cd_m, k.theta_max_deg, k.omega_max_radps);
}

bool SameKey(const PlantKey& a, const PlantKey& b) { return Tie(a) == Tie(b); }

void CheckLimits(const std::vector<double>& v, const std::string& name) {
  if (v.empty()) throw InputError("sweep: no " + name + " given");
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || !(v[i] > 0)) {
      throw InputError("sweep: " + name + " " + Num(v[i]) +
                       " must be a positive number");
    }
    for (size_t k = 0; k < i; ++k) {
      if (v[k] == v[i]) {
        throw InputError("sweep: " + name + " " + Num(v[i]) + " listed twice");
      }
    }
  }
}

}  // namespace

std::vector<double> AxisValues(const AxisSpec& axis, const std::string& name) {
  if (axis.count < 1) {
    throw InputError("plant grid " + name + ": count " +
                     std::to_string(axis.count) + " must be at least 1");
  }
  if (!std::isfinite(axis.min) || !std::isfinite(axis.max)) {
    throw InputError("plant grid " + name + ": min and max must be finite");
  }
  if (axis.count > 1 && !(axis.max > axis.min)) {
    throw InputError("plant grid " + name + ": max " + Num(axis.max) +
                     " must be greater than min " + Num(axis.min) +
                     " for count " + std::to_string(axis.count));
  }
  if (axis.count == 1 && axis.max < axis.min) {
    throw InputError("plant grid " + name + ": max " + Num(axis.max) +
                     " is less than min " + Num(axis.min));
  }
  return axis.Values();
}

std::vector<PlantKey> SweepOrder(const PlantGrid& grid,
                                 const std::vector<double>& theta_max_degs,
                                 const std::vector<double>& omega_max_radps) {
  const std::vector<double> cs = AxisValues(grid.cs, "c_s");
  const std::vector<double> cd = AxisValues(grid.cd, "c_d");
  CheckLimits(theta_max_degs, "pitch limit theta_max");
  CheckLimits(omega_max_radps, "speed limit omega_max");
  const double plants = static_cast<double>(cs.size()) * static_cast<double>(cd.size()) *
                        static_cast<double>(theta_max_degs.size()) *
                        static_cast<double>(omega_max_radps.size());
  if (plants > kMaxSweepPlants) {
    throw InputError("a sweep holds at most " + Num(kMaxSweepPlants) +
                     " plant evaluations (grid x limits), asked for " + Num(plants));
  }
  std::vector<PlantKey> order;
  order.reserve(static_cast<size_t>(plants));
  for (double theta : theta_max_degs) {
    for (double omega : omega_max_radps) {
      for (size_t i = 0; i < cs.size(); ++i) {
        for (size_t n = 0; n < cd.size(); ++n) {
          const size_t j = i % 2 == 0 ? n : cd.size() - 1 - n;
          order.push_back(PlantKey{cs[i], cd[j], theta, omega});
        }
      }
    }
  }
  return order;
}

SweepWriter::SweepWriter(const std::vector<PlantKey>& order, ResultsStore* store,
                         std::string settings_hash, Progress* progress)
    : order_(order), store_(store), hash_(std::move(settings_hash)), progress_(progress),
      t_start_(SteadySeconds()) {
  {
    std::vector<PlantKey> sorted = order;
    std::sort(sorted.begin(), sorted.end(),
              [](const PlantKey& a, const PlantKey& b) { return Tie(a) < Tie(b); });
    for (size_t i = 1; i < sorted.size(); ++i) {
      if (SameKey(sorted[i - 1], sorted[i])) {
        throw InputError("sweep: plant " + KeyText(sorted[i]) + " listed twice");
      }
    }
  }
  summary_.plants = static_cast<int>(order.size());
  if (progress_ != nullptr) progress_->Start(summary_.plants);
  // Reused plants, counted first (they are instant).
  for (size_t i = 0; i < order.size(); ++i) {
    if (!store_->HasPlant(hash_, order[i])) {
      pending_.push_back(i);
      continue;
    }
    // One verified read of the plant; its infeasible cases are those of its
    // solves that are not optimal (what the stored summary counts).
    const std::optional<PlantRecord> rec = store_->FindPlant(hash_, order[i]);
    const bool feasible = rec->design_feasible;
    int cases = 0;
    for (const SolveRecord& v : rec->solves) cases += v.status == OcpStatus::kOptimal ? 0 : 1;
    ++summary_.reused;
    if (!feasible) ++summary_.infeasible_designs;
    summary_.infeasible_cases += cases;
    if (progress_ != nullptr) progress_->AddReused(feasible, cases);
  }
}

void SweepWriter::Store(std::size_t i, const PlantRecord& record,
                        const PlantSummary& summary, double evaluate_s) {
  if (i >= order_.size() || !SameKey(record.key, order_[i])) {
    throw std::logic_error("sweep: the evaluator returned plant " + KeyText(record.key) +
                           (i < order_.size() ? " for " + KeyText(order_[i])
                                              : " for no plant of the order"));
  }
  store_->PutPlant(hash_, record, summary);
  ++summary_.evaluated;
  evaluate_total_s_ += evaluate_s;
  summary_.solves += static_cast<int>(record.solves.size());
  if (!record.design_feasible) ++summary_.infeasible_designs;
  summary_.infeasible_cases += summary.infeasible_cases;
  if (progress_ != nullptr) {
    progress_->AddEvaluated(record.design_feasible, summary.infeasible_cases);
  }
}

SweepSummary SweepWriter::Finish() {
  summary_.elapsed_s = SteadySeconds() - t_start_;
  summary_.mean_plant_s =
      summary_.evaluated > 0 ? evaluate_total_s_ / summary_.evaluated : 0;
  if (progress_ != nullptr) progress_->Finish();
  return summary_;
}

SweepSummary RunSweep(const std::vector<PlantKey>& order, ResultsStore* store,
                      const std::string& settings_hash,
                      const Evaluate& evaluate, const SweepOptions& options,
                      Progress* progress) {
  if (options.workers < 1) {
    throw InputError("sweep: workers " + std::to_string(options.workers) +
                     " must be at least 1");
  }
  SweepWriter writer(order, store, settings_hash, progress);
  const std::vector<size_t>& pending = writer.pending();

  // results[i]: the evaluation of order[i] in this run, once it returned.
  std::vector<std::unique_ptr<EvaluatedPlant>> results(order.size());
  std::vector<double> eval_s(order.size(), 0);
  WarmStarts warm(order, pending, &results);

  auto store_plant = [&](size_t i) {
    writer.Store(i, results[i]->record, results[i]->summary, eval_s[i]);
  };
  auto finish = [&]() { return writer.Finish(); };

  if (options.workers == 1 || pending.size() <= 1) {
    for (size_t i : pending) {
      const EvaluatedPlant* neighbour = warm.Start(i);
      const double t0 = SteadySeconds();
      EvaluatedPlant e = evaluate(order[i], neighbour);
      eval_s[i] = SteadySeconds() - t0;
      results[i] = std::make_unique<EvaluatedPlant>(std::move(e));
      warm.Returned(i);
      store_plant(i);
    }
    return finish();
  }

  // Workers take plants in order; the calling thread stores what arrives.
  // The lock guards next, stop, running, arrived, worker_error, warm and the
  // publication of results[i] and eval_s[i]; a published result is not
  // changed again except for WarmStarts dropping its payload, which no
  // other thread then reads.
  std::mutex mu;
  std::condition_variable cv;
  size_t next = 0;
  bool stop = false;
  int running = 0;
  std::deque<size_t> arrived;
  std::exception_ptr worker_error;

  auto work = [&]() {
    std::unique_lock<std::mutex> lock(mu);
    while (!stop && next < pending.size()) {
      const size_t i = pending[next++];
      const EvaluatedPlant* neighbour = warm.Start(i);
      lock.unlock();
      std::unique_ptr<EvaluatedPlant> e;
      double dt = 0;
      std::exception_ptr error;
      try {
        const double t0 = SteadySeconds();
        e = std::make_unique<EvaluatedPlant>(evaluate(order[i], neighbour));
        dt = SteadySeconds() - t0;
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      if (error) {
        if (!worker_error) worker_error = error;
        stop = true;
        break;
      }
      results[i] = std::move(e);
      eval_s[i] = dt;
      warm.Returned(i);
      arrived.push_back(i);
      cv.notify_all();
    }
    --running;
    cv.notify_all();
  };

  const int n_workers =
      static_cast<int>(std::min<size_t>(options.workers, pending.size()));
  std::vector<std::thread> threads;
  running = n_workers;
  for (int w = 0; w < n_workers; ++w) threads.emplace_back(work);

  std::exception_ptr writer_error;
  {
    std::unique_lock<std::mutex> lock(mu);
    while (true) {
      cv.wait(lock, [&] { return !arrived.empty() || running == 0; });
      if (arrived.empty()) break;
      const size_t i = arrived.front();
      arrived.pop_front();
      lock.unlock();
      try {
        store_plant(i);
      } catch (...) {
        writer_error = std::current_exception();
      }
      lock.lock();
      if (writer_error) {
        stop = true;
        break;
      }
    }
  }
  for (std::thread& t : threads) t.join();
  if (writer_error) std::rethrow_exception(writer_error);
  if (worker_error) std::rethrow_exception(worker_error);
  return finish();
}

}  // namespace fowtccd
