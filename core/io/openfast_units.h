// Native units of the OpenFAST output channels fowtccd reads, and their
// conversion to SI. OpenFAST writes forces in kN, moments in kN m, angles in
// deg, speeds in rpm and power in kW; fowtccd works in N, N m, rad, rad/s, W.
#ifndef FOWTCCD_CORE_IO_OPENFAST_UNITS_H_
#define FOWTCCD_CORE_IO_OPENFAST_UNITS_H_

#include <string>
#include <utility>
#include <vector>

namespace fowtccd {

// Factor from an OpenFAST unit string ("kN", "kN-m", "deg", "rpm", "kW",
// "deg/s", "N", "N-m", "m", "m/s", "m/s^2", "-", ...) to SI; false when the
// unit is unknown.
bool OpenFastUnitToSi(const std::string& unit, double* factor);

// The OpenFAST channels fowtccd maps to its own output names, with the
// native unit of each: {openfast name, fowtccd name, unit}.
struct OpenFastChannel {
  const char* openfast;
  const char* fowtccd;
  const char* unit;
};
const std::vector<OpenFastChannel>& PaperOutputChannels();

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_IO_OPENFAST_UNITS_H_
