#include "core/config/peak_shaving_table.h"

#include "core/config/table_row.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/util/error.h"
#include "core/util/text.h"

namespace fowtccd {

namespace {

// Piecewise-linear interpolation of y over the strictly increasing x, held
// constant outside.
double Interpolate(const std::vector<double>& x, const std::vector<double>& y,
                   double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  size_t k = 1;
  while (x[k] < at) ++k;
  const double t = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + t * (y[k] - y[k - 1]);
}

}  // namespace

double PeakShavingTable::MinBladePitch(double wind) const {
  if (wind_mps.empty()) return -std::numeric_limits<double>::infinity();
  return Interpolate(wind_mps, min_blade_pitch_rad, wind);
}

double PeakShavingTable::MaxGenSpeed(double wind) const {
  if (wind_mps.empty()) return std::numeric_limits<double>::infinity();
  return Interpolate(wind_mps, max_gen_speed_radps, wind);
}

PeakShavingTable ReadPeakShavingTable(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the peak-shaving table");
  PeakShavingTable t;
  t.path = path;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    double v[3];
    if (!ReadTableRow(line, path, number, 3, "wind_mps min_blade_pitch_rad max_gen_speed_radps",
                      v)) {
      continue;
    }
    if (!(v[0] > 0)) {
      throw InputError(Located(path, number, "wind_mps must be > 0"));
    }
    if (!t.wind_mps.empty() && !(v[0] > t.wind_mps.back())) {
      throw InputError(Located(path, number,
                               "wind_mps must increase strictly (previous " +
                                   Num(t.wind_mps.back()) + ")"));
    }
    if (v[1] < -0.2 || v[1] > 1.6) {
      throw InputError(
          Located(path, number, "min_blade_pitch_rad must be in [-0.2, 1.6]"));
    }
    if (!(v[2] > 0)) {
      throw InputError(
          Located(path, number, "max_gen_speed_radps must be > 0"));
    }
    t.wind_mps.push_back(v[0]);
    t.min_blade_pitch_rad.push_back(v[1]);
    t.max_gen_speed_radps.push_back(v[2]);
  }
  if (t.wind_mps.size() < 2) {
    throw InputError(path + ": a peak-shaving table needs at least two rows");
  }
  return t;
}

}  // namespace fowtccd
