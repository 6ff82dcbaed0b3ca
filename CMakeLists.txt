cmake_minimum_required(VERSION 3.25)
project(qstrr VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  # -O2 without -g: CGAL translation units are costly to compile with debug info.
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(QSTRR_BUILD_TESTS "Build the tests" ON)
option(QSTRR_BUILD_BENCH "Build the benchmarks" ON)
option(QSTRR_BUILD_CLIENTS "Build the command-line and Python clients" ON)

# libgrpc++-dev's CMake config uses Threads::Threads without looking it up.
find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
# zlib for CRC-32 of map chunks (ingest/, the CLI): already linked through gRPC and protobuf.
find_package(ZLIB REQUIRED)
# libcrypto for HMAC-SHA256 (the page tokens, server/status.cc); gRPC links it already.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Programs land in build/bin, where the README, the scripts and the tests look for them.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

include(cmake/qstrr.cmake)

if(QSTRR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(proto)
add_subdirectory(geometry)
add_subdirectory(ontology)
add_subdirectory(storage)
add_subdirectory(reasoner)
add_subdirectory(ingest)
add_subdirectory(bim)
add_subdirectory(server)
if(QSTRR_BUILD_CLIENTS)
  add_subdirectory(clients)
endif()
if(QSTRR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(QSTRR_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
