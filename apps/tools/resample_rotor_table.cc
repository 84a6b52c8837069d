// Writes fowtccd's shipped rotor performance table: the ROSCO Cp/Ct table of
// the IEA-15-240-RWT resampled on fowtccd's own grid with fowtccd's own
// interpolant, so the repository holds a derived product, not a copy.
//
//   resample_rotor_table --in=../shared/data/iea15/Cp_Ct_Cq.IEA15MW.txt
//       --out=data/iea15_rotor_performance.txt
//
// Grid: TSR 2 .. 14.5 in steps of 0.625 (21 rows), pitch -5 .. 30 deg in steps
// of 1.25 deg (29 columns). It prints the largest |dCp| and |dCt| between the
// resampled surface and the original table at the original nodes over
// TSR 4-12 and pitch 0-25 deg; tests/rotor_performance_test.cc checks the
// same numbers against the stated tolerances (0.01, 0.02).
#include <gflags/gflags.h>

#include <cmath>
#include <fstream>
#include <iostream>

#include "core/model/rotor_performance.h"
#include "core/util/error.h"

DEFINE_string(in, "", "ROSCO Cp_Ct_Cq table to resample");
DEFINE_string(out, "", "where to write the resampled table");

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

int DoMain() {
  using fowtccd::RotorPerformance;
  const RotorPerformance src = RotorPerformance::ReadRosco(FLAGS_in);
  std::vector<double> tsr, pitch;
  for (int i = 0; i <= 20; ++i) tsr.push_back(2.0 + 0.625 * i);
  for (int j = 0; j <= 28; ++j) pitch.push_back(-5.0 + 1.25 * j);
  Eigen::MatrixXd cp(tsr.size(), pitch.size()), ct(tsr.size(), pitch.size());
  for (size_t i = 0; i < tsr.size(); ++i) {
    for (size_t j = 0; j < pitch.size(); ++j) {
      cp(i, j) = src.Cp(tsr[i], pitch[j] * kDeg);
      ct(i, j) = src.Ct(tsr[i], pitch[j] * kDeg);
    }
  }
  const RotorPerformance dst(tsr, pitch, cp, ct);
  double dcp = 0, dct = 0;
  for (size_t i = 0; i < src.tsr().size(); ++i) {
    for (size_t j = 0; j < src.pitch_deg().size(); ++j) {
      const double t = src.tsr()[i], p = src.pitch_deg()[j];
      if (t < 4 || t > 12 || p < 0 || p > 25) continue;
      dcp = std::max(dcp, std::abs(dst.Cp(t, p * kDeg) - src.cp_table()(i, j)));
      dct = std::max(dct, std::abs(dst.Ct(t, p * kDeg) - src.ct_table()(i, j)));
    }
  }
  const std::string text = dst.ToRosco({
      "IEA-15-240-RWT rotor performance, resampled by fowtccd",
      "Source: NREL/ROSCO Examples/Test_Cases/IEA-15-240-RWT/IEA-15-240-RWT/",
      "  Cp_Ct_Cq.IEA15MW.txt (commit fc11f439, Apache-2.0)",
      "Method: apps/tools/resample_rotor_table.cc (cubic Hermite interpolant)",
      "  onto TSR 2:0.625:14.5 x pitch -5:1.25:30 deg",
      "Accuracy vs the source nodes, TSR 4-12, pitch 0-25 deg: max |dCp| = " +
          fowtccd::Num(dcp) + ", max |dCt| = " + fowtccd::Num(dct)});
  std::ofstream out(FLAGS_out);
  out << text;
  if (!out) throw fowtccd::InputError(FLAGS_out + ": cannot write");
  std::cout << "max |dCp| " << dcp << "  max |dCt| " << dct << "\n";
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    if (FLAGS_in.empty() || FLAGS_out.empty()) {
      throw fowtccd::InputError("--in and --out are required");
    }
    return DoMain();
  } catch (const std::exception& e) {
    std::cerr << "resample_rotor_table: " << e.what() << "\n";
    return 1;
  }
}
