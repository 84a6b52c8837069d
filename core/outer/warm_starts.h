// Which finished plant warm-starts which plant of a sweep, and how long a
// warm-start payload is kept.
//
// Distance. Over one sweep order, two plants of the same limits
// (theta_max, omega_max) are at the normalized distance
//   d^2 = ((c_s - c_s') / S_s)^2 + ((c_d - c_d') / S_d)^2,
// S = max - min of that coordinate over the whole order (a zero span drops
// its term); plants of other limits are never neighbours. A plant's
// neighbour is the nearest finished plant, ties to the one earliest in the
// order.
//
// Ownership. A process warm-starts only from plants it evaluated itself
// (its own payloads). The plants still to start are handed out in the
// order of a `pending` list (a queue shared by threads or by processes);
// a process learns that a plant started elsewhere (Taken) when it is handed
// a later one.
#ifndef FOWTCCD_CORE_OUTER_WARM_STARTS_H_
#define FOWTCCD_CORE_OUTER_WARM_STARTS_H_

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "core/outer/plant_record.h"

namespace fowtccd {

struct EvaluatedPlant;  // core/outer/sweep.h

// The header's d^2 between two plants with spans S_s = span_cs_m and
// S_d = span_cd_m in m (a span <= 0 drops its term): the one plant distance
// of every warm start (the sweep's and optimize's, NearestEvaluated).
double PlantDistanceSquared(const PlantKey& p, const PlantKey& q, double span_cs_m,
                            double span_cd_m);

// The index of the plant nearest to order[plant] among those with
// candidate[k] true and the same (theta_max, omega_max); nullopt when there
// is none. `candidate` has order.size() entries; order[plant] itself is
// never returned. (The reference formula: O(plants) per call.)
std::optional<std::size_t> NearestDone(const std::vector<PlantKey>& order,
                                       const std::vector<bool>& candidate,
                                       std::size_t plant);

// The incremental form of NearestDone over the plants this process
// finished, releasing payloads no plant can still use. For every plant not
// yet started, best[p] is its nearest finished plant, updated when a plant
// finishes (O(plants) per plant). uses[f] counts the unstarted plants whose
// best is f plus the running evaluation given f as neighbour; at 0 the
// payload of f (results[f]->warm_start) is dropped and its record stays, so
// memory holds about two grid rows of payloads in a serpentine order. Not
// thread-safe.
class WarmStarts {
 public:
  // `pending`: the plants to start, indices into `order`. (*results)[p] is
  // set by the caller before Returned(p) and must outlive this object.
  WarmStarts(const std::vector<PlantKey>& order, const std::vector<std::size_t>& pending,
             std::vector<std::unique_ptr<EvaluatedPlant>>* results);
  ~WarmStarts();

  // Plant p starts here: its neighbour (held until Returned(p)), or null.
  const EvaluatedPlant* Start(std::size_t p);
  // Plant p started elsewhere: it will never ask for a neighbour here.
  void Taken(std::size_t p);
  // The evaluation of p, started here, returned and (*results)[p] holds it.
  void Returned(std::size_t p);

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  void Drop(std::size_t f);
  void Compact();

  const std::vector<PlantKey>& order_;
  double s_cs_ = 0, s_cd_ = 0;
  std::vector<std::unique_ptr<EvaluatedPlant>>* results_;
  std::vector<std::size_t> unstarted_;
  std::vector<bool> waiting_;  // not started yet, here or elsewhere
  std::vector<std::size_t> best_;
  std::vector<double> best_d2_;
  std::vector<int> uses_;
  int returned_ = 0;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OUTER_WARM_STARTS_H_
