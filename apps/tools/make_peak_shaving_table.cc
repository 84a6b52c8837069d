// Writes fowtccd's peak-shaving table (core/config/peak_shaving_table.h):
// the trim schedule's minimum blade pitch and maximum generator speed versus
// wind, derived from the turbine's controller and from OpenFAST's operating
// points.
//
//   make_peak_shaving_table --discon=..._DISCON.IN --rosco-yaml=..._ROSCO.yaml
//       [--weis-mat=SS2py.mat] --out=data/iea15_peak_shaving.txt
//
// Sources and rules (no free constant):
//  * ROSCO's minimum pitch (DISCON PS_WindSpeeds, PS_BldPitchMin, PS_Mode 1:
//    80 % peak shaving). Without --weis-mat it is the table, with the
//    generator speed limited only by rated speed: the ROSCO tuning yaml's
//    rated_rotor_speed (direct drive; the study config's value, of which
//    DISCON VS_RefSpd is a 5-digit rounding).
//  * With --weis-mat, OpenFAST's operating schedule where it is below rated
//    and above ROSCO's minimum speed: the rows of the WEIS export
//    (Chan(k).xop generator speed, Chan(k).uop collective pitch) with
//      - generator torque below its maximum over the file (rated torque
//        reached: rated operation, left to the trim's above-rated region),
//      - generator speed >= the yaml's vs_minspd (below it the export's turbine
//      runs
//        without ROSCO's minimum speed, a regime the trim's min-speed
//        region covers),
//      - up to the first row whose generator speed falls below the previous
//        row's (the schedule is monotone in wind; SS2py.mat's points from
//        10.8 m/s up to rated torque are not: their speed drops by 5 %
//        and rises again).
//    On the union of both wind grids: minimum pitch = max(ROSCO's table,
//    OpenFAST's pitch) inside the kept rows' wind range, ROSCO's table
//    outside; maximum speed = OpenFAST's speed inside, rated outside.
//    Both are linearly interpolated between the rows (as the trim reads
//    them).
#include <gflags/gflags.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <vector>

#include "core/config/peak_shaving_table.h"
#include "core/io/matlab_lpv.h"
#include "core/util/error.h"
#include "core/util/text.h"

DEFINE_string(discon, "", "ROSCO DISCON.IN of the deck (PS_* entries)");
DEFINE_string(rosco_yaml, "",
              "ROSCO tuning yaml of the deck (rated_rotor_speed, vs_minspd)");
DEFINE_string(weis_mat, "",
              "optional WEIS LPV export (SS2py.mat): OpenFAST's schedule");
DEFINE_string(out, "", "where to write the table");

namespace {

using fowtccd::InputError;
using fowtccd::Num;

// The numbers before the '!' of the DISCON line whose description starts
// with `key` (e.g. "PS_WindSpeeds").
std::vector<double> DisconEntry(const std::string& path,
                                const std::string& key) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the DISCON file");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t bang = line.find('!');
    if (bang == std::string::npos) continue;
    std::istringstream desc(line.substr(bang + 1));
    std::string name;
    desc >> name;
    if (name != key) continue;
    std::istringstream values(line.substr(0, bang));
    std::vector<double> out;
    std::string token;
    while (values >> token) {
      double v;
      if (!fowtccd::ParseDouble(token, &v) || !std::isfinite(v)) {
        throw InputError(
            fowtccd::Located(path, number, key + ": expected numbers"));
      }
      out.push_back(v);
    }
    if (out.empty()) {
      throw InputError(fowtccd::Located(path, number, key + ": no value"));
    }
    return out;
  }
  throw InputError(path + ": no entry " + key);
}

// The number after `key:` on the line of a flat ROSCO tuning yaml that
// starts (after blanks) with it.
double YamlNumber(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the ROSCO tuning yaml");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream tokens(line);
    std::string name, value;
    tokens >> name >> value;
    if (name != key + ":") continue;
    double v;
    if (!fowtccd::ParseDouble(value, &v) || !std::isfinite(v) || !(v > 0)) {
      throw InputError(
          fowtccd::Located(path, number, key + ": expected a positive number"));
    }
    return v;
  }
  throw InputError(path + ": no key " + key);
}

double Interp(const std::vector<double>& x, const std::vector<double>& y,
              double at) {
  fowtccd::PeakShavingTable t;
  t.wind_mps = x;
  t.min_blade_pitch_rad = y;
  t.max_gen_speed_radps = y;
  return t.MinBladePitch(at);
}

int DoMain() {
  const std::vector<double> ps_wind =
      DisconEntry(FLAGS_discon, "PS_WindSpeeds");
  const std::vector<double> ps_pitch =
      DisconEntry(FLAGS_discon, "PS_BldPitchMin");
  if (ps_wind.size() != ps_pitch.size() || ps_wind.size() < 2) {
    throw InputError(FLAGS_discon +
                     ": PS_WindSpeeds and PS_BldPitchMin must have the same "
                     "length (>= 2)");
  }
  const double min_speed = YamlNumber(FLAGS_rosco_yaml, "vs_minspd");
  const double rated_speed = YamlNumber(FLAGS_rosco_yaml, "rated_rotor_speed");

  std::vector<double> of_wind, of_pitch, of_speed;
  if (!FLAGS_weis_mat.empty()) {
    const fowtccd::LinearModelSet set = fowtccd::ReadWeisMat(FLAGS_weis_mat);
    const int speed = set.StateIndex("gen_speed_radps");
    const int torque = set.InputIndex("gen_torque_Nm");
    const int pitch = set.InputIndex("blade_pitch_rad");
    if (speed < 0 || torque < 0 || pitch < 0) {
      throw InputError(FLAGS_weis_mat +
                       ": no generator speed, torque or pitch channel");
    }
    double max_torque = 0;
    for (const auto& p : set.points)
      max_torque = std::max(max_torque, p.uop(torque));
    for (const auto& p : set.points) {
      // Rated torque: the export's rated operation starts here.
      if (p.uop(torque) >= (1 - 1e-3) * max_torque) break;
      const double w = p.xop(speed);
      if (w < min_speed) continue;
      if (!of_speed.empty() && w < of_speed.back()) break;  // not monotone
      of_wind.push_back(p.wind_mps);
      of_pitch.push_back(p.uop(pitch));
      of_speed.push_back(w);
    }
    if (of_wind.size() < 2) {
      throw InputError(FLAGS_weis_mat + ": fewer than two below-rated points");
    }
  }

  std::vector<double> grid = ps_wind;
  grid.insert(grid.end(), of_wind.begin(), of_wind.end());
  std::sort(grid.begin(), grid.end());
  grid.erase(
      std::unique(grid.begin(), grid.end(),
                  [](double a, double b) { return std::abs(a - b) < 1e-9; }),
      grid.end());

  std::ostringstream text;
  text << "# IEA-15-240-RWT-UMaineSemi peak-shaving table for fowtccd's trim\n"
       << "# (core/config/peak_shaving_table.h), written by\n"
       << "# apps/tools/make_peak_shaving_table.cc "
          "(scripts/make-peak-shaving-table.sh).\n"
       << "# Sources: NREL/ROSCO Examples/Test_Cases/IEA-15-240-RWT/\n"
       << "#   IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi_DISCON.IN\n"
       << "#   (commit fc11f439, Apache-2.0): PS_WindSpeeds, PS_BldPitchMin;\n"
       << "#   IEA-15-240-RWT-UMaineSemi_ROSCO.yaml (same commit): vs_minspd "
       << Num(min_speed) << ", rated_rotor_speed " << Num(rated_speed) << "\n";
  if (!of_wind.empty()) {
    text << "#   WISDEM/WEIS "
            "weis/dtqpy/examples/Linear-Quadratic/fowt/SS2py.mat\n"
         << "#   (commit 2ef6259f, Apache-2.0): OpenFAST's below-rated "
            "operating\n"
         << "#   points (xop generator speed, uop pitch) at "
         << Num(of_wind.front()) << "-" << Num(of_wind.back()) << " m/s\n"
         << "# min pitch = max(ROSCO, OpenFAST) inside that range, ROSCO "
            "outside;\n"
         << "# max speed = OpenFAST inside, rated outside (rules in the "
            "tool).\n";
  } else {
    text << "# min pitch = ROSCO's table; max speed = rated (no limit).\n";
  }
  text << "# wind_mps  min_blade_pitch_rad  max_gen_speed_radps\n";
  text << std::fixed;
  for (double w : grid) {
    double beta = Interp(ps_wind, ps_pitch, w);
    double omega = rated_speed;
    if (!of_wind.empty() && w >= of_wind.front() - 1e-9 &&
        w <= of_wind.back() + 1e-9) {
      beta = std::max(beta, Interp(of_wind, of_pitch, w));
      omega = Interp(of_wind, of_speed, w);
    }
    text << std::setprecision(4) << w << "  " << std::setprecision(6) << beta
         << "  " << std::setprecision(10) << omega << "\n";
  }
  // Written beside the target, read back (what the trim will read must
  // parse), then renamed: no partial table.
  const std::string tmp = FLAGS_out + ".tmp";
  {
    std::ofstream out(tmp);
    out << text.str();
    if (!out.flush()) throw InputError(tmp + ": cannot write");
  }
  fowtccd::PeakShavingTable check;
  try {
    check = fowtccd::ReadPeakShavingTable(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), FLAGS_out.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(FLAGS_out + ": cannot write");
  }
  std::cout << check.wind_mps.size() << " rows, " << of_wind.size()
            << " from OpenFAST's operating points\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    if (FLAGS_discon.empty() || FLAGS_rosco_yaml.empty() || FLAGS_out.empty()) {
      throw InputError("--discon, --rosco-yaml and --out are required");
    }
    return DoMain();
  } catch (const std::exception& e) {
    std::cerr << "make_peak_shaving_table: " << e.what() << "\n";
    return 2;
  }
}
