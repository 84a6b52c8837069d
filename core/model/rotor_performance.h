// Rotor performance surfaces Cp(lambda, beta) and Ct(lambda, beta).
//
// Tables are on a rectangular grid of tip-speed ratio lambda (rows) and blade
// pitch beta (columns, degrees in the file, radians in the interface), in the
// ROSCO `Cp_Ct_Cq` text format. Evaluation is a tensor-product cubic Hermite
// interpolant with finite-difference node slopes (Catmull-Rom on a uniform
// grid): C1, local (4 x 4 nodes), exact at the nodes, and written for any
// scalar T so that ceres::Jet gives exact derivatives.
//
// Outside the table the surface is continued *linearly* with the edge slope in
// each direction (C1 across the edge). This matters in practice: at the 5 rpm
// minimum rotor speed the IEA-15MW runs at lambda ~ 21 at 3 m/s, beyond the
// table's 14.5; clamping would freeze Cp and zero its derivatives. Callers
// check InTable() and report a warning for operating points outside it.
#ifndef FOWTCCD_CORE_MODEL_ROTOR_PERFORMANCE_H_
#define FOWTCCD_CORE_MODEL_ROTOR_PERFORMANCE_H_

#include <Eigen/Core>
#include <algorithm>
#include <string>
#include <vector>

#include "core/model/hermite.h"
#include "core/model/scalar.h"

namespace fowtccd {


class RotorPerformance {
 public:
  // Reads a ROSCO Cp_Ct_Cq file. Throws InputError naming file and line for
  // missing sections, wrong row/column counts, non-numbers, non-finite
  // values and grids that are not strictly increasing.
  static RotorPerformance ReadRosco(const std::string& path);

  // cp and ct: rows = tsr, columns = pitch_deg.
  RotorPerformance(std::vector<double> tsr, std::vector<double> pitch_deg,
                   Eigen::MatrixXd cp, Eigen::MatrixXd ct);

  // The table in ROSCO text format; `comment` lines are written as '#'
  // comments at the top. Cq is written as Cp / lambda.
  std::string ToRosco(const std::vector<std::string>& comment) const;

  template <class T>
  T Cp(const T& tsr, const T& pitch_rad) const {
    return Interpolate(cp_, tsr, pitch_rad);
  }
  template <class T>
  T Ct(const T& tsr, const T& pitch_rad) const {
    return Interpolate(ct_, tsr, pitch_rad);
  }

  // The blade pitch that maximizes Cp at a tip-speed ratio, beta*(lambda)
  // (ROSCO's "Cp-maximizing pitch saturation"), from a 1-D table computed at
  // construction over the TSR range (step 0.05) and interpolated like the
  // surfaces. Used at the minimum rotor speed, where lambda is high.
  template <class T>
  T CpMaxPitch(const T& tsr) const {
    return internal::HermiteInterp(cpmax_tsr_, tsr,
                                   [&](int k) { return T(cpmax_pitch_rad_[k]); });
  }

  // True when (tsr, pitch) lies inside the tabulated rectangle.
  bool InTable(double tsr, double pitch_rad) const;

  // Tip-speed ratio of maximum Cp at the given pitch (golden-section search
  // on the interpolant over the table's TSR range).
  double OptimalTsr(double pitch_rad) const;

  const std::vector<double>& tsr() const { return tsr_; }
  const std::vector<double>& pitch_deg() const { return pitch_deg_; }
  const Eigen::MatrixXd& cp_table() const { return cp_; }
  const Eigen::MatrixXd& ct_table() const { return ct_; }

 private:
  template <class T>
  T Interpolate(const Eigen::MatrixXd& table, const T& tsr,
                const T& pitch_rad) const {
    const T pitch_deg = pitch_rad * (180.0 / 3.14159265358979323846);
    return internal::HermiteInterp(tsr_, tsr, [&](int r) {
      return internal::HermiteInterp(pitch_deg_, pitch_deg,
                                     [&](int c) { return T(table(r, c)); });
    });
  }

  std::vector<double> tsr_;
  std::vector<double> pitch_deg_;
  Eigen::MatrixXd cp_;
  Eigen::MatrixXd ct_;
  std::vector<double> cpmax_tsr_;
  std::vector<double> cpmax_pitch_rad_;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_MODEL_ROTOR_PERFORMANCE_H_
