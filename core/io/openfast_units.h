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
// native unit of each: {openfast name, fowtccd name, unit, optional}.
// rotor_torque_Nm is the aerodynamic rotor torque `AD RtAeroMxh` (N-m), as
// in fowtccd's ROM; not `ED RotTorq`, the low-speed-shaft torque, which in
// a linearization follows the generator torque (d RotTorq / d tau = 0.975
// on SS2py.mat and the ROSCO `.lin` set: the shaft carries the generator's
// torque plus the rotor inertia's share of the aerodynamic one).
// An optional channel is read when the model has it and left out when not
// (the aerodynamic torque, which removing the torque feedback needs; a
// model read as it is does not, see core/linear/torque_feedback.h); the
// others are required.
struct OpenFastChannel {
  const char* openfast;
  const char* fowtccd;
  const char* unit;
  bool optional = false;
};
const std::vector<OpenFastChannel>& PaperOutputChannels();

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_IO_OPENFAST_UNITS_H_
