# Google Benchmark programs and the service load generator (docs/benchmarks.md).
find_package(benchmark REQUIRED)

add_executable(evasion-core-bench core_bench.cc)
target_link_libraries(evasion-core-bench PRIVATE evasion_core benchmark::benchmark
  evasion_warnings)

# Closed-loop gRPC load against a running evasion-server on loopback.
add_executable(evasion-loadgen loadgen.cc)
target_link_libraries(evasion-loadgen PRIVATE evasion_proto gRPC::grpc++ CLI11::CLI11
  Threads::Threads evasion_warnings)
