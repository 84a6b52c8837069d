// A set of linear models of one plant design at several wind speeds: the
// paper's Omega = {Sigma_o1, ..., Sigma_on} at W = [w_1, ..., w_n].
//
// Every source becomes one of these: fowtccd's own database (one design of
// it), a folder of OpenFAST .lin files, or a WEIS/DTQP MATLAB export. Each
// point holds, at its wind w_k,
//   dxi/dt = A (xi - xop) + B (u - uop),  y = yop + C (xi - xop) + D (u - uop)
// with inputs u = [wind, generator torque, blade pitch, ...] (wind first).
// Names identify states, inputs and outputs (P1: the structure must be the
// same at every point); units are SI.
#ifndef FOWTCCD_CORE_LINEAR_LINEAR_MODEL_SET_H_
#define FOWTCCD_CORE_LINEAR_LINEAR_MODEL_SET_H_

#include <Eigen/Core>
#include <string>
#include <vector>

namespace fowtccd {

struct LinearPoint {
  double wind_mps = 0;
  Eigen::MatrixXd A, B, C, D;
  Eigen::VectorXd xop, uop, yop;
};

struct LinearModelSet {
  std::string source;  // file or folder it came from, for messages
  std::vector<std::string> state_names;
  std::vector<std::string> input_names;
  std::vector<std::string> output_names;
  std::vector<LinearPoint> points;  // strictly increasing wind

  int num_states() const { return static_cast<int>(state_names.size()); }
  int num_inputs() const { return static_cast<int>(input_names.size()); }
  int num_outputs() const { return static_cast<int>(output_names.size()); }
  std::vector<double> winds() const;

  // Index of a state/input/output by exact name, or -1.
  int StateIndex(const std::string& name) const;
  int InputIndex(const std::string& name) const;
  int OutputIndex(const std::string& name) const;

  // P1: same dimensions at every point, matching the name lists, finite
  // numbers, at least two points, strictly increasing wind. Throws
  // InputError naming `source`, the wind and the offending matrix.
  void Validate() const;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_LINEAR_LINEAR_MODEL_SET_H_
