# Helpers shared by the programs' main() only (command-line parsing with CLI11, messages for bad
# input): an interface target that is neither installed nor exported, so the installed headers
# need nothing the package does not depend on.
add_library(uchosma_cli INTERFACE)
target_include_directories(uchosma_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(uchosma_cli INTERFACE uchosma::uchosma CLI11::CLI11)
