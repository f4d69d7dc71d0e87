#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (as root), builds aeroid and runs the whole
# test suite, printing ctest's summary. This is the README's test command and
# exactly what .ci/run runs.
#   AEROID_BUILD_DIR  build folder (default: build)
#   AEROID_SANITIZE=1 build and test with AddressSanitizer + UBSan instead
#   AEROID_SANITIZE=thread  build with ThreadSanitizer and run only the tests
#                     of the parallel code (TBB loops, parallel stages, HDF5
#                     writes from many threads); slow, so not the whole suite
#   AEROID_FUZZ_SECONDS=N  after ctest, also build the libFuzzer targets with
#                     clang (build-fuzz/) and fuzz each reader for N seconds
#                     (tools/fuzz.sh). Off by default: the clang build of the
#                     whole library takes over 4 min on 2 cores. Without it the
#                     suite still replays every seed and past crash of
#                     fuzz/corpus through each fuzz target (ctest FuzzCorpus.*).
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -n "${AEROID_FUZZ_SECONDS:-}" ]]; then tools/setup-debian.sh --fuzz; else tools/setup-debian.sh; fi
build=${AEROID_BUILD_DIR:-build}
sanitize=OFF
sanitize_thread=OFF
targets=()
tests=()
timeout=600
case "${AEROID_SANITIZE:-0}" in
  1) sanitize=ON; build=${AEROID_BUILD_DIR:-build-sanitize} ;;
  thread)
    sanitize_thread=ON
    build=${AEROID_BUILD_DIR:-build-tsan}
    targets=(--target aeroid_core_test aeroid_artifact_test aeroid_ingest_stage_test
             aeroid_kinematic_stage_test aeroid_estimate_stage_test aeroid_simulate_test
             aeroid_reproducible_test aeroid_subset_test)
    tests=(-R '^(Parallel|Artifact|PublishBatch|IngestStage|KinematicStage|Estimate|SimulateTest|Reproducible|FindBestSubsets|Subset[A-Za-z]*)\.'
           -E '^FindBestSubsets\.UnderATimeBudget')  # a wall-clock bound TSan's slowdown breaks
    # Under TSan the turbulent kinematic fit and the every-stage byte test
    # take over 10 min each on 2 shared cores (no race reported in that time).
    timeout=3600
    # TBB's own synchronisation is not instrumented (tools/tsan.supp).
    export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tools/tsan.supp ${TSAN_OPTIONS:-}"
    ;;
esac
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DAEROID_SANITIZE=$sanitize \
  -DAEROID_SANITIZE_THREAD=$sanitize_thread
cmake --build "$build" -j2 "${targets[@]}"
(cd "$build" && ctest -j2 --output-on-failure --timeout "$timeout" "${tests[@]}")
if [[ -n "${AEROID_FUZZ_SECONDS:-}" ]]; then
  tools/fuzz.sh --seconds "$AEROID_FUZZ_SECONDS"
fi
