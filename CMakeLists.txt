cmake_minimum_required(VERSION 3.24)
project(lookout VERSION 0.1.0 LANGUAGES C CXX)

# Lookout: object search and localization for an indoor robot with a PTZ camera.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(LOOKOUT_WERROR "Treat warnings as errors (on in CI)" OFF)
option(LOOKOUT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LOOKOUT_BUILD_BENCHMARKS "Build the benchmarks" ON)
# The libFuzzer harnesses of tests/fuzz (launch_scripts/fuzz.sh): clang only, every target built
# with coverage instrumentation, AddressSanitizer and UndefinedBehaviorSanitizer; the tests are
# not configured in such a build.
option(LOOKOUT_FUZZ "Build the libFuzzer harnesses instead of the tests (clang)" OFF)
# Line tables only (-g1): backtraces and sanitizer reports keep file and line, and a full build
# takes about a fifth less compiler time with objects half the size (CI builds twice on 2 cores).
option(LOOKOUT_LINE_TABLES_ONLY "Debug information as line tables only (-g1; on in CI)" OFF)

# Warnings apply to our C++ only: idlc's generated C is not ours to fix.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>
                    $<$<COMPILE_LANGUAGE:CXX>:-Wpedantic>)
if(LOOKOUT_WERROR)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Werror>)
endif()
# After the build type's -g on the command line, so it wins.
if(LOOKOUT_LINE_TABLES_ONLY)
  add_compile_options(-g1)
endif()
if(LOOKOUT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LOOKOUT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LOOKOUT_FUZZ needs clang (CC=clang CXX=clang++): libFuzzer is clang's")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(CycloneDDS REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

enable_testing()
include(cmake/LookoutTesting.cmake)

# Project headers are included by their path from the repository root ("planning/views.hpp").
include_directories(${PROJECT_SOURCE_DIR})

add_subdirectory(common)
add_subdirectory(idl)
add_subdirectory(components)
# Libraries that later work adds; each folder owns its CMakeLists.txt.
add_subdirectory(planning)
add_subdirectory(vision)
add_subdirectory(localization)
add_subdirectory(drivers)
add_subdirectory(tools)
# The search components wrap planning/, vision/ and the world parser, so they come after them.
add_subdirectory(components/search)
# The remote dashboard: watches a search over DDS, serves a live web page.
add_subdirectory(dashboard)
if(LOOKOUT_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  add_subdirectory(tests)
endif()
