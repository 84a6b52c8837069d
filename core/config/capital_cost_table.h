// A capital-cost table over the plant designs: C(c_s, c_d) [$/kW] given at
// the nodes of a full tensor grid c_s,1 < ... < c_s,n and c_d,1 < ... < c_d,m,
// bilinear between them:
//   C(c_s, c_d) = (1-t)(1-u) C_ij + t(1-u) C_i+1,j + (1-t)u C_i,j+1
//                 + t u C_i+1,j+1,
//   t = (c_s - c_s,i) / (c_s,i+1 - c_s,i),  u = (c_d - c_d,j) / (c_d,j+1 - c_d,j)
// in the cell [c_s,i, c_s,i+1] x [c_d,j, c_d,j+1] holding the design; C is
// exact at every node, continuous, and monotone between nodes where the
// nodes are. Outside [c_s,1, c_s,n] x [c_d,1, c_d,m] it is refused, never
// extrapolated. data/ ships the paper's table (scripts/
// make-capital-cost-table.sh; cost.capital_model: paper_table).
//
// File: '#' starts a comment, blank lines are skipped, every other line is
//   column_spacing_m  column_diameter_m  capital_per_kW
// all finite, C > 0, rows sorted by c_s then c_d, every c_s with every c_d
// once (a full grid, at least 2 x 2).
#ifndef FOWTCCD_CORE_CONFIG_CAPITAL_COST_TABLE_H_
#define FOWTCCD_CORE_CONFIG_CAPITAL_COST_TABLE_H_

#include <string>
#include <vector>

namespace fowtccd {

struct CapitalCostTable {
  std::string path;  // resolved, for messages
  std::vector<double> column_spacing_m;   // n, strictly increasing
  std::vector<double> column_diameter_m;  // m, strictly increasing
  std::vector<double> capital_per_kW;     // n x m, index i m + j

  bool Contains(double column_spacing_m, double column_diameter_m) const;
  // C(c_s, c_d); throws InputError naming the design and the table's box
  // outside it (or for a non-finite design).
  double PerKw(double column_spacing_m, double column_diameter_m) const;
};

// Reads a table. Throws InputError naming the file and line (or the file
// alone when it cannot be read or is not a full grid).
CapitalCostTable ReadCapitalCostTable(const std::string& path);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_CONFIG_CAPITAL_COST_TABLE_H_
