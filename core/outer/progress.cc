#include "core/outer/progress.h"

#include <cmath>
#include <cstdio>
#include <utility>

namespace fowtccd {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long s = std::llround(seconds);
  char buf[64];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%llds", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lldh%02lldm%02llds", s / 3600,
                  (s / 60) % 60, s % 60);
  }
  return buf;
}

Progress::Progress(std::ostream* out, double interval_s, Clock clock)
    : out_(out), interval_s_(interval_s), clock_(std::move(clock)) {}

void Progress::Start(int total) {
  total_ = total;
  evaluated_ = reused_ = infeasible_designs_ = infeasible_cases_ = 0;
  start_s_ = last_write_s_ = clock_();
}

void Progress::Add(bool design_feasible, int infeasible_cases) {
  if (!design_feasible) ++infeasible_designs_;
  infeasible_cases_ += infeasible_cases;
}

void Progress::AddReused(bool design_feasible, int infeasible_cases) {
  ++reused_;
  Add(design_feasible, infeasible_cases);
  MaybeWrite();
}

void Progress::AddEvaluated(bool design_feasible, int infeasible_cases) {
  ++evaluated_;
  Add(design_feasible, infeasible_cases);
  MaybeWrite();
}

void Progress::Finish() { Write(); }

void Progress::MaybeWrite() {
  if (clock_() - last_write_s_ >= interval_s_) Write();
}

void Progress::Write() {
  last_write_s_ = clock_();
  if (out_ != nullptr) *out_ << Line() << "\n" << std::flush;
}

std::string Progress::Line() const {
  const double t = clock_() - start_s_;
  const double rate = evaluated_ > 0 && t > 0 ? evaluated_ / t : 0;
  const int remaining = total_ - done();
  const std::string eta =
      remaining <= 0 ? "0s" : rate > 0 ? FormatDuration(remaining / rate) : "?";
  const double percent = total_ > 0 ? 100.0 * done() / total_ : 100.0;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "plants %d/%d (%.1f %%), %.3g plants/s, ETA %s, %d infeasible "
                "designs, %d infeasible cases, %d reused",
                done(), total_, percent, rate, eta.c_str(),
                infeasible_designs_, infeasible_cases_, reused_);
  return buf;
}

}  // namespace fowtccd
