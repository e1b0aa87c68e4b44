# Benchmarks (not tests): Google Benchmark and whole-program timing. Run them by hand:
#   build/bench/bench_<name>
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS bench_srcs)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE uchosma::uchosma benchmark::benchmark uchosma_warnings)
  target_compile_definitions(${name} PRIVATE UCHOSMA_PROBLEMS_DIR="${PROJECT_SOURCE_DIR}/problems")
endforeach()
# pitch_law_limit searches with NLopt's Nelder-Mead (bench/README.md).
target_link_libraries(pitch_law_limit PRIVATE NLopt::nlopt)
