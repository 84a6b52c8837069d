#include "core/outer/warm_starts.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "core/outer/sweep.h"

namespace fowtccd {

namespace {

// The spans S_s, S_d of the header comment.
void Spans(const std::vector<PlantKey>& order, double* s_cs, double* s_cd) {
  double cs_lo = std::numeric_limits<double>::infinity(), cs_hi = -cs_lo;
  double cd_lo = cs_lo, cd_hi = -cs_lo;
  for (const PlantKey& k : order) {
    cs_lo = std::min(cs_lo, k.cs_m);
    cs_hi = std::max(cs_hi, k.cs_m);
    cd_lo = std::min(cd_lo, k.cd_m);
    cd_hi = std::max(cd_hi, k.cd_m);
  }
  *s_cs = order.empty() ? 0 : cs_hi - cs_lo;
  *s_cd = order.empty() ? 0 : cd_hi - cd_lo;
}

bool SameLimits(const PlantKey& p, const PlantKey& q) {
  return p.theta_max_deg == q.theta_max_deg && p.omega_max_radps == q.omega_max_radps;
}

}  // namespace

double PlantDistanceSquared(const PlantKey& p, const PlantKey& q, double span_cs_m,
                            double span_cd_m) {
  const double a = span_cs_m > 0 ? (q.cs_m - p.cs_m) / span_cs_m : 0;
  const double b = span_cd_m > 0 ? (q.cd_m - p.cd_m) / span_cd_m : 0;
  return a * a + b * b;
}

std::optional<std::size_t> NearestDone(const std::vector<PlantKey>& order,
                                       const std::vector<bool>& candidate,
                                       std::size_t plant) {
  if (candidate.size() != order.size() || plant >= order.size()) {
    throw std::invalid_argument("NearestDone: sizes do not match");
  }
  double s_cs = 0, s_cd = 0;
  Spans(order, &s_cs, &s_cd);
  std::optional<std::size_t> best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < order.size(); ++k) {
    if (k == plant || !candidate[k] || !SameLimits(order[plant], order[k])) continue;
    const double d2 = PlantDistanceSquared(order[plant], order[k], s_cs, s_cd);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = k;
    }
  }
  return best;
}

WarmStarts::WarmStarts(const std::vector<PlantKey>& order,
                       const std::vector<std::size_t>& pending,
                       std::vector<std::unique_ptr<EvaluatedPlant>>* results)
    : order_(order), results_(results), unstarted_(pending),
      waiting_(order.size(), false), best_(order.size(), kNone),
      best_d2_(order.size(), std::numeric_limits<double>::infinity()),
      uses_(order.size(), 0) {
  Spans(order, &s_cs_, &s_cd_);
  for (size_t p : pending) waiting_[p] = true;
}

WarmStarts::~WarmStarts() = default;

const EvaluatedPlant* WarmStarts::Start(std::size_t p) {
  waiting_[p] = false;
  return best_[p] == kNone ? nullptr : (*results_)[best_[p]].get();
}

void WarmStarts::Taken(std::size_t p) {
  if (!waiting_[p]) return;
  waiting_[p] = false;
  if (best_[p] != kNone) Drop(best_[p]);
  best_[p] = kNone;
}

void WarmStarts::Returned(std::size_t p) {
  for (size_t q : unstarted_) {
    if (!waiting_[q] || !SameLimits(order_[p], order_[q])) continue;
    const double d2 = PlantDistanceSquared(order_[q], order_[p], s_cs_, s_cd_);
    if (d2 < best_d2_[q] || (d2 == best_d2_[q] && p < best_[q])) {
      if (best_[q] != kNone) Drop(best_[q]);
      best_[q] = p;
      best_d2_[q] = d2;
      ++uses_[p];
    }
  }
  if (best_[p] != kNone) Drop(best_[p]);
  best_[p] = kNone;
  if (uses_[p] == 0) (*results_)[p]->warm_start.reset();
  // Started plants leave the scan list now and then.
  if (++returned_ % 64 == 0) Compact();
}

void WarmStarts::Drop(std::size_t f) {
  if (--uses_[f] == 0) (*results_)[f]->warm_start.reset();
}

void WarmStarts::Compact() {
  unstarted_.erase(std::remove_if(unstarted_.begin(), unstarted_.end(),
                                  [&](size_t q) { return !waiting_[q]; }),
                   unstarted_.end());
}

}  // namespace fowtccd
