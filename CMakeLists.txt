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

if(SFSAT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Sources include headers by their path from the project root: "core/camera/camera.h".
include_directories(${PROJECT_SOURCE_DIR})
# Where tests look for ../shared/data (third-party inputs); absent => tests skip.
set(SFSAT_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Third-party test data")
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
foreach(module tracker metrics reports)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(apps)

if(SFSAT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SFSAT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
