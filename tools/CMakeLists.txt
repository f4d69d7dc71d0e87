# Benchmark executables: each prints its figures (see BENCHMARKS.md). They are
# built with the project but never run as tests.
add_executable(artifact_benchmark artifact_benchmark.cc)
target_link_libraries(artifact_benchmark PRIVATE aeroid_io)
