#include "apps/common/version.h"

#include "apps/common/version_generated.h"

namespace fowtccd {

const char* Version() { return FOWTCCD_VERSION_STRING; }

}  // namespace fowtccd
