// The progress line of a sweep, for stderr:
//   plants 123/3600 (3.4 %), 2.1 plants/s, ETA 27m40s, 12 infeasible
//   designs, 240 infeasible cases, 17 reused
// (one line). done = reused + evaluated. Reused plants are instant, so the
// rate counts evaluated plants only:
//   rate = evaluated / (t - t_start),  ETA = (total - done) / rate,
// with t_start the Start call; before the first evaluated plant the rate
// is 0 and the ETA "?". A line is written when at least `interval_s` has
// passed since the last one (or since Start), and always by Finish. Time
// comes from an injected clock, so the output is deterministic in tests.
// Not thread-safe: one thread (the sweep's writer) calls it.
#ifndef FOWTCCD_CORE_OUTER_PROGRESS_H_
#define FOWTCCD_CORE_OUTER_PROGRESS_H_

#include <functional>
#include <ostream>
#include <string>

#include "core/util/clock.h"

namespace fowtccd {

// A duration rounded to whole seconds: "9s", "27m40s", "3h05m12s"
// (negative or non-finite: "?").
std::string FormatDuration(double seconds);

class Progress {
 public:
  using Clock = std::function<double()>;  // seconds, non-decreasing

  Progress(std::ostream* out, double interval_s, Clock clock = SteadySeconds);

  void Start(int total);
  void AddReused(bool design_feasible, int infeasible_cases);
  void AddEvaluated(bool design_feasible, int infeasible_cases);
  // Writes the final line.
  void Finish();

  // The line for the counts so far at the clock's current time (no "\n").
  std::string Line() const;

  int total() const { return total_; }
  int done() const { return reused_ + evaluated_; }
  int evaluated() const { return evaluated_; }
  int reused() const { return reused_; }

 private:
  void Add(bool design_feasible, int infeasible_cases);
  void MaybeWrite();
  void Write();

  std::ostream* out_;
  double interval_s_;
  Clock clock_;
  double start_s_ = 0;
  double last_write_s_ = 0;
  int total_ = 0;
  int evaluated_ = 0;
  int reused_ = 0;
  int infeasible_designs_ = 0;
  int infeasible_cases_ = 0;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OUTER_PROGRESS_H_
