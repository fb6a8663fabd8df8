# A policy built outside endure against the installed package:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/endure/is/installed && cmake --build build
cmake_minimum_required(VERSION 3.22)
project(custom_policy LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(endure 0.1 REQUIRED)

add_executable(custom_policy custom_policy.cpp)
target_link_libraries(custom_policy PRIVATE endure::endure)
