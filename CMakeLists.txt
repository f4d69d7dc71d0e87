# aeroid: identification of nonlinear aircraft aerodynamic models from
# flight-test archives. Top-level build: the library layers in pipeline/,
# thin stage executables in stages/, tests/ and benchmarks in tools/.
cmake_minimum_required(VERSION 3.22)
project(aeroid VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AEROID_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AEROID_SANITIZE_THREAD "Build with ThreadSanitizer (not with AEROID_SANITIZE)" OFF)
option(AEROID_BUILD_TESTS "Build the GoogleTest suite" ON)
option(AEROID_BUILD_BENCHMARKS "Build the benchmark executables in tools/" ON)
# A stage is a short process (the HFB-320 textbook estimate is tens of ms):
# loading and relocating some forty shared libraries (HDF5 pulls in curl,
# GnuTLS, Kerberos, LDAP ...) took half of its start-up. With this option the
# libraries Debian also ships as archives (HDF5 with szip/aec and zlib, matio,
# OpenSSL's libcrypto, pugixml, SQLite) are linked statically; TBB, fmt,
# toml++ and the C++ runtime stay shared (Debian ships no archives of the first
# three). An archive that is missing falls back to the shared library, saying so.
option(AEROID_STATIC_LINK "Link HDF5, matio, libcrypto, pugixml and SQLite statically" ON)
option(AEROID_FUZZ "Build the libFuzzer targets of fuzz/ (clang; tools/fuzz.sh)" OFF)
set(AEROID_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Folder with reference/ and data/ (the real flight data and DAVE-ML files)")

# ccache, when present (tools/setup-debian.sh installs it), with paths made
# relative to the checkout so that clones and worktrees share one cache.
find_program(AEROID_CCACHE ccache)
if(AEROID_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1 ${AEROID_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1 ${AEROID_CCACHE})
endif()

# Instruction set. aeroid is built from source on the machine that runs it
# (README), so by default ("auto") it uses x86-64-v3 (AVX2, FMA, BMI2: x86
# processors since 2013-2015) when the build machine has it: the kinematic
# filter's Jet derivatives then run on four doubles at a time instead of two
# (its Jacobian 1.9 times, the demo's kinematic stage 1.5 times faster, the
# same calibration; BENCHMARKS.md "The x86-64-v3 build"). -ffp-contract=off keeps every a * b + c two roundings, as
# without it (no fused multiply-add: the symmetric kernels stay symmetric).
# The results differ from a baseline build's in the last bits, not between
# thread counts. "portable" builds for any x86-64 (e.g. binaries for older
# machines); "x86-64-v3" forces it. With it GCC 12 prints a few
# -Warray-bounds warnings about 256-bit loads from Eigen's 2- and 3-vectors:
# a known false positive of GCC on Eigen's AVX code (GCC bug 106247, Eigen
# issue 2506), in branches Eigen never takes for those sizes.
set(AEROID_ISA "auto" CACHE STRING "Instruction set: auto, x86-64-v3 or portable")
set_property(CACHE AEROID_ISA PROPERTY STRINGS auto x86-64-v3 portable)
if(NOT AEROID_ISA MATCHES "^(auto|x86-64-v3|portable)$")
  message(FATAL_ERROR "AEROID_ISA is '${AEROID_ISA}': use auto, x86-64-v3 or portable")
endif()
set(AEROID_USE_V3 OFF)
if(AEROID_ISA STREQUAL "x86-64-v3")
  set(AEROID_USE_V3 ON)
elseif(AEROID_ISA STREQUAL "auto" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
  check_cxx_source_runs([=[
    int main() {
      __builtin_cpu_init();
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
             __builtin_cpu_supports("bmi2") ? 0 : 1;
    }]=] AEROID_HOST_HAS_X86_64_V3)
  unset(CMAKE_REQUIRED_FLAGS)
  set(AEROID_USE_V3 ${AEROID_HOST_HAS_X86_64_V3})
endif()
if(AEROID_USE_V3)
  string(APPEND CMAKE_C_FLAGS " -march=x86-64-v3 -ffp-contract=off")
  string(APPEND CMAKE_CXX_FLAGS " -march=x86-64-v3 -ffp-contract=off")
  message(STATUS "aeroid: instruction set x86-64-v3 (AEROID_ISA=${AEROID_ISA})")
else()
  message(STATUS "aeroid: instruction set baseline x86-64 (AEROID_ISA=${AEROID_ISA})")
endif()

# -Wno-restrict: GCC 12 reports false positives inside libstdc++'s string
# concatenation (GCC bug 105329).
add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter -Wno-restrict)
if(AEROID_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AEROID_SANITIZE_THREAD)
  if(AEROID_SANITIZE)
    message(FATAL_ERROR "AEROID_SANITIZE_THREAD and AEROID_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(AEROID_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AEROID_FUZZ needs clang: CC=clang CXX=clang++ cmake -DAEROID_FUZZ=ON ...")
  endif()
  # -Wno-unknown-warning-option: clang does not know GCC's -Wno-restrict above.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -Wno-unknown-warning-option)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(tomlplusplus REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(pugixml REQUIRED)
include(cmake/static_link.cmake)
include(cmake/string_ops.cmake)

# Version string: project version plus the git commit, baked in at configure time.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE AEROID_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT AEROID_GIT_DESCRIBE)
  set(AEROID_GIT_DESCRIBE "unknown")
endif()

add_subdirectory(pipeline)
aeroid_static_sqlite3()
add_subdirectory(stages)
if(AEROID_BUILD_BENCHMARKS)
  add_subdirectory(tools)
endif()
if(AEROID_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# Fuzz targets of the readers: libFuzzer with AEROID_FUZZ, else corpus replays in the tests.
add_subdirectory(fuzz)
