# uchosma-tune: gain search under Theorem 1 (NLopt, Ipopt, Ceres back ends). See tuner/README.md.
file(GLOB tuner_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(tuner_srcs)
  add_library(uchosma_tuner_lib STATIC ${tuner_srcs})
  target_include_directories(uchosma_tuner_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(uchosma_tuner_lib PUBLIC uchosma::uchosma uchosma_verify_lib
                        PRIVATE NLopt::nlopt Ceres::ceres PkgConfig::IPOPT fmt::fmt uchosma_warnings)
  add_executable(uchosma-tune main.cpp)
  target_link_libraries(uchosma-tune PRIVATE uchosma_tuner_lib CLI11::CLI11 fmt::fmt uchosma_warnings)
  install(TARGETS uchosma-tune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
