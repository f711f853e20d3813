cmake_minimum_required(VERSION 3.25)
project(nfdrive VERSION 0.1.0 DESCRIPTION "Neuro-fuzzy identification and learning control of drive systems" LANGUAGES CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

find_program(NFDRIVE_CCACHE ccache)
if(NFDRIVE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${NFDRIVE_CCACHE}")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NFDRIVE_WERROR "Treat warnings in project code as errors" ON)
option(NFDRIVE_NATIVE_ARCH "Compile for the host CPU (-march=native)" ON)
option(NFDRIVE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(NFDRIVE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(NFDRIVE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NFDRIVE_FUZZ "Build only core and its libFuzzer targets (tests/fuzz; needs clang)" OFF)
set(NFDRIVE_TEST_SHARDS 0 CACHE STRING
    "0: one CTest test per GoogleTest case; K > 0: K shards per test binary (cmake/NfdriveTargets.cmake)")
set(NFDRIVE_WITH_MPI "AUTO" CACHE STRING "Build MPI support for distributed sweeps: ON, OFF or AUTO")

# --- dependencies (all Debian packages; see cmake/build.sh) -------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(Fuzzylite)  # library for the oracle tests and benchmarks; cmake/FindFuzzylite.cmake
if(NFDRIVE_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(NFDRIVE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
set(NFDRIVE_HAVE_MPI OFF)
if(NOT NFDRIVE_WITH_MPI STREQUAL "OFF")
  if(NFDRIVE_WITH_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI QUIET COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    set(NFDRIVE_HAVE_MPI ON)
  endif()
endif()
message(STATUS "nfdrive: MPI support ${NFDRIVE_HAVE_MPI}, sanitizers ${NFDRIVE_SANITIZE}")

# --- flags for project targets ------------------------------------------------------------------
add_library(nfdrive_flags INTERFACE)
target_compile_options(nfdrive_flags INTERFACE -Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 false positives inside libstdc++ and the AVX-512 intrinsics Eigen inlines (GCC PR105329,
  # PR105593): they point into system headers, not at project code.
  target_compile_options(nfdrive_flags INTERFACE -Wno-restrict -Wno-maybe-uninitialized)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # -Wpsabi only notes that passing 64-byte vector-extension values differs between -mavx512f and
  # not; core's vectorised kernels pass them only between inline functions of one translation unit.
  target_compile_options(nfdrive_flags INTERFACE -Wno-psabi)
endif()
if(NFDRIVE_WERROR)
  target_compile_options(nfdrive_flags INTERFACE -Werror)
endif()
if(NFDRIVE_NATIVE_ARCH AND NOT NFDRIVE_FUZZ)
  target_compile_options(nfdrive_flags INTERFACE -march=native)
endif()
if(NFDRIVE_SANITIZE)
  # UndefinedBehaviorSanitizer without the checks of every pointer use (null, alignment, vptr and the
  # nonnull attributes), which cost a fifth of this build's compile time: AddressSanitizer reports a
  # null or wild dereference as a SEGV with its stack, and x86-64 faults on a misaligned vector load.
  set(_nf_unchecked null,alignment,vptr,nonnull-attribute,returns-nonnull-attribute)
  target_compile_options(nfdrive_flags INTERFACE -fsanitize=address,undefined -fno-sanitize=${_nf_unchecked}
                                                 -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(nfdrive_flags INTERFACE -fsanitize=address,undefined -fno-sanitize=${_nf_unchecked})
endif()

include(GNUInstallDirs)
include(NfdriveTargets)

if(NFDRIVE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "NFDRIVE_FUZZ=ON needs clang (-DCMAKE_CXX_COMPILER=clang++); found ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # The readers are what is fuzzed: core is built for the portable target (no -march=native: GCC's
  # AVX-512 builtins in core's kernels are not clang's), and GCC's warning pragmas are not clang's.
  target_compile_options(nfdrive_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                 -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g
                                                 -Wno-unknown-warning-option -Wno-psabi)
  target_link_options(nfdrive_flags INTERFACE -fsanitize=address,undefined)
  add_subdirectory(core)
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(core)
add_subdirectory(identification)
add_subdirectory(control)
add_subdirectory(experiments)
include(NfdrivePackage)  # install rules, CMake package, Debian packages

if(NFDRIVE_BUILD_TESTS OR NFDRIVE_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
