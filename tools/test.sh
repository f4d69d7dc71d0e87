#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (as root), builds aeroid and runs the whole
# test suite, printing ctest's summary. This is the README's test command and
# exactly what .ci/run runs.
#   AEROID_BUILD_DIR  build folder (default: build)
#   AEROID_SANITIZE=1 build and test with AddressSanitizer + UBSan instead
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup-debian.sh
build=${AEROID_BUILD_DIR:-build}
sanitize=OFF
if [[ "${AEROID_SANITIZE:-0}" == "1" ]]; then sanitize=ON; build=${AEROID_BUILD_DIR:-build-sanitize}; fi
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DAEROID_SANITIZE=$sanitize
cmake --build "$build" -j2
cd "$build"
ctest -j2 --output-on-failure --timeout 600
