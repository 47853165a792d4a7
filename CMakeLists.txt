cmake_minimum_required(VERSION 3.25)
project(rct_bench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RCT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RCT_BUILD_BENCHMARKS "Build the Google Benchmark suite (rct_bench)" ON)
option(RCT_BUILD_PYTHON "Build the rct Python module (pybind11)" ON)
option(RCT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RCT_FUZZ "Build the fuzz targets with libFuzzer (clang; implies RCT_SANITIZE)" OFF)
if(RCT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RCT_FUZZ needs clang (the fuzz preset uses clang++-14 from Debian's clang-14)")
  endif()
  set(RCT_SANITIZE ON)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(NLopt 2.7 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(Threads REQUIRED)
if(NOT EXISTS /usr/include/nlopt.hpp AND NOT EXISTS ${NLOPT_INCLUDE_DIRS}/nlopt.hpp)
  message(STATUS "nlopt.hpp not found next to nlopt.h; install libnlopt-cxx-dev")
endif()

add_library(rct_warnings INTERFACE)
target_compile_options(rct_warnings INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 reports -Wrestrict false positives inside libstdc++'s std::string operator+ at -O2
# (GCC bug 105329, fixed in GCC 13); they are not in this project's code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(rct_warnings INTERFACE -Wno-restrict)
endif()
if(RCT_SANITIZE)
  target_compile_options(rct_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                -fno-sanitize-recover=undefined)
  target_link_options(rct_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(RCT_FUZZ)
  # Coverage feedback from all of the project's code; the targets link libFuzzer's main.
  target_compile_options(rct_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()

# The commit the binary is built from, and whether the work tree differed from it, stamped at every
# build (cmake/build_stamp.cmake; "unknown" without git), for run.json and --version.
set(RCT_BUILD_STAMP ${PROJECT_BINARY_DIR}/generated/build_stamp.cpp)
add_custom_target(rct_build_stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${RCT_BUILD_STAMP}
          -P ${PROJECT_SOURCE_DIR}/cmake/build_stamp.cmake
  BYPRODUCTS ${RCT_BUILD_STAMP}
  COMMENT "Stamping the build with its commit" VERBATIM)

if(RCT_BUILD_PYTHON)
  # Debian's interpreter, whose packages (numpy, pandas, pytest, nbclient) the module and its
  # tests use, ahead of any other python3 on the PATH.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG)
  if(NOT Python_FOUND OR NOT pybind11_FOUND)
    message(STATUS "pybind11 or Python headers not found: the Python module is not built "
                   "(scripts/install-deps.sh installs pybind11-dev and python3-dev)")
    set(RCT_BUILD_PYTHON OFF)
  endif()
endif()

add_subdirectory(src)

if(RCT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

if(RCT_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: rct_bench is not built")
  endif()
endif()
