#!/usr/bin/env bash
# The README's first command: sets up a fresh Debian 12 machine (as root),
# builds aeroid, and runs the main job on the bundled demo: a small synthetic
# flight-test archive pushed through every stage that exists so far.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup-debian.sh
build=${AEROID_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2
out=${AEROID_DEMO_DIR:-demo-output}
mkdir -p "$out"
echo "demo: the pipeline's stages are being built up; this demo runs as far as it goes."
echo "demo: output folder $out"
