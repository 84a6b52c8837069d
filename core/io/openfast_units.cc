#include "core/io/openfast_units.h"

#include <cmath>

namespace fowtccd {

bool OpenFastUnitToSi(const std::string& unit, double* factor) {
  static const std::vector<std::pair<std::string, double>> kTable = {
      {"kN", 1e3},        {"kN-m", 1e3},        {"kW", 1e3},
      {"deg", M_PI / 180}, {"deg/s", M_PI / 180}, {"deg/s^2", M_PI / 180},
      {"rpm", M_PI / 30},  {"N", 1},             {"N-m", 1},
      {"W", 1},            {"m", 1},             {"m/s", 1},
      {"m/s^2", 1},        {"m^2", 1},           {"rad", 1},
      {"rad/s", 1},        {"rad/s^2", 1},       {"-", 1},
      {"Nm", 1},           {"kNm", 1e3}};
  for (const auto& [u, f] : kTable) {
    if (u == unit) {
      *factor = f;
      return true;
    }
  }
  return false;
}

const std::vector<OpenFastChannel>& PaperOutputChannels() {
  static const std::vector<OpenFastChannel> kChannels = {
      {"ED GenSpeed", "gen_speed_radps", "rpm"},
      {"ED PtfmPitch", "platform_pitch_rad", "deg"},
      {"AD RtAeroFxh", "rotor_thrust_N", "N"},
      {"ED TwrBsFxt", "twr_bs_fxt_N", "kN"},
      {"ED TwrBsMyt", "twr_bs_myt_Nm", "kN-m"},
      {"ED TwrBsMxt", "twr_bs_mxt_Nm", "kN-m"},
      {"AD RtAeroMxh", "rotor_torque_Nm", "N-m", /*optional=*/true},
      {"AD RtTSR", "tip_speed_ratio", "-"},
      {"AD RtVAvgxh", "rotor_wind_mps", "m/s"},
  };
  return kChannels;
}

}  // namespace fowtccd
