// Reader for the MATLAB LPV exports of the WEIS / DTQP workflow
// (e.g. weis/dtqpy/examples/Linear-Quadratic/fowt/SS2py.mat), via libmatio.
//
// Layout: `Chan` is a 1 x K cell array (older files: a 1 x K struct array),
// each entry a struct with fields A (n x n), B (n x m), C (p x n), D (p x m),
// xop (n), uop (m), yop (p), WindSpeed (scalar); `OutName` is a p x 1 cell
// array of char output names ("ED GenSpeed", ...). Matrices are doubles,
// column-major. Output operating points and rows of C, D are in OpenFAST's
// native units and are converted to SI. The outputs read are
// PaperOutputChannels() (core/io/openfast_units.h): each required one must
// be in OutName, the optional aerodynamic torque `AD RtAeroMxh` is read
// when it is there. The matrices are the file's as they are (closed loop in
// the generator torque: core/linear/torque_feedback.h opens it).
//
// The file carries no state names. The WEIS layout (state order of
// SS2py.mat) is: platform pitch, tower FA1, their rates, generator speed,
// then reduced hydrodynamic states; fowtccd reorders the first five to the
// paper's order [pitch rate, pitch, tower velocity, tower deflection,
// generator speed] and keeps the hydrodynamic states after them.
#ifndef FOWTCCD_CORE_IO_MATLAB_LPV_H_
#define FOWTCCD_CORE_IO_MATLAB_LPV_H_

#include <string>
#include <vector>

#include "core/linear/linear_model_set.h"

namespace fowtccd {

struct MatLayout {
  // file state index of each of the paper's five states, in paper order
  std::vector<int> paper_state_index = {2, 0, 3, 1, 4};
  // inputs in the file: [wind, generator torque, collective pitch]
  int num_inputs = 3;
};

// Throws InputError naming the file and the variable/field/index at fault.
LinearModelSet ReadWeisMat(const std::string& path,
                           const MatLayout& layout = MatLayout());

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_IO_MATLAB_LPV_H_
