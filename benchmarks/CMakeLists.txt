# Google Benchmark programs and the service load generator.
