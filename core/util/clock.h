// The one clock of fowtccd's timings: seconds of a monotonic clock
// (std::chrono::steady_clock), for wall-clock durations t1 - t0 (solve
// times, plant times, progress lines). Not the time of day.
#ifndef FOWTCCD_CORE_UTIL_CLOCK_H_
#define FOWTCCD_CORE_UTIL_CLOCK_H_

namespace fowtccd {

// Seconds since an arbitrary fixed origin, non-decreasing.
double SteadySeconds();

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_UTIL_CLOCK_H_
