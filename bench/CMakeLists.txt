# Benchmarks (not tests): Google Benchmark and whole-program timing. Run them by hand:
#   build/bench/bench_<name>
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# sleef_lanes.cpp and lane_pow.cpp are standalone probes of the lane math (bench/README.md, "SLEEF
# for the lane math", "The lane power"): not part of the build; targets outside `all` where SLEEF
# and AVX-512 kernels are there.
list(REMOVE_ITEM bench_srcs ${CMAKE_CURRENT_SOURCE_DIR}/sleef_lanes.cpp ${CMAKE_CURRENT_SOURCE_DIR}/lane_pow.cpp)
foreach(src IN LISTS bench_srcs)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE uchosma::uchosma benchmark::benchmark uchosma_warnings)
  target_compile_definitions(${name} PRIVATE UCHOSMA_PROBLEMS_DIR="${PROJECT_SOURCE_DIR}/problems")
endforeach()
# pitch_law_limit searches with NLopt's Nelder-Mead (bench/README.md).
target_link_libraries(pitch_law_limit PRIVATE NLopt::nlopt)

# build/bench/sleef_lanes and build/bench/lane_pow: `cmake --build build --target sleef_lanes lane_pow`
# (never built by default).
find_library(UCHOSMA_SLEEF_LIBRARY sleef)
find_path(UCHOSMA_SLEEF_INCLUDE_DIR sleef.h)
if(UCHOSMA_SLEEF_LIBRARY AND UCHOSMA_SLEEF_INCLUDE_DIR AND UCHOSMA_SIMD STREQUAL "x86-64-v4")
  foreach(probe IN ITEMS sleef_lanes lane_pow)
    add_executable(${probe} EXCLUDE_FROM_ALL ${probe}.cpp)
    target_include_directories(${probe} PRIVATE ${PROJECT_SOURCE_DIR}/lib/src ${PROJECT_SOURCE_DIR}/lib/include
                               ${UCHOSMA_SLEEF_INCLUDE_DIR})
    target_include_directories(${probe} SYSTEM PRIVATE $<TARGET_PROPERTY:xsimd,INTERFACE_INCLUDE_DIRECTORIES>)
    target_compile_options(${probe} PRIVATE -march=x86-64-v4 -ffp-contract=off
                           $<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized -Wno-maybe-uninitialized>)
    target_link_libraries(${probe} PRIVATE ${UCHOSMA_SLEEF_LIBRARY} uchosma_warnings)
  endforeach()
endif()
# cluster_costs measures the wire format of lib/src/sim/distribution.hpp (a lib-internal header).
target_include_directories(cluster_costs PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
