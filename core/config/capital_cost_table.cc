#include "core/config/capital_cost_table.h"

#include "core/config/table_row.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/util/error.h"
#include "core/util/text.h"

namespace fowtccd {

namespace {

// The cell [x_k, x_k+1] holding v (the last cell for v = x_n) and the
// fraction t of the way through it.
size_t Cell(const std::vector<double>& x, double v, double* t) {
  size_t k = std::upper_bound(x.begin(), x.end(), v) - x.begin();
  k = std::min(std::max<size_t>(k, 1), x.size() - 1) - 1;
  *t = (v - x[k]) / (x[k + 1] - x[k]);
  return k;
}

constexpr const char* kColumns = "column_spacing_m column_diameter_m capital_per_kW";

}  // namespace

bool CapitalCostTable::Contains(double cs, double cd) const {
  return cs >= column_spacing_m.front() && cs <= column_spacing_m.back() &&
         cd >= column_diameter_m.front() && cd <= column_diameter_m.back();
}

double CapitalCostTable::PerKw(double cs, double cd) const {
  if (!Contains(cs, cd)) {
    throw InputError(
        "plant design c_s=" + Num(cs) + " m, c_d=" + Num(cd) +
        " m is outside the capital cost table " + path + " ([" +
        Num(column_spacing_m.front()) + ", " + Num(column_spacing_m.back()) +
        "] x [" + Num(column_diameter_m.front()) + ", " +
        Num(column_diameter_m.back()) + "] m): refused, not extrapolated");
  }
  double t = 0, u = 0;
  const size_t i = Cell(column_spacing_m, cs, &t);
  const size_t j = Cell(column_diameter_m, cd, &u);
  const size_t m = column_diameter_m.size();
  const double* c = capital_per_kW.data();
  return (1 - t) * (1 - u) * c[i * m + j] + t * (1 - u) * c[(i + 1) * m + j] +
         (1 - t) * u * c[i * m + j + 1] + t * u * c[(i + 1) * m + j + 1];
}

CapitalCostTable ReadCapitalCostTable(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the capital cost table");
  CapitalCostTable t;
  t.path = path;
  std::vector<double> cs_rows, cd_rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    double v[3];
    if (!ReadTableRow(line, path, number, 3, kColumns, v)) continue;
    if (!(v[2] > 0)) throw InputError(Located(path, number, "capital_per_kW must be > 0"));
    // Sorted by c_s, then c_d: a row either continues the current c_s with a
    // larger c_d or starts a larger c_s.
    if (!cs_rows.empty()) {
      const bool same_cs = v[0] == cs_rows.back();
      if (!(v[0] > cs_rows.back() || (same_cs && v[1] > cd_rows.back()))) {
        throw InputError(Located(path, number,
                                 "rows must be sorted by column_spacing_m, then "
                                 "column_diameter_m, each design once"));
      }
    }
    if (t.column_spacing_m.empty() || v[0] != t.column_spacing_m.back()) {
      t.column_spacing_m.push_back(v[0]);
    }
    if (t.column_spacing_m.size() == 1) t.column_diameter_m.push_back(v[1]);
    cs_rows.push_back(v[0]);
    cd_rows.push_back(v[1]);
    t.capital_per_kW.push_back(v[2]);
  }
  const size_t n = t.column_spacing_m.size(), m = t.column_diameter_m.size();
  bool grid = n >= 2 && m >= 2 && cs_rows.size() == n * m;
  for (size_t k = 0; grid && k < cs_rows.size(); ++k) {
    grid = cs_rows[k] == t.column_spacing_m[k / m] && cd_rows[k] == t.column_diameter_m[k % m];
  }
  if (!grid) {
    throw InputError(path + ": not a full grid of at least 2 x 2 designs (" +
                     std::to_string(n) + " column spacings, " + std::to_string(m) +
                     " diameters at the first, " + std::to_string(cs_rows.size()) +
                     " rows): every column_spacing_m needs the same column_diameter_m values");
  }
  return t;
}

}  // namespace fowtccd
