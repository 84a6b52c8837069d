# Checks that the files of one folder include only what its layer allows.
#
#   cmake -DROOT=<source root> -DLAYER=<folder, e.g. core/model>
#         -DALLOWED=<folder>,<folder>,... [-DSTAMP=<file>]
#         -P check_includes.cmake
#
# Every .h/.hpp/.cc/.cpp under ROOT/LAYER is read. An include of a project
# path -- any "..." include, and a <...> include that starts with core/,
# apps/, surrogate/ or tests/ -- must name a header under one of the
# ALLOWED folders, without "..". Each violation is one line
#   core/model/trim.cc:12: includes core/ocp/ocp_problem.h, but core/model
#   may include only core/{util,config,model}
# and the script exits non-zero; on success it touches STAMP (if given).
cmake_minimum_required(VERSION 3.18)

foreach(var ROOT LAYER ALLOWED)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_includes.cmake: -D${var}=... is required")
  endif()
endforeach()
string(REPLACE "," ";" allowed "${ALLOWED}")

# "core/{util,config,model}" when every allowed folder is under core/.
set(all_core TRUE)
set(short "")
foreach(a IN LISTS allowed)
  if(a MATCHES "^core/(.+)$")
    list(APPEND short "${CMAKE_MATCH_1}")
  else()
    set(all_core FALSE)
  endif()
endforeach()
list(LENGTH allowed n_allowed)
if(all_core AND n_allowed GREATER 1)
  list(JOIN short "," joined)
  set(allowed_text "core/{${joined}}")
else()
  list(JOIN allowed ", " allowed_text)
endif()

file(GLOB_RECURSE files RELATIVE "${ROOT}" LIST_DIRECTORIES false
     "${ROOT}/${LAYER}/*.h" "${ROOT}/${LAYER}/*.hpp"
     "${ROOT}/${LAYER}/*.cc" "${ROOT}/${LAYER}/*.cpp")
list(SORT files)

set(include_re "^[ \t]*#[ \t]*include[ \t]*([<\"])([^>\"]*)[>\"]")
set(violations "")
foreach(f IN LISTS files)
  file(STRINGS "${ROOT}/${f}" lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS lines)
    if(NOT line MATCHES "${include_re}")
      continue()
    endif()
    set(delim "${CMAKE_MATCH_1}")
    set(path "${CMAKE_MATCH_2}")
    if(delim STREQUAL "<" AND NOT path MATCHES "^(core|apps|surrogate|tests)/")
      continue()  # a third-party or system header
    endif()
    set(ok FALSE)
    if(NOT path MATCHES "(^|/)\\.\\.(/|$)")
      foreach(a IN LISTS allowed)
        string(LENGTH "${a}/" len)
        string(SUBSTRING "${path}" 0 ${len} head)
        if(head STREQUAL "${a}/")
          set(ok TRUE)
          break()
        endif()
      endforeach()
    endif()
    if(NOT ok)
      # Line number of the first occurrence of this include line.
      file(READ "${ROOT}/${f}" content)
      string(FIND "${content}" "${line}" pos)
      string(SUBSTRING "${content}" 0 ${pos} before)
      string(REGEX MATCHALL "\n" newlines "${before}")
      list(LENGTH newlines n)
      math(EXPR lineno "${n} + 1")
      string(APPEND violations
             "${f}:${lineno}: includes ${path}, but ${LAYER} may include only ${allowed_text}\n")
    endif()
  endforeach()
endforeach()

if(violations)
  string(STRIP "${violations}" violations)
  message(NOTICE "${violations}")
  message(FATAL_ERROR "${LAYER}: includes outside its layers "
                      "(declared in its CMakeLists.txt, see cmake/FowtccdLayers.cmake)")
endif()
if(DEFINED STAMP)
  file(TOUCH "${STAMP}")
endif()
