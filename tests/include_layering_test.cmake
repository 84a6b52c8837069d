# Test of the build's include layering (cmake/check_includes.cmake with the
# layer table the build uses, cmake/FowtccdLayers.cmake).
#
#   cmake -DROOT=<source root> -DLAYERS_FILE=<build>/fowtccd_layers.cmake
#         -DCHECK=<check_includes.cmake> -DWORK_DIR=<scratch folder>
#         -P include_layering_test.cmake
#
# 1. The table allows no upward include: each core layer may include only
#    itself and layers earlier in util, config, model, linear, io, lpv, wind,
#    ocp, replay, economics, outer; surrogate only itself; no core layer apps/, and
#    none but outer (the optimizer's driver) surrogate/.
# 2. The real tree passes the check, layer by layer.
# 3. In a scratch tree, a file of layer L that includes a header of any
#    folder L may not include (every other layer, apps/, surrogate/, tests/,
#    a relative "../" path, an <angle> project path) fails, with the file,
#    line and included path in the message; the same file including a
#    header of its own folder passes.
cmake_minimum_required(VERSION 3.18)

foreach(var ROOT LAYERS_FILE CHECK WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "-D${var}=... is required")
  endif()
endforeach()
include("${LAYERS_FILE}")

set(failures "")
macro(fail msg)
  string(APPEND failures "${msg}\n")
endmacro()

# Runs the check of `layer` on `root`; sets rc and out.
function(run_check root layer)
  execute_process(
    COMMAND "${CMAKE_COMMAND}" "-DROOT=${root}"
            "-DLAYER=${FOWTCCD_LAYER_${layer}_DIR}"
            "-DALLOWED=${FOWTCCD_LAYER_${layer}_ALLOWED}" -P "${CHECK}"
    RESULT_VARIABLE r OUTPUT_VARIABLE o ERROR_VARIABLE e)
  set(rc "${r}" PARENT_SCOPE)
  set(out "${o}${e}" PARENT_SCOPE)
endfunction()

# 1. The table follows the data flow.
set(order util config model linear io lpv wind ocp replay economics outer)
foreach(layer IN LISTS order)
  if(NOT DEFINED FOWTCCD_LAYER_${layer}_DIR)
    fail("layer ${layer} is not in the table")
  endif()
endforeach()
set(below "")
foreach(layer IN LISTS order)
  list(APPEND below "core/${layer}")
  if(layer STREQUAL "outer")
    list(APPEND below "surrogate")
  endif()
  string(REPLACE "," ";" allowed "${FOWTCCD_LAYER_${layer}_ALLOWED}")
  foreach(a IN LISTS allowed)
    if(NOT a IN_LIST below)
      fail("core/${layer} may include ${a}, which is not below it")
    endif()
  endforeach()
endforeach()
if(NOT FOWTCCD_LAYER_surrogate_ALLOWED STREQUAL "surrogate")
  fail("surrogate may include ${FOWTCCD_LAYER_surrogate_ALLOWED}")
endif()

# 2. The real tree.
foreach(layer IN LISTS FOWTCCD_LAYERS)
  run_check("${ROOT}" ${layer})
  if(NOT rc EQUAL 0)
    fail("real tree, ${layer}: check failed: ${out}")
  endif()
endforeach()

# 3. Scratch trees with probe files.
set(dirs "")
foreach(layer IN LISTS FOWTCCD_LAYERS)
  list(APPEND dirs "${FOWTCCD_LAYER_${layer}_DIR}")
endforeach()
list(APPEND dirs apps/fowtccd tests)
foreach(layer IN LISTS FOWTCCD_LAYERS)
  set(dir "${FOWTCCD_LAYER_${layer}_DIR}")
  string(REPLACE "," ";" allowed "${FOWTCCD_LAYER_${layer}_ALLOWED}")
  set(forbidden "")
  foreach(d IN LISTS dirs)
    if(NOT d IN_LIST allowed)
      list(APPEND forbidden "\"${d}/x.h\"" "<${d}/x.h>")
    endif()
  endforeach()
  list(APPEND forbidden "\"${dir}/../x.h\"" "\"x.h\"")
  set(probe_root "${WORK_DIR}/${layer}")

  # Allowed: a header of the layer's own folder and a system header.
  file(REMOVE_RECURSE "${probe_root}")
  file(WRITE "${probe_root}/${dir}/probe.cc"
       "// probe\n#include <vector>\n#include \"${dir}/x.h\"\n")
  run_check("${probe_root}" ${layer})
  if(NOT rc EQUAL 0)
    fail("${dir}/probe.cc including its own folder: check failed: ${out}")
  endif()

  # Forbidden: one probe file per include, all checked in one run.
  set(i 0)
  foreach(inc IN LISTS forbidden)
    file(WRITE "${probe_root}/${dir}/probe_${i}.cc"
         "// probe\n#include <vector>\n#include ${inc}\n")
    math(EXPR i "${i} + 1")
  endforeach()
  run_check("${probe_root}" ${layer})
  if(rc EQUAL 0)
    fail("${dir}: check passed with forbidden includes ${forbidden}")
  endif()
  set(i 0)
  foreach(inc IN LISTS forbidden)
    string(REGEX REPLACE "^[\"<](.*)[\">]$" "\\1" path "${inc}")
    set(expected "${dir}/probe_${i}.cc:3: includes ${path},")
    string(FIND "${out}" "${expected}" at)
    if(at EQUAL -1)
      fail("${dir}: no '${expected}' in: ${out}")
    endif()
    math(EXPR i "${i} + 1")
  endforeach()
endforeach()

if(failures)
  message(FATAL_ERROR "${failures}")
endif()
