cmake_minimum_required(VERSION 3.25)
# C is enabled on purpose: PCL's VTK dependency looks for MPI's C interface on Debian 12.
project(deixis C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# Never -march=native: Eigen's alignment would then differ from Debian's PCL build (double free).
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# The fuzz build (tests/fuzz, clang only): every library instrumented for libFuzzer's coverage and
# under ASan + UBSan, any report fatal. `cmake -DDEIXIS_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++
# -DCMAKE_C_COMPILER=clang` then `cmake --build B --target fuzz_all`; tests/fuzz/run.sh runs them.
option(DEIXIS_FUZZ "build the libFuzzer targets (clang)" OFF)
if(DEIXIS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DEIXIS_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DeixisHelpers)

find_package(FlatBuffers REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common io segmentation surface kdtree search filters sample_consensus)
find_package(TIFF REQUIRED)

enable_testing()

# Where the real recordings live (tests skip themselves with the reason when it is absent).
set(DEIXIS_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH "folder of the real recordings")

add_subdirectory(messages)
add_subdirectory(graph)
add_subdirectory(operators)
add_subdirectory(deploy)
add_subdirectory(tests)
add_subdirectory(bench)
