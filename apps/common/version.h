// The version of this build of fowtccd (cmake/FowtccdVersion.cmake): `git
// describe --always --dirty` of the source tree when it was built, or the
// project version for a source tree that is not a git checkout.
#ifndef FOWTCCD_APPS_COMMON_VERSION_H_
#define FOWTCCD_APPS_COMMON_VERSION_H_

namespace fowtccd {

const char* Version();

}  // namespace fowtccd

#endif  // FOWTCCD_APPS_COMMON_VERSION_H_
