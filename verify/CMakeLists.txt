# uchosma-verify: condition checks, bound tests, worst-case search and reports.
# The logic lives in uchosma_verify_lib (exported as uchosma::verify, entry point
# uchosma/verify.hpp) so that tests and other programs call it without spawning the program.
file(GLOB verify_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(uchosma_verify_lib STATIC ${verify_srcs})
target_include_directories(uchosma_verify_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(uchosma_verify_lib PUBLIC uchosma::uchosma nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt $<BUILD_INTERFACE:uchosma_warnings>)
set_target_properties(uchosma_verify_lib PROPERTIES EXPORT_NAME verify POSITION_INDEPENDENT_CODE ON)
add_library(uchosma::verify ALIAS uchosma_verify_lib)
install(TARGETS uchosma_verify_lib EXPORT uchosmaTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_executable(uchosma-verify main.cpp)
target_link_libraries(uchosma-verify PRIVATE uchosma_verify_lib uchosma_cli fmt::fmt uchosma_warnings)
install(TARGETS uchosma-verify RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
