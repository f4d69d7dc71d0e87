#!/usr/bin/env bash
# Builds the libFuzzer targets of the readers (fuzz/, clang with ASan + UBSan)
# and runs each in turn, at low priority, for a fixed time. Prints one line per
# target and exits 1 if any target found a crash, hang, leak, out-of-memory or
# sanitizer report (the input is kept under <build>/crashes/<target>/).
#   tools/fuzz.sh                       # short run: 5 s per target (after the build)
#   tools/fuzz.sh --seconds 600         # the long run of BENCHMARKS.md "Fuzzing"
#   tools/fuzz.sh --seconds 600 --shared   # also seeds from ../shared's real files
#   tools/fuzz.sh --targets "mat artifact" --seconds 60
#   tools/fuzz.sh --targets mat --seconds 300 --keep-going   # go on after a finding
#   tools/fuzz.sh --build-only
# The seed corpus (fuzz/corpus/<target>, in the repo) is only read; what the
# fuzzer adds goes to <build>/corpus/<target>, kept between runs. --shared
# copies small real files (first lines of the text files, .mat files under
# 300 KB, the F-16 DAVE-ML) into <build>/corpus-shared/<target>, outside the
# repo. To replay one input: <build>/fuzz/aeroid_fuzz_<target> FILE
#   AEROID_FUZZ_BUILD_DIR  build folder (default: build-fuzz)
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=5
build_only=0
shared=0
keep_going=()
all_targets="delimited mat channel_map workflow daveml artifact"
targets=$all_targets
while (($#)); do
  case "$1" in
    --seconds) seconds=$2; shift 2 ;;
    --targets) targets=$2; shift 2 ;;
    --shared) shared=1; shift ;;
    --build-only) build_only=1; shift ;;
    # libFuzzer's fork mode: a finding is saved and the run goes on (to look
    # past a known finding in a library underneath, fuzz/README.md).
    --keep-going) keep_going=(-fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1); shift ;;
    *) echo "tools/fuzz.sh: unknown argument '$1' (see the comment at its top)" >&2; exit 2 ;;
  esac
done
build=${AEROID_FUZZ_BUILD_DIR:-build-fuzz}

if ! command -v clang++ >/dev/null 2>&1; then
  echo "tools/fuzz.sh: clang++ not found; run tools/setup-debian.sh --fuzz (as root)" >&2
  exit 1
fi

# Debug with -O1: AEROID_DCHECK and Eigen's index checks stay on, and the
# build is faster than -O3; line tables for readable stacks.
build_start=$(date +%s)
CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_C_FLAGS_DEBUG="-O1 -gline-tables-only" -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" \
  -DAEROID_FUZZ=ON -DAEROID_BUILD_TESTS=OFF -DAEROID_BUILD_BENCHMARKS=OFF >/dev/null
fuzzers=()
for t in $targets; do fuzzers+=("aeroid_fuzz_$t"); done
if ! cmake --build "$build" -j2 --target "${fuzzers[@]}" >"$build/fuzz-build.log" 2>&1; then
  tail -30 "$build/fuzz-build.log"
  echo "tools/fuzz.sh: the build failed; the whole log is $build/fuzz-build.log" >&2
  exit 1
fi
echo "tools/fuzz.sh: built ${fuzzers[*]} in $build/ in $(($(date +%s) - build_start)) s"
((build_only)) && exit 0

if ((shared)); then
  src=../shared/data
  if [[ ! -d $src ]]; then
    echo "tools/fuzz.sh: --shared: $src is absent; running with the repo's seeds only"
  else
    out=$build/corpus-shared
    mkdir -p "$out"/{delimited,mat,daveml}
    for f in "$src"/flight/*/*.asc "$src"/flight/*/*.txt "$src"/flight/*/*.csv; do
      [[ -f $f ]] && head -n 40 "$f" > "$out/delimited/$(basename "$f")"
    done
    find "$src/flight" -name '*.mat' -size -300k -exec cp {} "$out/mat/" \;
    cp "$src"/daveml/*.dml "$out/daveml/" 2>/dev/null || true
  fi
fi

# allocator_may_return_null: an impossible size (libhdf5 asking for 5 EB
# from a damaged header) fails as malloc fails outside ASan, so the reader's
# handling of it is what is tested; libFuzzer's -malloc_limit_mb still
# reports any allocation over 1 GB.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1:allocator_may_return_null=1:${ASAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:${LSAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
failed=0
for t in $targets; do
  work=$build/corpus/$t
  crashes=$build/crashes/$t
  log=$build/fuzz-$t.log
  mkdir -p "$work" "$crashes"
  seeds=(fuzz/corpus/"$t")
  [[ -d $build/corpus-shared/$t ]] && ((shared)) && seeds+=("$build/corpus-shared/$t")
  before=$(find "$crashes" -type f | wc -l)
  start=$(date +%s)
  rc=0
  # -timeout: a hang is an input taking over 10 s; -rss_limit_mb and
  # -malloc_limit_mb: an allocation driven by a size in the file is a finding.
  nice -n 19 "$build/fuzz/aeroid_fuzz_$t" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -malloc_limit_mb=1024 -max_len=16384 -print_final_stats=1 \
    -artifact_prefix="$crashes/" "${keep_going[@]}" "$work" "${seeds[@]}" >"$log" 2>&1 || rc=$?
  elapsed=$(($(date +%s) - start))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  # fork mode (--keep-going) prints no final stats: its last "#N:" line.
  [[ -z $runs ]] && runs=$(sed -n 's/^#\([0-9]*\): cov:.*/\1/p' "$log" | tail -1)
  found=$(($(find "$crashes" -type f | wc -l) - before))
  corpus_size=$(find "$work" -type f | wc -l)
  if ((rc != 0 || found > 0)); then
    failed=1
    echo "fuzz $t: FAILED after ${elapsed} s, ${runs:-?} runs (exit $rc, ${found} input(s) in $crashes/): see $log"
    grep -m3 -E 'ERROR: |SUMMARY: |runtime error' "$log" | sed 's/^/  /' || true
  else
    echo "fuzz $t: ${runs:-?} runs in ${elapsed} s, corpus ${corpus_size} inputs, crashes: 0"
  fi
done
exit $failed
