# One static library per source folder ("layer"), with the layers it uses
# declared and its includes checked at build time.
#
#   fowtccd_add_layer(<name> DIR <folder> SOURCES <file ...>
#                     [PUBLIC <layer ...>] [PRIVATE <layer ...>])
#
# creates the library fowtccd_<name> from SOURCES and links it to
# fowtccd_<layer> for each layer named (PUBLIC when <name>'s headers include
# that layer's headers). A layer may name only layers defined before it, so
# the layers form a DAG in definition order and CMake cannot be told about
# a cycle.
#
# The files of <folder> may include, by project path, only headers of
# <folder> and of the folders of the layers named -- not those reached
# transitively. cmake/check_includes.cmake checks that as a build step that
# re-runs whenever a file of the folder changes; the library is not built
# until it passes. (Linking alone would not catch an include of a
# header-only part of a higher layer.)
#
# fowtccd_write_layer_table(<file>) writes every layer's folder and allowed
# folders as CMake variables, for the test of the check itself.

set(FOWTCCD_CHECK_INCLUDES "${CMAKE_CURRENT_LIST_DIR}/check_includes.cmake")

function(fowtccd_add_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 L "" "DIR" "SOURCES;PUBLIC;PRIVATE")
  if(NOT L_DIR OR NOT L_SOURCES OR L_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "fowtccd_add_layer(${name}): expected DIR <folder> "
                        "SOURCES <files> [PUBLIC <layers>] [PRIVATE <layers>]")
  endif()
  set(target fowtccd_${name})
  set(allowed "${L_DIR}")
  foreach(dep IN LISTS L_PUBLIC L_PRIVATE)
    get_property(dep_dir GLOBAL PROPERTY FOWTCCD_LAYER_DIR_${dep})
    if(NOT dep_dir)
      message(FATAL_ERROR "fowtccd_add_layer(${name}): '${dep}' is not a layer "
                          "defined before ${name}")
    endif()
    list(APPEND allowed "${dep_dir}")
  endforeach()

  add_library(${target} ${L_SOURCES})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  foreach(dep IN LISTS L_PUBLIC)
    target_link_libraries(${target} PUBLIC fowtccd_${dep})
  endforeach()
  foreach(dep IN LISTS L_PRIVATE)
    target_link_libraries(${target} PRIVATE fowtccd_${dep})
  endforeach()

  list(JOIN allowed "," allowed_csv)
  file(GLOB_RECURSE files CONFIGURE_DEPENDS
       "${PROJECT_SOURCE_DIR}/${L_DIR}/*.h" "${PROJECT_SOURCE_DIR}/${L_DIR}/*.hpp"
       "${PROJECT_SOURCE_DIR}/${L_DIR}/*.cc" "${PROJECT_SOURCE_DIR}/${L_DIR}/*.cpp")
  set(stamp "${CMAKE_CURRENT_BINARY_DIR}/${target}_includes.stamp")
  add_custom_command(
    OUTPUT "${stamp}"
    COMMAND "${CMAKE_COMMAND}" "-DROOT=${PROJECT_SOURCE_DIR}" "-DLAYER=${L_DIR}"
            "-DALLOWED=${allowed_csv}" "-DSTAMP=${stamp}"
            -P "${FOWTCCD_CHECK_INCLUDES}"
    DEPENDS ${files} "${FOWTCCD_CHECK_INCLUDES}"
    COMMENT "Checking the includes of ${L_DIR}"
    VERBATIM)
  add_custom_target(${target}_includes DEPENDS "${stamp}")
  add_dependencies(${target} ${target}_includes)

  set_property(GLOBAL PROPERTY FOWTCCD_LAYER_DIR_${name} "${L_DIR}")
  set_property(GLOBAL PROPERTY FOWTCCD_LAYER_ALLOWED_${name} "${allowed_csv}")
  set_property(GLOBAL APPEND PROPERTY FOWTCCD_LAYERS ${name})
endfunction()

function(fowtccd_write_layer_table file)
  get_property(layers GLOBAL PROPERTY FOWTCCD_LAYERS)
  set(text "set(FOWTCCD_LAYERS \"${layers}\")\n")
  foreach(name IN LISTS layers)
    get_property(dir GLOBAL PROPERTY FOWTCCD_LAYER_DIR_${name})
    get_property(allowed GLOBAL PROPERTY FOWTCCD_LAYER_ALLOWED_${name})
    string(APPEND text "set(FOWTCCD_LAYER_${name}_DIR \"${dir}\")\n"
                       "set(FOWTCCD_LAYER_${name}_ALLOWED \"${allowed}\")\n")
  endforeach()
  file(WRITE "${file}" "${text}")
endfunction()
