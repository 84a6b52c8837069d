#include "core/outer/sweep.h"

#include <algorithm>
#include <chrono>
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

double Seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// The normalized distance of the header comment over one order.
class Metric {
 public:
  explicit Metric(const std::vector<PlantKey>& order) : order_(order) {
    double cs_lo = std::numeric_limits<double>::infinity(), cs_hi = -cs_lo;
    double cd_lo = cs_lo, cd_hi = -cs_lo;
    for (const PlantKey& k : order) {
      cs_lo = std::min(cs_lo, k.cs_m);
      cs_hi = std::max(cs_hi, k.cs_m);
      cd_lo = std::min(cd_lo, k.cd_m);
      cd_hi = std::max(cd_hi, k.cd_m);
    }
    s_cs_ = order.empty() ? 0 : cs_hi - cs_lo;
    s_cd_ = order.empty() ? 0 : cd_hi - cd_lo;
  }
  bool SameLimits(size_t i, size_t k) const {
    return order_[i].theta_max_deg == order_[k].theta_max_deg &&
           order_[i].omega_max_radps == order_[k].omega_max_radps;
  }
  double Dist2(size_t i, size_t k) const {
    const PlantKey& p = order_[i];
    const PlantKey& q = order_[k];
    const double a = s_cs_ > 0 ? (q.cs_m - p.cs_m) / s_cs_ : 0;
    const double b = s_cd_ > 0 ? (q.cd_m - p.cd_m) / s_cd_ : 0;
    return a * a + b * b;
  }

 private:
  const std::vector<PlantKey>& order_;
  double s_cs_ = 0, s_cd_ = 0;
};

// The warm-start bookkeeping of RunSweep, equal to NearestDone over the
// plants finished so far but incremental, and releasing payloads no plant
// can still use. For every plant not yet started, best[p] is its nearest
// finished plant (ties to the earliest), updated when a plant finishes
// (O(plants) per plant). uses[f] counts the unstarted plants whose best is
// f plus the running evaluations given f as neighbour; at 0 the payload of
// f is dropped (its record stays), so memory holds about the payloads of
// two grid rows, not of the whole sweep. Not thread-safe (under RunSweep's
// lock).
class WarmStarts {
 public:
  WarmStarts(const std::vector<PlantKey>& order,
             const std::vector<size_t>& pending,
             std::vector<std::unique_ptr<EvaluatedPlant>>* results)
      : metric_(order), results_(results), unstarted_(pending),
        waiting_(order.size(), false), best_(order.size(), kNone),
        best_d2_(order.size(), std::numeric_limits<double>::infinity()),
        uses_(order.size(), 0) {
    for (size_t p : pending) waiting_[p] = true;
  }

  // Plant p starts: its neighbour (held until Returned), or null.
  const EvaluatedPlant* Start(size_t p) {
    waiting_[p] = false;
    return best_[p] == kNone ? nullptr : (*results_)[best_[p]].get();
  }

  // The evaluation of p returned and (*results)[p] holds it.
  void Returned(size_t p) {
    for (size_t q : unstarted_) {
      if (!waiting_[q] || !metric_.SameLimits(p, q)) continue;
      const double d2 = metric_.Dist2(q, p);
      if (d2 < best_d2_[q] || (d2 == best_d2_[q] && p < best_[q])) {
        if (best_[q] != kNone) Drop(best_[q]);
        best_[q] = p;
        best_d2_[q] = d2;
        ++uses_[p];
      }
    }
    if (best_[p] != kNone) Drop(best_[p]);
    if (uses_[p] == 0) (*results_)[p]->warm_start.reset();
    // Started plants leave the scan list now and then.
    if (++returned_ % 64 == 0) Compact();
  }

 private:
  static constexpr size_t kNone = static_cast<size_t>(-1);

  void Drop(size_t f) {
    if (--uses_[f] == 0) (*results_)[f]->warm_start.reset();
  }
  void Compact() {
    unstarted_.erase(std::remove_if(unstarted_.begin(), unstarted_.end(),
                                    [&](size_t q) { return !waiting_[q]; }),
                     unstarted_.end());
  }

  Metric metric_;
  std::vector<std::unique_ptr<EvaluatedPlant>>* results_;
  std::vector<size_t> unstarted_;
  std::vector<bool> waiting_;  // not started yet
  std::vector<size_t> best_;
  std::vector<double> best_d2_;
  std::vector<int> uses_;
  int returned_ = 0;
};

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
  std::vector<PlantKey> order;
  order.reserve(cs.size() * cd.size() * theta_max_degs.size() *
                omega_max_radps.size());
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

std::optional<std::size_t> NearestDone(const std::vector<PlantKey>& order,
                                       const std::vector<bool>& candidate,
                                       std::size_t plant) {
  if (candidate.size() != order.size() || plant >= order.size()) {
    throw std::invalid_argument("NearestDone: sizes do not match");
  }
  const Metric metric(order);
  std::optional<std::size_t> best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < order.size(); ++k) {
    if (k == plant || !candidate[k] || !metric.SameLimits(plant, k)) continue;
    const double d2 = metric.Dist2(plant, k);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = k;
    }
  }
  return best;
}

SweepSummary RunSweep(const std::vector<PlantKey>& order, ResultsStore* store,
                      const std::string& settings_hash,
                      const Evaluate& evaluate, const SweepOptions& options,
                      Progress* progress) {
  const double t_start = Seconds();
  if (options.workers < 1) {
    throw InputError("sweep: workers " + std::to_string(options.workers) +
                     " must be at least 1");
  }
  {
    std::vector<PlantKey> sorted = order;
    std::sort(sorted.begin(), sorted.end(),
              [](const PlantKey& a, const PlantKey& b) { return Tie(a) < Tie(b); });
    for (size_t i = 1; i < sorted.size(); ++i) {
      if (SameKey(sorted[i - 1], sorted[i])) {
        throw InputError("sweep: plant " + KeyText(sorted[i]) +
                         " listed twice");
      }
    }
  }

  SweepSummary summary;
  summary.plants = static_cast<int>(order.size());
  if (progress != nullptr) progress->Start(summary.plants);

  // Reused plants, counted first (they are instant).
  std::vector<size_t> pending;
  for (size_t i = 0; i < order.size(); ++i) {
    if (!store->HasPlant(settings_hash, order[i])) {
      pending.push_back(i);
      continue;
    }
    const std::optional<PlantRecord> rec = store->FindPlant(settings_hash, order[i]);
    const std::optional<PlantSummary> sum =
        store->FindSummary(settings_hash, order[i]);
    const bool feasible = rec->design_feasible;
    const int cases = sum->infeasible_cases;
    ++summary.reused;
    if (!feasible) ++summary.infeasible_designs;
    summary.infeasible_cases += cases;
    if (progress != nullptr) progress->AddReused(feasible, cases);
  }

  // results[i]: the evaluation of order[i] in this run, once it returned.
  std::vector<std::unique_ptr<EvaluatedPlant>> results(order.size());
  std::vector<double> eval_s(order.size(), 0);
  WarmStarts warm(order, pending, &results);
  double eval_total_s = 0;

  auto store_plant = [&](size_t i) {
    const EvaluatedPlant& e = *results[i];
    if (!SameKey(e.record.key, order[i])) {
      throw std::logic_error("sweep: the evaluator returned plant " +
                             KeyText(e.record.key) + " for " +
                             KeyText(order[i]));
    }
    store->PutPlant(settings_hash, e.record, e.summary);
    ++summary.evaluated;
    eval_total_s += eval_s[i];
    if (!e.record.design_feasible) ++summary.infeasible_designs;
    summary.infeasible_cases += e.summary.infeasible_cases;
    if (progress != nullptr) {
      progress->AddEvaluated(e.record.design_feasible,
                             e.summary.infeasible_cases);
    }
  };

  auto finish = [&]() {
    summary.elapsed_s = Seconds() - t_start;
    summary.mean_plant_s =
        summary.evaluated > 0 ? eval_total_s / summary.evaluated : 0;
    if (progress != nullptr) progress->Finish();
    return summary;
  };

  if (options.workers == 1 || pending.size() <= 1) {
    for (size_t i : pending) {
      const EvaluatedPlant* neighbour = warm.Start(i);
      const double t0 = Seconds();
      EvaluatedPlant e = evaluate(order[i], neighbour);
      eval_s[i] = Seconds() - t0;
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
        const double t0 = Seconds();
        e = std::make_unique<EvaluatedPlant>(evaluate(order[i], neighbour));
        dt = Seconds() - t0;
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
