// Writes fowtccd's capital-cost table (core/config/capital_cost_table.h) from
// the cost table of the paper's LCOE study (WEIS examples/14_level2ccd,
// turbinecost_newDV, MATLAB v5):
//
//   make_capital_cost_table --mat=turbinecost_newDV.mat
//       --out=data/paper_capital_cost.txt
//
// Rules (no free constant):
//  * capital cost per node = TC_kW + BC_kW(i): the turbine's capital cost
//    (one value for every design) plus the node's balance of system (ORBIT,
//    with FloatingSE's platform cost), $/kW;
//  * the nodes are DV(i, :) = (c_s, c_d); they must form a full tensor grid
//    (every c_s with every c_d, each once); the rows are written sorted by
//    c_s, then c_d, with the axis values as stored (17 significant digits);
//  * OC_kW, fcr and wlf (the study's opex, fixed charge rate and wake loss)
//    are written in the header, for the study config to quote.
#include <gflags/gflags.h>
#include <matio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/io/matio_util.h"
#include "core/util/error.h"
#include "core/util/text.h"

DEFINE_string(mat, "", "the study's cost table (turbinecost_newDV.mat)");
DEFINE_string(out, "", "where to write the table");

namespace {

using fowtccd::InputError;
using fowtccd::Num;
namespace matio = fowtccd::matio;

// The doubles of one variable, column-major, with its dimensions.
struct Array {
  std::vector<double> v;
  size_t rows = 0, cols = 0;
};

Array ReadDoubles(mat_t* mat, const std::string& path, const char* name) {
  matio::Var var(Mat_VarRead(mat, name));
  if (!var) throw InputError(path + ": no variable '" + name + "'");
  if (var->class_type != MAT_C_DOUBLE || var->isComplex || var->rank != 2 ||
      var->data == nullptr) {
    throw InputError(path + ": '" + name + "': expected a real double matrix");
  }
  Array a;
  a.rows = var->dims[0];
  a.cols = var->dims[1];
  const double* d = static_cast<const double*>(var->data);
  a.v.assign(d, d + matio::NumElements(var.get()));
  for (double x : a.v) {
    if (!std::isfinite(x)) {
      throw InputError(path + ": '" + name + "' holds a non-finite value");
    }
  }
  return a;
}

// One number, stored as a double or (OC_kW is) a 64-bit integer.
double Scalar(mat_t* mat, const std::string& path, const char* name) {
  {
    matio::Var var(Mat_VarRead(mat, name));
    if (var && var->class_type == MAT_C_INT64 && var->data != nullptr &&
        matio::NumElements(var.get()) == 1) {
      return static_cast<double>(*static_cast<const int64_t*>(var->data));
    }
  }
  const Array a = ReadDoubles(mat, path, name);
  if (a.v.size() != 1) {
    throw InputError(path + ": '" + name + "': expected one value, got " +
                     std::to_string(a.v.size()));
  }
  return a.v[0];
}

std::string Full(double x) {
  char b[40];
  std::snprintf(b, sizeof(b), "%.17g", x);
  return b;
}

int Run() {
  if (FLAGS_mat.empty() || FLAGS_out.empty()) {
    throw InputError("--mat and --out are required");
  }
  matio::File mat(Mat_Open(FLAGS_mat.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw InputError(FLAGS_mat + ": cannot open as a MATLAB file");
  const Array dv = ReadDoubles(mat.get(), FLAGS_mat, "DV");
  const Array bc = ReadDoubles(mat.get(), FLAGS_mat, "BC_kW");
  const double tc = Scalar(mat.get(), FLAGS_mat, "TC_kW");
  const double oc = Scalar(mat.get(), FLAGS_mat, "OC_kW");
  const double fcr = Scalar(mat.get(), FLAGS_mat, "fcr");
  const double wlf = Scalar(mat.get(), FLAGS_mat, "wlf");
  const size_t n = dv.rows;
  if (dv.cols != 2 || bc.v.size() != n) {
    throw InputError(FLAGS_mat + ": expected DV n x 2 and BC_kW with n values, got DV " +
                     std::to_string(dv.rows) + " x " + std::to_string(dv.cols) +
                     " and " + std::to_string(bc.v.size()) + " BC_kW values");
  }
  std::map<std::pair<double, double>, double> nodes;
  std::vector<double> cs, cd;
  for (size_t i = 0; i < n; ++i) {
    const double s = dv.v[i], d = dv.v[n + i];
    if (!nodes.emplace(std::make_pair(s, d), tc + bc.v[i]).second) {
      throw InputError(FLAGS_mat + ": DV row " + std::to_string(i + 1) +
                       " repeats the design (" + Num(s) + ", " + Num(d) + ")");
    }
    cs.push_back(s);
    cd.push_back(d);
  }
  for (auto* axis : {&cs, &cd}) {
    std::sort(axis->begin(), axis->end());
    axis->erase(std::unique(axis->begin(), axis->end()), axis->end());
  }
  if (cs.size() * cd.size() != n || cs.size() < 2 || cd.size() < 2) {
    throw InputError(FLAGS_mat + ": DV is not a full grid: " +
                     std::to_string(cs.size()) + " c_s values x " +
                     std::to_string(cd.size()) + " c_d values for " +
                     std::to_string(n) + " designs");
  }
  const std::string tmp = FLAGS_out + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw InputError(tmp + ": cannot write");
    out << "# Capital cost of the paper's LCOE study per plant design, $/kW, for\n"
           "# fowtccd's cost.capital_model: paper_table (core/config/capital_cost_table.h),\n"
           "# written by apps/tools/make_capital_cost_table.cc\n"
           "# (scripts/make-capital-cost-table.sh).\n"
           "# Source: AthulKrishnaSundarrajan/WEIS examples/14_level2ccd/turbinecost_newDV\n"
           "#   (commit f393935f, Apache-2.0): DV (c_s, c_d), BC_kW balance of system\n"
           "#   (ORBIT with FloatingSE's platform cost), TC_kW turbine capital cost.\n"
           "# capital_per_kW = TC_kW + BC_kW, TC_kW = "
        << Num(tc) << "\n"
        << "# The same file's economics (quoted by the study config's cost section):\n"
        << "#   OC_kW (opex, $/kW/yr) = " << Num(oc) << ", fcr = " << Num(fcr)
        << ", wlf (wake loss) = " << Num(wlf) << "\n"
        << "# " << cs.size() << " x " << cd.size()
        << " nodes, sorted by c_s then c_d.\n"
           "# column_spacing_m  column_diameter_m  capital_per_kW\n";
    for (double s : cs) {
      for (double d : cd) {
        char b[32];
        std::snprintf(b, sizeof(b), "%.6f", nodes.at({s, d}));
        out << Full(s) << "  " << Full(d) << "  " << b << "\n";
      }
    }
    if (!out.flush()) throw InputError(tmp + ": write failed");
  }
  if (std::rename(tmp.c_str(), FLAGS_out.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(FLAGS_out + ": cannot move the table into place");
  }
  std::cout << FLAGS_out << ": " << cs.size() << " x " << cd.size()
            << " nodes, capital " << Num(nodes.at({cs.front(), cd.front()}))
            << " $/kW at (" << Num(cs.front()) << ", " << Num(cd.front())
            << "), " << Num(nodes.at({cs.back(), cd.back()})) << " at ("
            << Num(cs.back()) << ", " << Num(cd.back()) << ") m\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  gflags::SetUsageMessage("make_capital_cost_table --mat=FILE --out=FILE");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    return Run();
  } catch (const InputError& e) {
    std::cerr << "make_capital_cost_table: " << e.what() << "\n";
    return 1;
  }
}
