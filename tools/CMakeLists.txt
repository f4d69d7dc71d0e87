# Benchmark executables: each prints its figures (see BENCHMARKS.md). They are
# built with the project but never run as tests.
