# A tiny downstream project: finds the installed uchosma and uses it (README.md "Library").
cmake_minimum_required(VERSION 3.25)
project(uchosma_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(uchosma REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE uchosma::tune uchosma::verify)
