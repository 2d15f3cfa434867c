# Warnings for the project's own targets: sfsat_set_warnings(target).
function(sfsat_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter -Wno-deprecated-enum-enum-conversion)
endfunction()

# sfsat_add_module(<name> [DEPS <targets...>]): the static library sfsat_<name>
# built from every .cc below the calling folder. Files are picked up by glob
# (CONFIGURE_DEPENDS), so adding a source file needs no CMake edit.
function(sfsat_add_module name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  if(sources)
    add_library(sfsat_${name} STATIC ${sources})
    target_link_libraries(sfsat_${name} PUBLIC ${ARG_DEPS})
    target_include_directories(sfsat_${name} PUBLIC ${PROJECT_SOURCE_DIR})
    sfsat_set_warnings(sfsat_${name})
  else()
    add_library(sfsat_${name} INTERFACE)
    target_link_libraries(sfsat_${name} INTERFACE ${ARG_DEPS})
    target_include_directories(sfsat_${name} INTERFACE ${PROJECT_SOURCE_DIR})
  endif()
endfunction()
