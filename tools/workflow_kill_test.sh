#!/usr/bin/env bash
# Resume after kill -9: runs a workflow once uninterrupted for reference, then
# N times from scratch, each killed (SIGKILL) at a random moment of the run and
# followed by one `aeroid run` to finish it; each final set of artifacts must
# equal the reference byte for byte, with no temporary file left. The moments
# are drawn from the reference run's own timeline (its run-record.toml: when
# each unit started, start_s, and its seconds): trial i aims at the
# stages in turn (ingest, kinematic, structure, estimate, validate, ingest,
# ...), uniformly within that stage's window, so that the short per-file
# ingest gets its share of kills. Prints, per trial, the stage aimed at, when
# the kill landed, the last unit the killed run's log names, and what the
# resuming run did; at the end, how many kills were aimed at and landed in
# each stage.
#   tools/workflow_kill_test.sh [WORKFLOW [N [AEROID]]]
#   tools/workflow_kill_test.sh workflows/demo.toml 20 build/stages/aeroid
# The workflow's raw archive must exist (workflows/demo.sh writes the demo's);
# only what `aeroid run` writes is removed between trials (the maneuvers,
# validation parts, artifacts, report and the run's records), never the
# archive. Needs python3 (3.11: tomllib) to read the run record.
set -euo pipefail
workflow=${1:-workflows/demo.toml}
trials=${2:-20}
aeroid=${3:-build/stages/aeroid}
record=$("$aeroid" run "$workflow" --list | awk -F'\t' 'NR == 1 { print $3 }')
out=${record%%/.aeroid-run/*}
ref=$(mktemp -d)
trap 'rm -rf "$ref"' EXIT

clear_outputs() {
  rm -rf "$out/.aeroid-run" "$out/maneuvers" "$out/validation-parts" "$out/report" \
    "$out/run-record.toml"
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
# Each stage's window [from, to) in seconds from the launch, from the run record.
python3 - "$out/run-record.toml" "$span" > "$ref/timeline" <<'PY'
import sys, tomllib
record = tomllib.load(open(sys.argv[1], "rb"))
units = record["unit"]
windows = {}
if all("start_s" in u for u in units):  # when each unit started, from the run's start
    launch = max(0.0, float(sys.argv[2]) - record["seconds"])  # process start to the run's
    for u in units:
        stage = u["unit"].split("/")[0]
        begin = launch + u["start_s"]
        start, end = windows.get(stage, (begin, begin))
        windows[stage] = (min(start, begin), max(end, begin + u["seconds"]))
else:  # an older record: the units laid end to end after the start-up
    t = max(0.0, float(sys.argv[2]) - sum(u["seconds"] for u in units))
    for u in units:
        stage = u["unit"].split("/")[0]
        start, _ = windows.get(stage, (t, t))
        windows[stage] = (start, t + u["seconds"])
        t += u["seconds"]
for stage in ("ingest", "kinematic", "structure", "estimate", "validate"):
    if stage in windows:
        print(stage, "%.3f" % windows[stage][0], "%.3f" % windows[stage][1])
PY
mapfile -t windows < "$ref/timeline"
printf 'stage windows (s from launch):'; printf ' %s' "${windows[@]/ /:}"; echo
declare -A aimed landed

failed=0
for ((i = 1; i <= trials; i++)); do
  clear_outputs
  read -r stage from to <<< "${windows[$(((i - 1) % ${#windows[@]}))]}"
  delay=$(echo "scale=3; $from + ($to - $from) * $((RANDOM * 32768 + RANDOM)) / 1073741824" | bc)
  aimed[$stage]=$((${aimed[$stage]:-0} + 1))
  "$aeroid" run "$workflow" > "$ref/killed.log" 2>&1 &
  pid=$!
  sleep "$delay"
  if kill -9 "$pid" 2>/dev/null; then landed="killed"; else landed="finished before the kill"; fi
  wait "$pid" 2>/dev/null || true
  # The last unit the killed run's log names: a stage unit logs "running"
  # when it starts, a per-file unit (ingest/..., validate/...) "ran" when done.
  unit=$({ grep -E '^\[..:..:..\] [a-z]+(/[^:]*)?: (running|ran)' "$ref/killed.log" || true; } |
         tail -1 | sed -E 's/^\[[^]]*\] ([^:]*):.*/\1/')
  in=${unit%%/*}
  [ "$landed" = killed ] || in=finished
  landed[${in:-start-up}]=$((${landed[${in:-start-up}]:-0} + 1))
  temps=$(find "$out" -name '.*.tmp.*' | wc -l)
  "$aeroid" run "$workflow" > "$ref/resume.log" 2>&1 || true
  summary=$(grep "^aeroid run:" "$ref/resume.log" | sed -n 1p)
  left=$(find "$out" -name '.*.tmp.*' | wc -l)
  if snapshot | cmp -s - "$ref/reference.sha" && [ "$left" = 0 ]; then verdict=same; else
    verdict=DIFFERENT; failed=$((failed + 1)); snapshot | diff - "$ref/reference.sha" | head -5 || true
  fi
  printf 'trial %2d: aimed at %-9s kill at %6.2f s (%s, last unit %s, %s temporaries left) -> %s; %s\n' \
    "$i" "$stage" "$delay" "$landed" "${unit:-none}" "$temps" "$summary" "$verdict"
done
printf 'kills aimed at:'; for k in "${!aimed[@]}"; do printf ' %s %s' "$k" "${aimed[$k]}"; done; echo
printf 'landed after the last unit logged of (start-up = before any):'
for k in "${!landed[@]}"; do printf ' %s %s' "$k" "${landed[$k]}"; done; echo
echo "$((trials - failed)) of $trials trials ended with the reference bytes and no temporaries"
[ "$failed" = 0 ]
