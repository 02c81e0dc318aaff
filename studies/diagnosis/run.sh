#!/bin/bash
# The diagnosis's measured cases (docs/diagnosis.md, results): the 2D blind check, the
# thesis's 2D table (against the CORSim parameters and against the calibrated point),
# the LIGGGHTS cases on the 3D slice and a small 3D blind check.
# Outputs under studies/diagnosis/out/ (not kept in git). About 2 h 45 on 2 cores (the 2D blind check alone 1 h:
# its 324-run library 30 min, 16 long runs 6.5 min, 36 labs 15 min, the diagnoses 8 min).
set -euo pipefail
cd "$(dirname "$0")/../.."
M="${MILLSIM:-build/millsim}"
O=studies/diagnosis/out
mkdir -p "$O"
"$M" diagnose-blind --scene scenes/lab-2d-generated.toml --cases 36 --seed 1 --p-none 0.2 --lab-duration 300 \
    --out "$O/blind2d" -j2 --confirm-seeds 2
"$M" diagnose data/thesis/thesis-data.json#in_situ_2d --scene scenes/lab-2d-generated.toml \
    --library "$O/blind2d/library" --out "$O/thesis2d" -j2
"$M" diagnose data/thesis/thesis-data.json#in_situ_2d --scene scenes/lab-2d-generated.toml \
    --effects scenes/effects-lab-2d-calibrated.toml --library "$O/lib-cal" --out "$O/thesis2d-cal" -j2
export MILLSIM="$M"
bash bench/peers/liggghts/lab_case.sh scenes/lab-3d-slice.toml "$O/lg-roll" "$O/lab-lg-roll" rolling 0.02
bash bench/peers/liggghts/lab_case.sh scenes/lab-3d-slice.toml "$O/lg-wall" "$O/lab-lg-wall" endwall 0.1
bash bench/peers/liggghts/lab_case.sh scenes/lab-3d-slice.toml "$O/lg-speed" "$O/lab-lg-speed" speed 66
for c in roll wall speed; do
  "$M" diagnose "$O/lab-lg-$c" --scene scenes/lab-3d-slice.toml --library "$O/lib3d" --out "$O/diag-lg-$c" -j2 --confirm-seeds 2
done
"$M" diagnose-blind --scene scenes/lab-3d-slice.toml --library "$O/lib3d" --cases 4 --seed 1 --out "$O/blind3d" -j2 --confirm-seeds 2
/usr/bin/python3 studies/diagnosis/summarize.py "$O/blind2d" "$O/blind3d"
