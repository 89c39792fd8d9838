# Cooperative evasion strategy service: core library, schema, server, CLI, tests.
cmake_minimum_required(VERSION 3.25)
project(evasion VERSION 0.1.0 LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are not supported; use cmake -B build")
endif()

option(EVASION_BUILD_TESTS "Build the GoogleTest suites" ON)
option(EVASION_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(EVASION_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(EVASION_WERROR "Treat warnings as errors (CI)" OFF)
option(EVASION_FUZZ "Build the libFuzzer targets in fuzz/ (clang; scripts/fuzz.sh)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

execute_process(COMMAND git rev-parse --short HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE EVASION_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET)
if(NOT EVASION_GIT_REVISION)
  set(EVASION_GIT_REVISION "unknown")
endif()
if(DEFINED ENV{EVASION_GIT_REVISION})
  set(EVASION_GIT_REVISION "$ENV{EVASION_GIT_REVISION}")
endif()

find_package(absl CONFIG REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

# Warnings for our own targets only.
add_library(evasion_warnings INTERFACE)
target_compile_options(evasion_warnings INTERFACE -Wall -Wextra)
if(EVASION_WERROR)
  target_compile_options(evasion_warnings INTERFACE -Werror)
endif()
if(EVASION_SANITIZE)
  # -O1 -g1 come after the build type's -O2 -g and win: -O1 is what the sanitizers'
  # documentation suggests, and line tables (-g1) are all their reports use for file:line.
  # Measured on three TUs under ASan + UBSan: 38 % less compile time (api/handlers_test.cc
  # 34.2 s -> 21.1 s of CPU), the largest stage of an uncached CI run.
  add_compile_options(-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 documents that -fsanitize=address makes -Wmaybe-uninitialized report false
    # positives; under -Werror they stopped CI inside libstdc++'s <regex> (web_assets_test).
    # The normal build keeps the warning.
    target_compile_options(evasion_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

if(EVASION_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EVASION_FUZZ=ON needs clang (CXX=clang++-14; scripts/fuzz.sh)")
  endif()
  # Coverage for libFuzzer and ASan + UBSan on all of our code; Debian's libraries stay
  # uninstrumented (vptr checks would misfire on their types).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(EVASION_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # evasion_test(NAME SOURCE LIBS...): one executable per test file, registered with ctest.
  function(evasion_test name source)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gmock GTest::gtest_main evasion_warnings)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endfunction()
endif()

add_subdirectory(core)
add_subdirectory(proto)
add_subdirectory(api)
add_subdirectory(client)
add_subdirectory(server)
add_subdirectory(fuzz)
if(EVASION_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(clients/python)  # the Python package's tests (clients/python/README.md)
endif()
if(EVASION_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
