cmake_minimum_required(VERSION 3.22)
project(sfsat VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SFSAT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SFSAT_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" OFF)
option(SFSAT_USE_CCACHE "Compile through ccache when it is installed" ON)
if(SFSAT_USE_CCACHE)
  find_program(SFSAT_CCACHE ccache)
  if(SFSAT_CCACHE)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${SFSAT_CCACHE})
  endif()
endif()
option(SFSAT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)
include(cmake/Modules.cmake)

if(SFSAT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where tests find the third-party inputs they read (testdata/ in the repository, with
# their licenses); a missing file fails its test.
set(SFSAT_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/testdata" CACHE PATH "Third-party test data")
add_compile_definitions(SFSAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Provenance written into every sequence (as of configure time).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE SFSAT_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SFSAT_GIT_COMMIT)
  set(SFSAT_GIT_COMMIT "unknown")
endif()

add_subdirectory(core)
add_subdirectory(renderer)
add_subdirectory(scenarios)
add_subdirectory(tracker)
add_subdirectory(metrics)
add_subdirectory(reports)
add_subdirectory(apps)

# Each library's transitive sfsat_* dependencies, for the layering test (tests/layering).
get_property(sfsat_libraries GLOBAL PROPERTY SFSAT_LIBRARIES)
set(link_closure_text "")
foreach(library ${sfsat_libraries})
  sfsat_link_closure(${library} closure)
  string(REPLACE ";" " " closure "${closure}")
  string(APPEND link_closure_text "${library}: ${closure}\n")
endforeach()
file(WRITE ${CMAKE_BINARY_DIR}/layering/link_closure.txt "${link_closure_text}")

if(SFSAT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SFSAT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
