#include "core/linear/torque_feedback.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/util/error.h"

namespace fowtccd {

bool TorqueFeedbackOptions::IsValid(std::string* error) const {
  if (!(gearbox_ratio > 0) || !std::isfinite(gearbox_ratio)) {
    *error = "gearbox_ratio must be a positive number, got " + Num(gearbox_ratio);
    return false;
  }
  if (!(max_drivetrain_mismatch > 0) || !std::isfinite(max_drivetrain_mismatch)) {
    *error = "max_drivetrain_mismatch must be a positive number, got " +
             Num(max_drivetrain_mismatch);
    return false;
  }
  return true;
}

std::vector<double> TorqueFeedbackReport::gains_Nm_s_per_rad() const {
  std::vector<double> k;
  for (const auto& p : points) k.push_back(p.gain_Nm_s_per_rad);
  return k;
}

std::string TorqueFeedbackReport::BriefReport() const {
  if (points.empty()) return "torque feedback: no models";
  const TorqueFeedbackPoint* largest = &points[0];
  double mismatch = 0;
  for (const auto& p : points) {
    if (std::abs(p.gain_Nm_s_per_rad) > std::abs(largest->gain_Nm_s_per_rad)) largest = &p;
    mismatch = std::max(mismatch, p.drivetrain_mismatch);
  }
  std::ostringstream o;
  o << "torque feedback removed at " << points.size() << " winds: largest k "
    << Num(largest->gain_Nm_s_per_rad / 1e6) << " MN m s/rad at "
    << Num(largest->wind_mps) << " m/s; drivetrain mismatch <= " << Num(mismatch);
  return o.str();
}

namespace {

struct Indices {
  int speed, torque, aero;
};

Indices Find(const LinearModelSet& set, bool need_aero) {
  Indices ix{set.StateIndex(kSpeedStateName), set.InputIndex(kTorqueInputName),
             set.OutputIndex(kAeroTorqueOutputName)};
  if (ix.speed < 0 || ix.torque < 0) {
    throw InputError(set.source + ": torque feedback needs state '" + kSpeedStateName +
                     "' and input '" + kTorqueInputName + "'");
  }
  if (need_aero && ix.aero < 0) {
    throw InputError(set.source + ": no aerodynamic rotor torque output '" +
                     kAeroTorqueOutputName +
                     "' (OpenFAST 'AD RtAeroMxh', N-m), needed to estimate the "
                     "generator-torque feedback in A");
  }
  return ix;
}

}  // namespace

TorqueFeedbackReport EstimateTorqueFeedback(const LinearModelSet& set,
                                            const TorqueFeedbackOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("TorqueFeedbackOptions: " + why);
  const Indices ix = Find(set, true);
  const double n = options.gearbox_ratio;
  TorqueFeedbackReport report;
  for (const LinearPoint& p : set.points) {
    const std::string at = set.source + ": model at " + Num(p.wind_mps) + " m/s: ";
    const double b_s = p.B(ix.speed, ix.torque);
    if (!(b_s < 0)) {
      throw InputError(at + "B[" + kSpeedStateName + ", " + kTorqueInputName + "] = " +
                       Num(b_s) + "; the drivetrain needs it negative (-c N)");
    }
    const double c = -b_s / n;
    double num = 0, den = 0;
    for (int j = 0; j < p.B.cols(); ++j) {
      if (j == ix.torque) continue;
      num += p.B(ix.speed, j) * p.D(ix.aero, j);
      den += p.D(ix.aero, j) * p.D(ix.aero, j);
    }
    if (!(den > 0)) {
      throw InputError(at + "'" + kAeroTorqueOutputName +
                       "' does not depend on wind or blade pitch (D row zero): "
                       "not an aerodynamic torque");
    }
    const double c_b = num / den;
    TorqueFeedbackPoint q;
    q.wind_mps = p.wind_mps;
    q.drivetrain_mismatch = std::abs(c_b - c) / c;
    if (!(q.drivetrain_mismatch <= options.max_drivetrain_mismatch)) {
      throw InputError(
          at + "the speed row is not the drivetrain s' = c (Q - N tau) with N = " +
          Num(n) + " and Q = '" + kAeroTorqueOutputName + "': c = -B[s, tau] / N = " +
          Num(c) + " but B[s, wind/pitch] / D_Q = " + Num(c_b) +
          " (relative mismatch " + Num(q.drivetrain_mismatch) + " > " +
          Num(options.max_drivetrain_mismatch) +
          "; a wrong gearbox ratio or torque unit?)");
    }
    q.gain_Nm_s_per_rad = p.A(ix.speed, ix.speed) / b_s + p.C(ix.aero, ix.speed) / n;
    report.points.push_back(q);
  }
  return report;
}

void AddTorqueFeedback(const std::vector<double>& gains, LinearModelSet* set) {
  if (gains.size() != set->points.size()) {
    throw std::invalid_argument("AddTorqueFeedback: " + std::to_string(gains.size()) +
                                " gains for " + std::to_string(set->points.size()) +
                                " models");
  }
  const Indices ix = Find(*set, false);
  for (size_t i = 0; i < gains.size(); ++i) {
    LinearPoint& p = set->points[i];
    p.A.col(ix.speed) += gains[i] * p.B.col(ix.torque);
    p.C.col(ix.speed) += gains[i] * p.D.col(ix.torque);
  }
}

TorqueFeedbackReport RemoveTorqueFeedback(const TorqueFeedbackOptions& options,
                                          LinearModelSet* set) {
  TorqueFeedbackReport report = EstimateTorqueFeedback(*set, options);
  std::vector<double> minus = report.gains_Nm_s_per_rad();
  for (double& k : minus) k = -k;
  AddTorqueFeedback(minus, set);
  return report;
}

}  // namespace fowtccd
