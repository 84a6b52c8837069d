// The verdict of one optimal-control solve, and its text in files and the
// results store ("optimal", "infeasible", "failed"): code compares the
// enum, the text exists only where a status is written or read.
#ifndef FOWTCCD_CORE_OCP_OCP_STATUS_H_
#define FOWTCCD_CORE_OCP_OCP_STATUS_H_

#include <optional>
#include <string>

namespace fowtccd {

enum class OcpStatus {
  kOptimal,     // converged: defects and violation within tolerance
  kInfeasible,  // the constraints cannot be met (violation persists as the
                // penalty grows, or the backend proved local infeasibility)
  kFailed,      // the solver stopped without either (iteration limit, error)
};
// "optimal", "infeasible", "failed" ("?" for a value outside the enum).
const char* OcpStatusName(OcpStatus s);
// The status named `text` (OcpStatusName's), nullopt for any other text.
std::optional<OcpStatus> OcpStatusFromName(const std::string& text);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_OCP_OCP_STATUS_H_
