# The version fowtccd reports (fowtccd --version, "fowtccd_version" in every
# summary.json): `git describe --always --dirty` of the source tree, taken
# at every build, not only when CMake configures (a commit without a re-run
# of cmake still changes it), or the project version when the source is not
# a git checkout (a tarball).
#
# fowtccd_version_header always runs cmake/write_version.cmake, which
# rewrites <build>/generated/apps/common/version_generated.h only when its
# text changes (copy_if_different): apps/common/version.cc, the one file
# that includes it, recompiles only then. Link fowtccd_version for
# fowtccd::Version() (apps/common/version.h).
set(FOWTCCD_VERSION_HEADER ${PROJECT_BINARY_DIR}/generated/apps/common/version_generated.h)
add_custom_target(fowtccd_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DFALLBACK=${PROJECT_VERSION} -DOUTPUT=${FOWTCCD_VERSION_HEADER}
          -P ${CMAKE_CURRENT_LIST_DIR}/write_version.cmake
  BYPRODUCTS ${FOWTCCD_VERSION_HEADER}
  VERBATIM)
add_library(fowtccd_version STATIC ${PROJECT_SOURCE_DIR}/apps/common/version.cc)
target_include_directories(fowtccd_version
  PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${PROJECT_BINARY_DIR}/generated)
add_dependencies(fowtccd_version fowtccd_version_header)
