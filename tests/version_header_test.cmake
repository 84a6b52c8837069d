# cmake/write_version.cmake outside a git checkout: a folder that is not in
# one, and folders inside the project's checkout that are not its top (as a
# tarball unpacked into some other repository) give the project version; the header is left untouched (same mtime) when its text is the
# same.
#
#   cmake -DSCRIPT=<write_version.cmake> -DSOURCE_DIR=<project root>
#         -DWORK_DIR=<scratch folder> -P version_header_test.cmake
cmake_minimum_required(VERSION 3.18)

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}/tarball")
set(header "${WORK_DIR}/version_generated.h")

function(write_for dir)
  execute_process(COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${dir} -DFALLBACK=9.8.7
                          -DOUTPUT=${header} -P "${SCRIPT}"
                  RESULT_VARIABLE failed)
  if(failed)
    message(FATAL_ERROR "write_version.cmake failed for ${dir}")
  endif()
  file(READ "${header}" text)
  if(NOT text MATCHES "#define FOWTCCD_VERSION_STRING \"9\\.8\\.7\"")
    message(FATAL_ERROR "for ${dir}, not the fallback version 9.8.7:\n${text}")
  endif()
endfunction()

# A folder outside any checkout (the system temp dir), and one inside the
# build tree (inside the project's checkout when it is one).
if(DEFINED ENV{TMPDIR})
  set(tmp "$ENV{TMPDIR}")
else()
  set(tmp /tmp)
endif()
string(RANDOM LENGTH 12 tag)
set(outside "${tmp}/fowtccd-version-test-${tag}")
file(MAKE_DIRECTORY "${outside}")
write_for("${outside}")
file(REMOVE_RECURSE "${outside}")
write_for("${WORK_DIR}/tarball")
write_for("${SOURCE_DIR}/data")
file(TIMESTAMP "${header}" before "%s")
execute_process(COMMAND "${CMAKE_COMMAND}" -E sleep 1.1)
write_for("${WORK_DIR}/tarball")
file(TIMESTAMP "${header}" after "%s")
if(NOT before STREQUAL after)
  message(FATAL_ERROR "the header was rewritten with the same text (${before} -> ${after})")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
