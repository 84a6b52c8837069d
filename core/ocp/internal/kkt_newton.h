// Newton's method on the KKT conditions of the transcription, by banded-LU
// steps or as one Ceres solve (internal; used by the Ceres backend for
// polish and warm starts).
#ifndef FOWTCCD_CORE_OCP_INTERNAL_KKT_NEWTON_H_
#define FOWTCCD_CORE_OCP_INTERNAL_KKT_NEWTON_H_

#include "core/ocp/ceres_solver.h"
#include "core/ocp/internal/scaled_transcription.h"

namespace fowtccd::internal {

// From start's z and multipliers (augmented-Lagrangian layout: defect
// multipliers, hinge multipliers with the output bounds after the
// NodeCost::kSimpleHinges simple bounds). Status
// optimal when |F| <= options.newton_tolerance and the defects and
// violations are within tolerance, failed otherwise; the result carries
// multipliers in the same layout, for the next warm start.
// t is p's scaled transcription (built by the caller, who may already have it).
// cycled (optional): set when the active-set iteration was stopped because
// it cycled (options.newton_active_set).
OcpResult SolveKktFrom(const OcpProblem& p, const ScaledTranscription& t,
                       const CeresOcpOptions& opt, const OcpResult& start,
                       bool* cycled = nullptr);

}  // namespace fowtccd::internal

#endif  // FOWTCCD_CORE_OCP_INTERNAL_KKT_NEWTON_H_
