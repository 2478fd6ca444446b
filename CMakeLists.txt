cmake_minimum_required(VERSION 3.25)
project(utexgen VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(UTEXGEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UTEXGEN_BUILD_TESTS "Build the test suite" ON)
option(UTEXGEN_BUILD_BENCH "Build the benchmarks" ON)
# `mpirun -np N utexgen run ...` (docs/distributed.md); on when an MPI library is found. Without it
# utexgen runs in one process exactly as before and refuses to start under an MPI launcher.
option(UTEXGEN_MPI "Distributed runs with MPI, when an MPI library is found" ON)
# libFuzzer targets (fuzz/, scripts/fuzz): needs clang; the libraries they test are compiled with
# the fuzzer's coverage instrumentation and ASan + UBSan, and nothing else is built.
option(UTEXGEN_FUZZ "Build only the fuzz targets and the parsers they test" OFF)
# Most of the build time is spent instantiating the same nlohmann::json, Eigen and TBB templates
# in every translation unit; compiling each target's sources in batches does that once per batch
# (build times: docs/results.md, Build).
option(UTEXGEN_UNITY_BUILD "Compile each target's sources in batches" ON)
set(CMAKE_UNITY_BUILD ${UTEXGEN_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)
if(UTEXGEN_SANITIZE)
  # -g1: line tables are all a sanitizer report needs, and full debug info doubles compile time.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(UTEXGEN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "UTEXGEN_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # -UNDEBUG: assertions (nlohmann-json's among them) stay on, they catch misuse no sanitizer sees.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g1 -UNDEBUG)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(UtexgenDependencies)
include(UtexgenIncludeViews)

# Plugins land next to the executable so `utexgen` finds them without configuration.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(UTEXGEN_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)

if(UTEXGEN_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(core)
add_subdirectory(graph)
add_subdirectory(scene)
if(UTEXGEN_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()
# --- more library folders (one line each) ---
add_subdirectory(synth)
add_subdirectory(eval)
add_subdirectory(scene/index)
add_subdirectory(report)
add_subdirectory(distributed)
# --- end more library folders ---
add_subdirectory(nodes)
add_subdirectory(plugins)
add_subdirectory(apps/utexgen)
if(UTEXGEN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(UTEXGEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
