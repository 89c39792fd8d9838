# Google Benchmark programs and the service load generator (docs/benchmarks.md).
find_package(benchmark REQUIRED)

add_executable(evasion-core-bench core_bench.cc)
target_link_libraries(evasion-core-bench PRIVATE evasion_core benchmark::benchmark
  evasion_warnings)
# BM_TourReverse* measure the core's internal tours (core/src/tour/two_level_tour.h).
target_include_directories(evasion-core-bench PRIVATE ${CMAKE_SOURCE_DIR}/core/src)

# The request boundary's JSON reader against protobuf's parser.
add_executable(evasion-json-bench json_bench.cc)
target_link_libraries(evasion-json-bench PRIVATE evasion_api evasion_proto benchmark::benchmark
  evasion_warnings)

# Closed-loop gRPC load against a running evasion-server on loopback.
add_executable(evasion-loadgen loadgen.cc)
target_link_libraries(evasion-loadgen PRIVATE evasion_api evasion_proto gRPC::grpc++ CLI11::CLI11
  Threads::Threads evasion_warnings)

# Functional smoke tests of both programs (they assert behaviour, never timing).
if(EVASION_BUILD_TESTS)
  add_test(NAME benchmarks.core_smoke
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh core $<TARGET_FILE_DIR:evasion-core-bench>)
  add_test(NAME benchmarks.loadgen_smoke
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh loadgen $<TARGET_FILE_DIR:evasion-loadgen>)
  add_test(NAME benchmarks.json_smoke
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh json $<TARGET_FILE_DIR:evasion-json-bench>)
  set_tests_properties(benchmarks.core_smoke benchmarks.loadgen_smoke benchmarks.json_smoke
    PROPERTIES TIMEOUT 120)
endif()
