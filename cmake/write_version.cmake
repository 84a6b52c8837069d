# Writes the version header of cmake/FowtccdVersion.cmake.
#
#   cmake -DSOURCE_DIR=<source root> -DFALLBACK=<project version>
#         -DOUTPUT=<header> -P write_version.cmake
#
# The version is `git describe --always --dirty` of SOURCE_DIR when
# SOURCE_DIR is the top of a git checkout (not merely a folder inside some
# other repository), else FALLBACK. OUTPUT is replaced only when its text
# changes.
cmake_minimum_required(VERSION 3.18)

foreach(var SOURCE_DIR FALLBACK OUTPUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "write_version.cmake: -D${var}=... is required")
  endif()
endforeach()

set(version "${FALLBACK}")
find_program(FOWTCCD_GIT git)
if(FOWTCCD_GIT)
  execute_process(COMMAND "${FOWTCCD_GIT}" -C "${SOURCE_DIR}" rev-parse --show-toplevel
                  OUTPUT_VARIABLE top RESULT_VARIABLE failed
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT failed)
    get_filename_component(top "${top}" REALPATH)
    get_filename_component(source "${SOURCE_DIR}" REALPATH)
    if(top STREQUAL source)
      execute_process(COMMAND "${FOWTCCD_GIT}" -C "${SOURCE_DIR}" describe --always --dirty
                      OUTPUT_VARIABLE described RESULT_VARIABLE failed
                      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      if(NOT failed AND described)
        set(version "${described}")
      endif()
    endif()
  endif()
endif()

file(WRITE "${OUTPUT}.tmp"
     "// Written by cmake/write_version.cmake at build time: do not edit.\n"
     "#define FOWTCCD_VERSION_STRING \"${version}\"\n")
execute_process(COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${OUTPUT}.tmp" "${OUTPUT}")
file(REMOVE "${OUTPUT}.tmp")
