#!/usr/bin/env bash
# The README's first command: sets up a fresh Debian 12 machine (as root),
# builds aeroid, and runs the main job on the bundled demo: a synthetic F-16
# flight-test archive with a known truth (workflows/simulate/f16_demo.toml),
# then the whole identification as one workflow, workflows/demo.toml:
#   1. aeroid simulate    raw CSV archive + channel map + manifest + truth
#   2. aeroid run workflows/demo.toml, which runs, skipping what is up to date:
#      ingest     one maneuver artifact per file
#      kinematic  instrument calibration (biases, scale factors)
#      structure  which knots of workflows/simulate/f16_demo_structure.toml
#                 the data identify (best subsets per equation, BIC)
#      estimate   tau-scheduled filter-error estimation of the selected
#                 increment parameters, from zero, on the first 15 maneuvers
#      recalibrate the kinematic stage again with the estimate's air-data
#                 delays held (the archive is turbulent: the kinematic mode
#                 takes the air data for late there, the estimate does not)
#      restructure, reestimate  the structure and the estimate again on it
#      validate   output-error simulation of all 30 maneuvers (15 held out)
#                 with the a priori and the identified model: fit statistics
#                 (validation.h5) and an HTML report
# The archive is simulated first, outside the workflow: a workflow describes
# an archive, as a real one would be, and the simulation is deterministic, so
# rerunning the demo rewrites the same bytes and `aeroid run` then finds
# everything up to date. It ends by grading the calibration and the estimates
# against archive/truth/ (aeroid grade): each error in units of its
# coloured-residual bound.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup-debian.sh
build=${AEROID_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target aeroid
out=demo-output   # the output folder of workflows/demo.toml
bin="$build/stages"
mkdir -p "$out"

echo "== 1/2 simulate: the synthetic archive"
"$bin/aeroid" simulate --config workflows/simulate/f16_demo.toml --output "$out/archive"

echo "== 2/2 aeroid run workflows/demo.toml: ingest, kinematic, structure, estimate, recalibrate, restructure, reestimate, validate"
"$bin/aeroid" run workflows/demo.toml || echo "demo: aeroid run reported problems (see above)"
validated=0
[ -f "$out/report/index.html" ] && validated=1
echo
echo "== the identified values against the archive's truth (each error in units of its bound)"
grade=()
[ -f "$out/calibration.h5" ] && grade+=(--calibration "$out/calibration.h5")
[ -f "$out/model.h5" ] && grade+=(--model "$out/model.h5")
((${#grade[@]})) && "$bin/aeroid" grade --truth "$out/archive/truth" "${grade[@]}"
if [ -f "$out/model.h5" ]; then
  echo
  echo "== trim at the estimated flight condition (Mach 0.35, 8000 ft): identified model against the truth aircraft"
  "$bin/aeroid" model trim --model "$out/model.h5" --truth "$out/archive/truth" \
    --mach 0.35 --pressure-altitude-ft 8000 || echo "demo: the trim did not converge (see above)"
fi

if [ -f "$out/model.h5" ]; then
  echo
  echo "== the model archive (workflows/demo.toml [archive]): every version registered there, this run's last"
  "$bin/aeroid" models list --archive "$out/aeroid-archive" ||
    echo "demo: the model archive could not be listed (see above)"
fi

echo
echo "demo: done. Archive in $out/archive (truth in $out/archive/truth), maneuver"
echo "artifacts in $out/maneuvers, calibration in $out/calibration.h5 (the first pass's in calibration_first.h5), structure in"
echo "$out/structure.h5, model in $out/model.h5, validation in $out/validation.h5;"
echo "model versions in $out/aeroid-archive (aeroid models show --archive $out/aeroid-archive ID)."
if [ "$validated" = 1 ]; then
  echo "demo: the validation report is $out/report/index.html; open it in a browser:"
  echo "  file://$(cd "$out/report" && pwd)/index.html"
fi
