# A project outside smclab's tree that links the installed library (tests/install_test.cmake
# builds it against a temporary prefix): what a researcher's own CMake project does.
cmake_minimum_required(VERSION 3.20)
project(smclab_outside LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(smclab 0.1 REQUIRED)
add_executable(smclab_outside main.cpp)
target_link_libraries(smclab_outside PRIVATE smclab::smclab)
