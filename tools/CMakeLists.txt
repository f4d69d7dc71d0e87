# Benchmark executables: each prints its figures (see BENCHMARKS.md). They are
# built with the project but never run as tests.
add_executable(artifact_benchmark artifact_benchmark.cc)
target_link_libraries(artifact_benchmark PRIVATE aeroid_io)

add_executable(bench_subset bench_subset.cc)
target_link_libraries(bench_subset PRIVATE aeroid_estimation CLI11::CLI11 fmt::fmt)
target_compile_definitions(bench_subset PRIVATE AEROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_increment bench_increment.cc)
target_link_libraries(bench_increment PRIVATE aeroid_model CLI11::CLI11)
target_compile_definitions(bench_increment PRIVATE AEROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_dynamics bench_dynamics.cc)
target_link_libraries(bench_dynamics PRIVATE aeroid_model)
target_compile_definitions(bench_dynamics PRIVATE AEROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_kinematic bench_kinematic.cc)
target_link_libraries(bench_kinematic PRIVATE aeroid_stages CLI11::CLI11)
target_compile_definitions(bench_kinematic PRIVATE AEROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_estimate bench_estimate.cc)
target_link_libraries(bench_estimate PRIVATE aeroid_stages CLI11::CLI11)
target_compile_definitions(bench_estimate PRIVATE AEROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_ingest bench_ingest.cc)
target_link_libraries(bench_ingest PRIVATE aeroid_stages CLI11::CLI11)

add_executable(bench_daveml bench_daveml.cc)
target_link_libraries(bench_daveml PRIVATE aeroid_model)
target_compile_definitions(bench_daveml PRIVATE AEROID_SHARED_DIR="${AEROID_SHARED_DIR}")

add_executable(bench_simulate bench_simulate.cc)
target_link_libraries(bench_simulate PRIVATE aeroid_stages CLI11::CLI11 fmt::fmt)
target_compile_definitions(bench_simulate PRIVATE AEROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_coverage bench_coverage.cc)
target_link_libraries(bench_coverage PRIVATE aeroid_stages CLI11::CLI11 fmt::fmt)
target_compile_definitions(bench_coverage PRIVATE AEROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_pipeline bench_pipeline.cc)
target_link_libraries(bench_pipeline PRIVATE aeroid_stages CLI11::CLI11 fmt::fmt)
target_compile_definitions(bench_pipeline PRIVATE AEROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
