// The peak-shaving table of the trim's operating schedule
// (core/model/trim.h): limits on the stationary blade pitch and generator
// speed as functions of the wind,
//   beta >= beta_ps(w),   omega_g <= omega_ps(w),
// each piecewise linear in w between the rows (w_i strictly increasing) and
// held at the end rows' values outside [w_1, w_n]. data/ ships the default,
// derived by scripts/make-peak-shaving-table.sh; docs/model.md gives its
// sources.
//
// File: '#' starts a comment, blank lines are skipped, every other line is
//   wind_mps  min_blade_pitch_rad  max_gen_speed_radps
// Wind > 0, pitch in [-0.2, 1.6] rad, speed > 0, all finite.
#ifndef FOWTCCD_CORE_CONFIG_PEAK_SHAVING_TABLE_H_
#define FOWTCCD_CORE_CONFIG_PEAK_SHAVING_TABLE_H_

#include <string>
#include <vector>

namespace fowtccd {

struct PeakShavingTable {
  std::string path;  // resolved, for messages
  std::vector<double> wind_mps;
  std::vector<double> min_blade_pitch_rad;
  std::vector<double> max_gen_speed_radps;

  // beta_ps(w) and omega_ps(w), rad and rad/s. An empty table is no limit:
  // -inf and +inf.
  double MinBladePitch(double wind_mps) const;
  double MaxGenSpeed(double wind_mps) const;
};

// Reads a table. Throws InputError naming the file and line (or the file
// alone when it cannot be read or has fewer than two rows).
PeakShavingTable ReadPeakShavingTable(const std::string& path);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_CONFIG_PEAK_SHAVING_TABLE_H_
