cmake_minimum_required(VERSION 3.22)
project(endure VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)

option(ENDURE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ENDURE_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(ENDURE_WERROR "Treat warnings as errors" OFF)
option(ENDURE_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

# The Python module (python/): built for Debian's python3 at /usr/bin/python3, never for whatever
# python3 comes first on the PATH (pyenv, conda, a venv), whose headers and ABI may differ. On by
# default when Python 3, its development files, NumPy and pybind11 are all found.
if(NOT DEFINED ENDURE_BUILD_PYTHON OR ENDURE_BUILD_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
set(ENDURE_PYTHON_FOUND OFF)
if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
  set(ENDURE_PYTHON_FOUND ON)
endif()
option(ENDURE_BUILD_PYTHON "Build the Python module endure (python/)" ${ENDURE_PYTHON_FOUND})
if(ENDURE_BUILD_PYTHON AND NOT ENDURE_PYTHON_FOUND)
  message(FATAL_ERROR "ENDURE_BUILD_PYTHON needs python3-dev, python3-numpy and pybind11-dev")
endif()

# Warnings for everything we compile. Floating point: the Robotarium kinematics must match the
# Python reference bit for bit, so no FMA contraction and no fast-math anywhere (robotarium-model.md §11).
add_library(endure_options INTERFACE)
target_compile_options(endure_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -ffp-contract=off -fno-fast-math)
# GCC 12 reports -Wrestrict inside libstdc++'s own std::string concatenation at -O2 (GCC bug
# 105329, a false positive); it says nothing about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(endure_options INTERFACE -Wno-restrict)
endif()
if(ENDURE_WERROR)
  target_compile_options(endure_options INTERFACE -Werror)
endif()

# Version string baked into every run record, so a row of results names the binary that made it:
# regenerated at every build (cmake/write_git_describe.cmake), not only at configure time.
set(ENDURE_GIT_DESCRIBE_FILE ${CMAKE_BINARY_DIR}/generated/endure_git_describe.inc)
add_custom_target(endure_git_describe
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${ENDURE_GIT_DESCRIBE_FILE}
    -P ${CMAKE_SOURCE_DIR}/cmake/write_git_describe.cmake
  BYPRODUCTS ${ENDURE_GIT_DESCRIBE_FILE}
  COMMENT "git describe" VERBATIM)

# Fuzzing instruments everything (library included) for coverage, ASan and UBSan; only the fuzz
# targets themselves link libFuzzer's main (fuzz/CMakeLists.txt).
if(ENDURE_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ENDURE_BUILD_FUZZ needs clang (libFuzzer); use the `fuzz` preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src/endure)
add_subdirectory(apps/endure)
if(ENDURE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(ENDURE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ENDURE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(ENDURE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
