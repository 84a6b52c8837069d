// The LPV model Sigma_w: linear models interpolated element-wise in wind.
//
// From a LinearModelSet at winds W = [w_1..w_n], every entry of A, B, C, D
// that is structurally nonzero (P2: nonzero at some training wind) and every
// operating-point entry xi_o, u_o, y_o is a PCHIP function of w; entries
// zero at all winds stay exactly zero. The operating-point derivative
// d xi_o / d w comes from the same PCHIP polynomials, for the term
//   d xi_D/dt = A(w) xi_D + B(w) u_D - (d xi_o/d w)(w) dw/dt.
// At a training wind the model is reproduced exactly.
//
// Batch evaluation (a whole optimal-control horizon at once) returns one
// column of "channels" per node; Unpack() turns a column into matrices.
#ifndef FOWTCCD_CORE_LPV_LPV_MODEL_H_
#define FOWTCCD_CORE_LPV_LPV_MODEL_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/linear/linear_model_set.h"
#include "core/lpv/pchip.h"

namespace fowtccd {

struct LpvOptions {
  // Outside the training winds (default: linear continuation).
  Extrapolation extrapolation = Extrapolation::kLinear;
  // An entry is a structural zero when |value| <= zero_tolerance * (largest
  // |entry| of its matrix over all winds) at every wind. 0: exact zeros.
  double zero_tolerance = 0.0;
};

// P2: how similar the sparsity patterns are across the training winds.
struct SparsityReport {
  int entries = 0;        // entries of A, B, C, D
  int nonzero_union = 0;  // nonzero at some wind (interpolated)
  int nonzero_all = 0;    // nonzero at every wind
  // Entries nonzero at some winds and zero at others (union - all).
  int mismatch() const { return nonzero_union - nonzero_all; }
};

// Channels of every node of a horizon: values is K x N, dxop is n x N.
struct LpvBatch {
  Eigen::VectorXd winds;
  Eigen::MatrixXd values;
  Eigen::MatrixXd dxop_dw;
};

class LpvModel {
 public:
  // Validates the set (P1) and builds the interpolant. Throws InputError.
  static LpvModel Build(LinearModelSet set, const LpvOptions& options = {});

  // The model at one wind; dxop_dw (n) if non-null.
  LinearPoint Evaluate(double wind_mps,
                       Eigen::VectorXd* dxop_dw = nullptr) const;

  // All channels at every wind of `winds` (one pass per node).
  void EvaluateBatch(const Eigen::VectorXd& winds, LpvBatch* out) const;
  // Node k of a batch as matrices (reuses `out`'s storage).
  void Unpack(const LpvBatch& batch, int node, LinearPoint* out) const;

  const LinearModelSet& training() const { return set_; }
  const SparsityReport& sparsity() const { return sparsity_; }
  const LpvOptions& options() const { return options_; }
  int num_channels() const { return pchip_.num_channels(); }
  double min_wind() const { return set_.points.front().wind_mps; }
  double max_wind() const { return set_.points.back().wind_mps; }

 private:
  struct Slot {
    int matrix;  // 0 A, 1 B, 2 C, 3 D, 4 xop, 5 uop, 6 yop
    int row;
    int col;
  };
  void Scatter(const Eigen::Ref<const Eigen::VectorXd>& channels, double wind,
               LinearPoint* out) const;

  LinearModelSet set_;
  LpvOptions options_;
  std::vector<Slot> slots_;
  int xop_first_ = 0;  // channel index of xop(0); xop channels are contiguous
  Pchip pchip_;
  SparsityReport sparsity_;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_LPV_LPV_MODEL_H_
