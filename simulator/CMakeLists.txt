# uchosma-sim: simulate a problem's closed loop; CSV, gnuplot plots and JSON metrics.
add_executable(uchosma-sim main.cpp)
target_link_libraries(uchosma-sim PRIVATE uchosma::uchosma uchosma_cli fmt::fmt
                      nlohmann_json::nlohmann_json uchosma_warnings)
install(TARGETS uchosma-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
