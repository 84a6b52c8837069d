// The hinges of the augmented Lagrangian at a node, in one fixed order
// (internal; used by NodeCost, internal/ceres_costs.h, and by the KKT
// Newton's conversion of its multipliers, kkt_newton.cc).
//
// Node k has kNumSimpleHinges simple-bound hinges, then one per bounded
// output; hinge h is g_h(z_k) <= 0 with
//   g = lo_i - z_i   (a lower bound of node variable i, side -1)
//   g = z_i - hi_i   (an upper bound, side +1)
//   g = gy_j + G_j z_k (output bound j, internal/scaled_transcription.h).
// State and output hinges apply only where OcpProblem::StateBoundsAt(k);
// control hinges at every node. Multipliers and hinge values of all nodes
// are stored node after node: entry k * per_node + h.
#ifndef FOWTCCD_CORE_OCP_INTERNAL_HINGE_LAYOUT_H_
#define FOWTCCD_CORE_OCP_INTERNAL_HINGE_LAYOUT_H_

#include "core/ocp/ocp_problem.h"

namespace fowtccd::internal {

struct SimpleHinge {
  enum Variable { kGenSpeed, kPlatformPitch, kGenTorque, kBladePitch };
  Variable variable;
  int side;  // -1: lower bound, +1: upper bound
  bool is_state() const { return variable == kGenSpeed || variable == kPlatformPitch; }
  // The index of the bounded variable in the node vector z_k = [x~, v~].
  int Index(const OcpProblem& p) const {
    switch (variable) {
      case kGenSpeed:
        return p.omega_index();
      case kPlatformPitch:
        return p.theta_index();
      case kGenTorque:
        return p.num_states();
      case kBladePitch:
        break;
    }
    return p.num_states() + 1;
  }
};

// omega >= 0, omega <= max, theta <= max, tau >= 0, tau <= max, beta >= 0,
// beta <= max.
inline constexpr int kNumSimpleHinges = 7;
inline constexpr SimpleHinge kSimpleHinges[kNumSimpleHinges] = {
    {SimpleHinge::kGenSpeed, -1},   {SimpleHinge::kGenSpeed, +1},
    {SimpleHinge::kPlatformPitch, +1}, {SimpleHinge::kGenTorque, -1},
    {SimpleHinge::kGenTorque, +1},  {SimpleHinge::kBladePitch, -1},
    {SimpleHinge::kBladePitch, +1}};

struct HingeLayout {
  explicit HingeLayout(const OcpProblem& p)
      : outputs(p.num_outputs_bounded()), per_node(kNumSimpleHinges + outputs) {}
  // Hinge h of output bound j.
  static int Output(int j) { return kNumSimpleHinges + j; }
  // Entry of hinge h at node k in the all-nodes arrays.
  int At(int k, int h) const { return k * per_node + h; }
  int outputs, per_node;
};

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_HINGE_LAYOUT_H_
