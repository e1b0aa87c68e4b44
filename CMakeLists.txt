cmake_minimum_required(VERSION 3.25)
project(uchosma VERSION 0.1.0 LANGUAGES CXX)

# uchosma: tuning and verification of uniform continuous higher-order sliding-mode controllers.
# See docs/theory.md for the mathematics and README.md for the entry points.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UCHOSMA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(UCHOSMA_BUILD_BENCH "Build the benchmarks under bench/" ON)
if(DEFINED ENV{CI})
  set(_uchosma_werror_default ON)
else()
  set(_uchosma_werror_default OFF)
endif()
option(UCHOSMA_FUZZ "Build the libFuzzer targets under fuzz/ (clang only; instruments the whole tree)" OFF)
option(UCHOSMA_WERROR "Treat warnings as errors (default ON when the CI environment variable is set)"
       ${_uchosma_werror_default})
# The vector engine (lib/src/sim/vector/): the instruction set its SIMD kernels are
# compiled for. x86-64-v4 = AVX-512 (8 doubles per vector), x86-64-v3 = AVX2 + FMA (4), OFF = no
# vector engine. Only lib/src/sim/vector/lane_kernels.cpp and sigma_lanes.cpp are compiled for it;
# at run time a CPU without it uses the scalar engine.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(_uchosma_simd_default x86-64-v4)
else()
  set(_uchosma_simd_default OFF)
endif()
set(UCHOSMA_SIMD ${_uchosma_simd_default} CACHE STRING
    "ISA of the vector engine kernels: x86-64-v4, x86-64-v3 or OFF")
set_property(CACHE UCHOSMA_SIMD PROPERTY STRINGS x86-64-v4 x86-64-v3 OFF)
# Compiler cache: scripts/test builds three trees (Release, sanitizers, fuzz), most of the suite's
# wall time on 2 cores; ccache makes a rebuild of unchanged sources (another clone, a re-run)
# nearly free. base_dir and nohashdir let clones in different folders share the cache entries.
option(UCHOSMA_CCACHE "Compile through ccache when it is installed" ON)
find_program(UCHOSMA_CCACHE_PROGRAM ccache)
if(UCHOSMA_CCACHE AND UCHOSMA_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
      CCACHE_NOHASHDIR=1 ${UCHOSMA_CCACHE_PROGRAM})
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---- dependencies: imported targets only ------------------------------------------------------
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvode nvecserial)
find_package(tomlplusplus REQUIRED)
find_package(muparser REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
if(NOT UCHOSMA_SIMD STREQUAL "OFF")
  find_package(xsimd 8 REQUIRED)  # header-only, private to lib/src/sim/vector/
endif()
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# GiNaC (computer algebra): the Lie derivatives of state_space plants (lib/src/plants/state_space.cpp).
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
# MPI (docs/cluster.md): simulate_batch spreads its runs over the ranks of an mpirun/srun job.
# ON by default when an MPI (Open MPI from Debian: openmpi-bin, libopenmpi-dev) is found; OFF
# builds the same programs without it. Either way the programs also run without mpirun.
# Only MPI's C API is used, from C++ (the project enables no C compiler): MPI_CXX without the
# MPI-2 C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI QUIET COMPONENTS CXX)
option(UCHOSMA_MPI "Distribute batches of simulations over MPI ranks (docs/cluster.md)" ${MPI_CXX_FOUND})
if(UCHOSMA_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)  # private to lib/src/sim/distribution.cpp
endif()

# pagmo2 (Debian libpagmo-dev): the tuner's population back ends pagmo:cmaes, pagmo:xnes and
# pagmo:sade (tuner/README.md). ON when found, so a machine without it builds everything else.
find_package(pagmo CONFIG QUIET)
option(UCHOSMA_PAGMO "Build the tuner's pagmo2 population back ends (CMA-ES, xNES, self-adaptive DE)" ${pagmo_FOUND})
if(UCHOSMA_PAGMO)
  find_package(pagmo CONFIG REQUIRED)  # private to tuner/src/backend_pagmo.cpp
endif()

# The Python module (python/, docs/python.md): ON when pybind11 and the interpreter's headers
# are found (Debian: pybind11-dev, python3-dev), so a machine without them builds everything
# else. The interpreter is Debian's /usr/bin/python3 unless Python_EXECUTABLE says otherwise:
# python3-numpy and python3-matplotlib are installed for it, not for another python3 that may
# come first on PATH (pyenv, conda).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python_FOUND AND pybind11_FOUND)
  set(_uchosma_python_default ON)
else()
  set(_uchosma_python_default OFF)
endif()
option(UCHOSMA_PYTHON "Build the Python module `import uchosma` (python/, docs/python.md)" ${_uchosma_python_default})
if(UCHOSMA_PYTHON AND NOT (Python_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "UCHOSMA_PYTHON needs Python 3 with its headers and pybind11 (python3-dev, pybind11-dev)")
endif()

if(UCHOSMA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "UCHOSMA_FUZZ needs clang (fuzz/build.sh uses clang++-14)")
  endif()
  # Coverage and sanitizers for everything we compile; fuzz/ links libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own targets only.
add_library(uchosma_warnings INTERFACE)
target_compile_options(uchosma_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${UCHOSMA_WERROR}>:-Werror>)

add_subdirectory(lib)
add_subdirectory(cli)
add_subdirectory(verify)
add_subdirectory(simulator)
add_subdirectory(tuner)
if(UCHOSMA_PYTHON)
  add_subdirectory(python)
endif()
if(UCHOSMA_FUZZ)
  add_subdirectory(fuzz)
endif()

if(UCHOSMA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(UCHOSMA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# ---- install / export: find_package(uchosma) for downstream projects --------------------------
install(EXPORT uchosmaTargets NAMESPACE uchosma:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uchosma)
configure_package_config_file(cmake/uchosmaConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/uchosmaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uchosma)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uchosmaConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uchosmaConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/uchosmaConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uchosma)
install(DIRECTORY problems/ DESTINATION ${CMAKE_INSTALL_DATADIR}/uchosma/problems)
