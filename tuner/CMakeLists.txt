# uchosma-tune: gain search under Theorem 1 (NLopt, Ipopt, Ceres back ends; pagmo2's when UCHOSMA_PAGMO). See tuner/README.md.
# The pipeline lives in uchosma_tuner_lib (exported as uchosma::tune, entry point uchosma/tune.hpp).
file(GLOB tuner_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT UCHOSMA_PAGMO)
  list(FILTER tuner_srcs EXCLUDE REGEX "backend_pagmo\\.cpp$")
endif()
if(tuner_srcs)
  add_library(uchosma_tuner_lib STATIC ${tuner_srcs})
  target_include_directories(uchosma_tuner_lib PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(uchosma_tuner_lib PUBLIC uchosma::uchosma uchosma_verify_lib
                        PRIVATE NLopt::nlopt Ceres::ceres PkgConfig::IPOPT fmt::fmt $<BUILD_INTERFACE:uchosma_warnings>)
  if(UCHOSMA_PAGMO)
    target_link_libraries(uchosma_tuner_lib PRIVATE Pagmo::pagmo)
    target_compile_definitions(uchosma_tuner_lib PRIVATE UCHOSMA_HAVE_PAGMO=1)
    # Eigen allocates with its own aligned malloc when __SANITIZE_ADDRESS__ is defined, and with
    # plain malloc otherwise: the sanitizer build would free pagmo's (uninstrumented) vectors the
    # other way. Say what libpagmo was built with (glibc's malloc is 16-byte aligned).
    if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
      set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/backend_pagmo.cpp PROPERTIES
                                  COMPILE_DEFINITIONS EIGEN_MALLOC_ALREADY_ALIGNED=1)
    endif()
  endif()
  set_target_properties(uchosma_tuner_lib PROPERTIES EXPORT_NAME tune POSITION_INDEPENDENT_CODE ON)
  add_library(uchosma::tune ALIAS uchosma_tuner_lib)
  install(TARGETS uchosma_tuner_lib EXPORT uchosmaTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  add_executable(uchosma-tune main.cpp)
  target_link_libraries(uchosma-tune PRIVATE uchosma_tuner_lib uchosma_cli fmt::fmt uchosma_warnings)
  install(TARGETS uchosma-tune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
