#include "core/util/clock.h"

#include <chrono>

namespace fowtccd {

double SteadySeconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace fowtccd
