# libuchosma, built as one static library per part (the folder says the part) and an umbrella
# target uchosma::uchosma that links them all. Parts, bottom-up:
#   control : math/, theory/, controllers/   (α recursion, Hurwitz, Theorem 1, the laws, registry)
#   plants  : expr/, plants/                 (muparser expressions, chain, state_space (GiNaC) and the paper's plants)
#   problem : problem/                        (problem files, gains files)
#   sim     : sim/                            (engines, metrics, batch evaluation)
#   report  : report/                         (JSON/Markdown/HTML output helpers)
# Sources are picked up per folder, so adding a controller or a plant is adding a file (and its
# line in the registry table: lib/src/controllers/kinds.hpp, lib/src/plants/registry.cpp).

function(uchosma_part name)
  cmake_parse_arguments(P "" "" "DIRS;DEPS;PRIVATE_DEPS" ${ARGN})
  set(srcs)
  foreach(d IN LISTS P_DIRS)
    file(GLOB_RECURSE part_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${d}/*.cpp)
    list(APPEND srcs ${part_srcs})
  endforeach()
  if(NOT srcs)
    add_library(uchosma_${name} INTERFACE)
    target_include_directories(uchosma_${name} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(uchosma_${name} INTERFACE ${P_DEPS})
  else()
    add_library(uchosma_${name} STATIC ${srcs})
    target_include_directories(uchosma_${name} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_include_directories(uchosma_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(uchosma_${name} PUBLIC ${P_DEPS} PRIVATE ${P_PRIVATE_DEPS} $<BUILD_INTERFACE:uchosma_warnings>)
    set_target_properties(uchosma_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  set_target_properties(uchosma_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(uchosma::${name} ALIAS uchosma_${name})
  install(TARGETS uchosma_${name} EXPORT uchosmaTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

uchosma_part(control DIRS math theory controllers DEPS Eigen3::Eigen PRIVATE_DEPS NLopt::nlopt)
uchosma_part(plants  DIRS expr plants            DEPS uchosma_control PRIVATE_DEPS muparser::muparser PkgConfig::GINAC fmt::fmt)
uchosma_part(problem DIRS problem                DEPS uchosma_control uchosma_plants
             PRIVATE_DEPS tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
uchosma_part(sim     DIRS sim                    DEPS uchosma_control uchosma_plants uchosma_problem Threads::Threads
             PRIVATE_DEPS SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared)
# The batch layer's distribution over MPI ranks (docs/cluster.md); MPI stays out of the headers.
if(UCHOSMA_MPI)
  target_link_libraries(uchosma_sim PRIVATE MPI::MPI_CXX)
  target_compile_definitions(uchosma_sim PRIVATE UCHOSMA_WITH_MPI)
endif()
# The vector engine kernels: the files compiled for the SIMD instruction set (UCHOSMA_SIMD: the
# closed-loop kernels and Lemma 1's σ-subsystem, sim/vector/sigma_lanes.cpp), with
# a·b + c kept as two roundings like the scalar engine; xsimd stays a build-only dependency.
# -Wno-(maybe-)uninitialized: GCC 12's avx512fintrin.h trips them in _mm512_undefined_*
# (GCC bug 105593, fixed in GCC 13), in code this project does not own.
if(NOT UCHOSMA_SIMD STREQUAL "OFF")
  if(UCHOSMA_SIMD STREQUAL "x86-64-v4")
    set(_simd_level 4)
  elseif(UCHOSMA_SIMD STREQUAL "x86-64-v3")
    set(_simd_level 3)
  else()
    message(FATAL_ERROR "UCHOSMA_SIMD = ${UCHOSMA_SIMD}: expected x86-64-v4, x86-64-v3 or OFF")
  endif()
  # SLEEF's deterministic sin/cos (Sleef_finz_*: lane-wise, ≤ 1 ulp; bench/README.md "SLEEF for
  # the lane math"): required, so that a build's lane results never depend on what is installed.
  find_library(UCHOSMA_SLEEF_LIBRARY sleef)
  find_path(UCHOSMA_SLEEF_INCLUDE_DIR sleef.h)
  if(NOT UCHOSMA_SLEEF_LIBRARY OR NOT UCHOSMA_SLEEF_INCLUDE_DIR)
    message(FATAL_ERROR "the vector engine (UCHOSMA_SIMD = ${UCHOSMA_SIMD}) needs SLEEF: install "
                        "libsleef-dev (scripts/setup does) or configure with -DUCHOSMA_SIMD=OFF")
  endif()
  target_include_directories(uchosma_sim SYSTEM PRIVATE ${UCHOSMA_SLEEF_INCLUDE_DIR})
  target_link_libraries(uchosma_sim PRIVATE ${UCHOSMA_SLEEF_LIBRARY})
  target_compile_definitions(uchosma_sim PRIVATE UCHOSMA_SIMD_KERNELS UCHOSMA_SIMD_LEVEL=${_simd_level})
  # headers only: the imported target also names xtl, which xsimd does not need here
  target_include_directories(uchosma_sim SYSTEM PRIVATE $<TARGET_PROPERTY:xsimd,INTERFACE_INCLUDE_DIRECTORIES>)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/sim/vector/lane_kernels.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/vector/sigma_lanes.cpp PROPERTIES COMPILE_OPTIONS
    "-march=${UCHOSMA_SIMD};-ffp-contract=off;$<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized;-Wno-maybe-uninitialized>")
endif()
# Compiled expressions (expr/codegen.hpp): every generated source starts with the prelude, the
# text of the headers the generated template needs (their own #include "..." and #pragma once
# lines dropped), embedded here so the cache key covers all of it. The compiler is told the
# vector engine's instruction set, SLEEF and xsimd.
set(_prelude "")
foreach(h include/uchosma/math/scalar_ops.hpp src/sim/vector/lane_math.hpp src/expr/codegen_ops.hpp)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${h} _text)
  string(REGEX REPLACE "#pragma once\n" "" _text "${_text}")
  string(REGEX REPLACE "#include \"[^\"]*\"\n" "" _text "${_text}")
  string(APPEND _prelude "// ---- ${h}\n${_text}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${h})
endforeach()
set(UCHOSMA_CODEGEN_PRELUDE "${_prelude}")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/src/expr/codegen_prelude.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/codegen_prelude.cpp @ONLY)
target_sources(uchosma_plants PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/codegen_prelude.cpp)
if(NOT UCHOSMA_SIMD STREQUAL "OFF")
  find_path(UCHOSMA_XSIMD_INCLUDE_DIR xsimd/xsimd.hpp)
  target_compile_definitions(uchosma_plants PRIVATE UCHOSMA_CODEGEN
    "UCHOSMA_CODEGEN_MARCH=\"${UCHOSMA_SIMD}\""
    "UCHOSMA_CODEGEN_XSIMD_INCLUDE=\"${UCHOSMA_XSIMD_INCLUDE_DIR}\""
    "UCHOSMA_CODEGEN_SLEEF_INCLUDE=\"${UCHOSMA_SLEEF_INCLUDE_DIR}\""
    "UCHOSMA_CODEGEN_SLEEF_LIBRARY=\"${UCHOSMA_SLEEF_LIBRARY}\"")
endif()
target_link_libraries(uchosma_plants PRIVATE ${CMAKE_DL_LIBS})

uchosma_part(report  DIRS report                 DEPS uchosma_control nlohmann_json::nlohmann_json
             PRIVATE_DEPS fmt::fmt)

add_library(uchosma INTERFACE)
target_link_libraries(uchosma INTERFACE uchosma_control uchosma_plants uchosma_problem uchosma_sim uchosma_report)
set_target_properties(uchosma PROPERTIES EXPORT_NAME uchosma)
add_library(uchosma::uchosma ALIAS uchosma)
install(TARGETS uchosma EXPORT uchosmaTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
