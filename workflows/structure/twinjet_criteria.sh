#!/bin/bash
# The criteria table at the top of workflows/structure/twinjet.toml: the
# twin-jet archive (workflows/simulate/twinjet.toml, 12 maneuvers) at three
# turbulence levels and two seeds, each through aeroid simulate, ingest,
# kinematic (workflows/kinematic/twinjet.toml) and aeroid-structure with
# workflows/structure/twinjet.toml; every criterion's selection is read from
# the size tables (--tables) and compared with the truth increment.
#   bash workflows/structure/twinjet_criteria.sh [OUT] [extra aeroid-structure options]
# From the checkout, after building aeroid, aeroid-ingest, aeroid-kinematic
# and aeroid-structure. OUT (default /tmp/twinjet-criteria) holds the runs;
# SEEDS="3 4 5 6" (the default) sets the archives' seeds, TURBS="calm demo
# strong" (the default) the turbulence levels.
set -euo pipefail
SRC=$(cd "$(dirname "$0")/../.." && pwd)
B=$SRC/build/stages
OUT=${1:-/tmp/twinjet-criteria}
shift || true
mkdir -p "$OUT"
runs=()
for seed in ${SEEDS:-3 4 5 6}; do
  for turb in ${TURBS:-calm demo strong}; do
    d=$OUT/$turb-s$seed
    runs+=("$d/structure.txt")
    if [ ! -f "$d/cal.h5" ]; then
      rm -rf "$d" && mkdir -p "$d"
      case $turb in
        calm) t='enabled = false' ;;
        demo) t=$'enabled = true\nsigma_high = 0.8\nwind_speed_20ft = 5.0' ;;
        strong) t=$'enabled = true\nsigma_high = 2.0\nwind_speed_20ft = 10.0' ;;
      esac
      sed -e "s|^seed = .*|seed = $seed|" \
          -e "s|\"../aircraft/twinjet.toml\"|\"$SRC/workflows/aircraft/twinjet.toml\"|" \
          -e "s|\"twinjet_truth_increment.toml\"|\"$SRC/workflows/simulate/twinjet_truth_increment.toml\"|" \
          -e '/^\[turbulence\]/,$d' "$SRC/workflows/simulate/twinjet.toml" > "$d/simulate.toml"
      printf '[turbulence]\n%s\n' "$t" >> "$d/simulate.toml"
      "$B/aeroid" simulate --config "$d/simulate.toml" --output "$d/archive" > "$d/simulate.log" 2>&1
      "$B/aeroid-ingest" --inputs "$d/archive/raw" --channel-map "$d/archive/channel_map.toml" \
          --manifest "$d/archive/manifest.csv" --output "$d/maneuvers" > "$d/ingest.log" 2>&1
      (cd "$SRC" && "$B/aeroid-kinematic" --config workflows/kinematic/twinjet.toml \
          --output "$d/cal.h5" "$d"/maneuvers/*.h5 > "$d/kinematic.log" 2>&1)
    fi
    (cd "$SRC" && "$B/aeroid-structure" --config workflows/structure/twinjet.toml \
        --calibration "$d/cal.h5" --tables "$@" --maneuvers "$d"/maneuvers/*.h5 > "$d/structure.txt" 2>&1)
  done
done
python3 - "$SRC/workflows/simulate/twinjet_truth_increment.toml" "${runs[@]}" <<'PY'
import os, re, sys, tomllib
# The truth: every nonzero knot of the truth increment, named as the candidates are.
truth_toml = tomllib.load(open(sys.argv[1], "rb"))
truth = set()
for term in truth_toml["term"]:
    for k, v in enumerate(term["initial"]):
        if v != 0.0:
            name = f'{term["coefficient"]}.{term["name"]}'
            truth.add(f"{name}[{k}]" if "knots" in term else name)
crits = ["t", "BICe", "BIC", "CV", "PSE", "knee"]
label = {"t": "colored_t", "BICe": "bic_effective", "BIC": "bic", "CV": "cv", "PSE": "pse",
         "knee": "knee"}
runs = sys.argv[2:]
sel, rho = {}, {}
for r in runs:
    s = {c: set() for c in crits}
    for line in open(r):
        m = re.match(r"^CL: .*lag-1 autocorrelation ([0-9.]+)", line)
        if m: rho[r] = m.group(1)
        if not re.match(r"^\s+\d+\s+\d+\s+\S+", line): continue
        terms = re.search(r"\[(.*)\]\s*$", line)
        terms = set(terms.group(1).split()) if terms else set()
        toks = re.sub(r"\[.*\]\s*$", "", line).replace("<== recommended", "").split()
        for c in (toks[11].split(",") if len(toks) > 11 else []):
            if c in s: s[c] |= terms
    sel[r] = s
names = [os.path.basename(os.path.dirname(r)) for r in runs]
print(f"truth: {len(truth)} nonzero: {' '.join(sorted(truth))}")
print("per run: true terms found + spurious terms; rho = the residuals' lag-1 autocorrelation")
print(f"{'run':10s} {'rho':>5s} " + " ".join(f"{label[c]:>13s}" for c in crits))
totals = {c: [0, 0, 0] for c in crits}
for n, r in zip(names, runs):
    cells = []
    for c in crits:
        s = sel[r][c]
        f, sp = len(s & truth), len(s - truth)
        totals[c][0] += f
        totals[c][1] += sp
        totals[c][2] += s == truth
        cells.append(f"{f} +{sp}")
    print(f"{n:10s} {rho.get(r, '?'):>5s} " + " ".join(f"{x:>13s}" for x in cells))
print(f"{'found':16s} " + " ".join(f"{totals[c][0]:>13d}" for c in crits))
print(f"{'spurious':16s} " + " ".join(f"{totals[c][1]:>13d}" for c in crits))
print(f"{'exact':16s} " + " ".join(f"{totals[c][2]:>13d}" for c in crits))
for c in crits:
    for n, r in zip(names, runs):
        miss, extra = truth - sel[r][c], sel[r][c] - truth
        if miss or extra:
            print(f"  {label[c]} {n}: missed {' '.join(sorted(miss)) or '-'}; "
                  f"spurious {' '.join(sorted(extra)) or '-'}")
PY
