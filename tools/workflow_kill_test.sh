#!/usr/bin/env bash
# Resume after kill -9: runs a workflow once uninterrupted for reference, then
# N times from scratch, each killed (SIGKILL) at a random moment of the run and
# followed by one `aeroid run` to finish it; each final set of artifacts must
# equal the reference byte for byte, with no temporary file left. Prints, per
# trial, when the kill landed and in which unit, and what the resuming run did.
# Every third kill is aimed at the first second, where the ingest writes one
# artifact per file; the others fall anywhere in the run.
#   tools/workflow_kill_test.sh [WORKFLOW [N [AEROID]]]
#   tools/workflow_kill_test.sh workflows/demo.toml 20 build/stages/aeroid
# The workflow's raw archive must exist (workflows/demo.sh writes the demo's);
# only what `aeroid run` writes is removed between trials (the maneuvers,
# artifacts, report and the run's records), never the archive.
set -euo pipefail
workflow=${1:-workflows/demo.toml}
trials=${2:-20}
aeroid=${3:-build/stages/aeroid}
record=$("$aeroid" run "$workflow" --list | awk -F'\t' 'NR == 1 { print $3 }')
out=${record%%/.aeroid-run/*}
ref=$(mktemp -d)
trap 'rm -rf "$ref"' EXIT

clear_outputs() {
  rm -rf "$out/.aeroid-run" "$out/maneuvers" "$out/report" "$out/run-record.toml"
  rm -f "$out"/*.h5
}
snapshot() {  # every file the run wrote, less its bookkeeping, with its SHA-256
  (cd "$out" && find . -type f ! -path './.aeroid-run/*' ! -name run-record.toml ! -path './aeroid-archive/index*' \
     ! -path './archive/*' -print0 | sort -z | xargs -0 sha256sum)
}

clear_outputs
start=$(date +%s.%N)
"$aeroid" run "$workflow" > "$ref/reference.log" 2>&1
end=$(date +%s.%N)
span=$(echo "$end - $start" | bc)
snapshot > "$ref/reference.sha"
echo "reference run: $(echo "scale=1; $span / 1" | bc) s, $(wc -l < "$ref/reference.sha") files"

failed=0
for ((i = 1; i <= trials; i++)); do
  clear_outputs
  # Every third kill lands in the first second (the per-file ingest and its
  # write-outs), the others anywhere in the run.
  window=$span
  ((i % 3 == 0)) && window=$(echo "if ($span < 1) $span else 1" | bc)
  delay=$(echo "scale=2; $window * $((RANDOM * 32768 + RANDOM)) / 1073741824" | bc)
  "$aeroid" run "$workflow" > "$ref/killed.log" 2>&1 &
  pid=$!
  sleep "$delay"
  if kill -9 "$pid" 2>/dev/null; then landed="killed"; else landed="finished before the kill"; fi
  wait "$pid" 2>/dev/null || true
  unit=$({ grep -E '^\[..:..:..\] [a-z]+(/[^:]*)?: (running|ran)' "$ref/killed.log" || true; } |
         tail -1 | sed -E 's/^\[[^]]*\] ([^:]*):.*/\1/')
  temps=$(find "$out" -name '.*.tmp.*' | wc -l)
  "$aeroid" run "$workflow" > "$ref/resume.log" 2>&1 || true
  summary=$(grep "^aeroid run:" "$ref/resume.log" | sed -n 1p)
  left=$(find "$out" -name '.*.tmp.*' | wc -l)
  if snapshot | cmp -s - "$ref/reference.sha" && [ "$left" = 0 ]; then verdict=same; else
    verdict=DIFFERENT; failed=$((failed + 1)); snapshot | diff - "$ref/reference.sha" | head -5 || true
  fi
  printf 'trial %2d: kill at %6.2f s (%s, last unit %s, %s temporaries left) -> %s; %s\n' \
    "$i" "$delay" "$landed" "${unit:-none}" "$temps" "$summary" "$verdict"
done
echo "$((trials - failed)) of $trials trials ended with the reference bytes and no temporaries"
[ "$failed" = 0 ]
