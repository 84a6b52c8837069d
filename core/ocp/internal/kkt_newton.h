// Newton's method on the KKT conditions of the transcription: the primal-
// dual active-set sweep with banded-LU steps (internal; used by the Ceres
// backend for polish and warm starts).
#ifndef FOWTCCD_CORE_OCP_INTERNAL_KKT_NEWTON_H_
#define FOWTCCD_CORE_OCP_INTERNAL_KKT_NEWTON_H_

#include "core/ocp/ceres_solver.h"
#include "core/ocp/internal/scaled_transcription.h"

namespace fowtccd::internal {

// From start's z and multipliers (augmented-Lagrangian layout: defect
// multipliers, hinge multipliers as internal/hinge_layout.h orders them).
// Status optimal when the sweep solved F = 0 (|F| <= 1e-10, or after a step
// |F|_inf <= options.optimality_tolerance), the KKT residual with every
// decision made afresh at the end point is within that tolerance, and the
// defects and violations are within theirs; failed otherwise. The result
// carries multipliers in the same layout, for the next warm start.
// t is p's scaled transcription (built by the caller, who may already have it).
// cycled (optional): set when the sweep stopped unsolved while only a few
// decisions still changed (it cycles among near-degenerate bounds).
OcpResult SolveKktFrom(const OcpProblem& p, const ScaledTranscription& t,
                       const CeresOcpOptions& opt, const OcpResult& start,
                       bool* cycled = nullptr);

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_KKT_NEWTON_H_
