#!/bin/bash
# The diagnosis's measured cases (docs/diagnosis.md, results): the 2D blind check, the
# thesis's 2D table (against the CORSim parameters and against the calibrated point),
# the 3D blind check on the slice and the LIGGGHTS cases against its library.
# Outputs under studies/diagnosis/out/ (not kept in git). About 5 h on 2 cores:
# - the 2D blind check about 65 min (its 387-run library 31 min, 16 long runs 7 min, 36 labs
#   17 min, the diagnoses 8 min); seeds 3 and 2 on its library about 8 min each, seed 5
#   (fresh, its 36 labs made too) about 25 min;
# - the calibrated point's 181-run library 40 min;
# - the 3D blind check about 2 h 20 min (136-run library 65 min, 6 long runs of 63 s
#   8 min, 30 labs of 63 s 42 min, the diagnoses with two confirmation runs each 22 min);
# - the four LIGGGHTS labs of 63 s about 20 min (LIGGGHTS alone about 4 min a case);
# - the full lab-3d's five cases about 2 h shared with the jobs above (63-run library,
#   86 s a run at its quietest, 195 s on average), about 1 h alone.
set -euo pipefail
cd "$(dirname "$0")/../.."
M="${MILLSIM:-build/millsim}"
O=studies/diagnosis/out
mkdir -p "$O"
# The fresh draw of 2026-12-24 (seed 3: cases that never informed the method), then
# seed 2's cases (the draw of 2026-12-22) on its library. Seed 1's cases are the ones
# the method was developed on (docs/diagnosis.md). The docs' rows without r_outer_m, or
# without the regime-outlier rules, came from earlier builds (git log diagnose/).
# Since 2026-12-24 (night) the measurands hold the carried fraction, the disk's rocking and
# the gyro's bias against the accelerometers: a fresh draw (seed 4) builds the library,
# and seed 3's and seed 2's cases are diagnosed on it (their lab folders exported again
# from their lab runs, so meta.toml carries the accelerometers' offsets).
"$M" diagnose-blind --scene scenes/lab-2d-generated.toml --cases 36 --seed 4 --p-none 0.2 --lab-duration 300 \
    --out "$O/blind2d-s4" -j2 --confirm-seeds 2
# Seed 5 (2026-12-25) is the draw that informed nothing: diagnosed on that library as it was.
for s in 3 2 5; do
  rm -rf "$O/blind2d-s$s"/cases/*/lab
  "$M" diagnose-blind --scene scenes/lab-2d-generated.toml --cases 36 --seed $s --p-none 0.2 --lab-duration 300 \
      --out "$O/blind2d-s$s" --library "$O/blind2d-s4/library" -j2 --confirm-seeds 2
done
"$M" diagnose data/thesis/thesis-data.json#in_situ_2d --scene scenes/lab-2d-generated.toml \
    --library "$O/blind2d-s4/library" --out "$O/thesis2d" -j2
"$M" diagnose data/thesis/thesis-data.json#in_situ_2d --scene scenes/lab-2d-generated.toml \
    --effects scenes/effects-lab-2d-calibrated.toml --library "$O/lib-cal" --out "$O/thesis2d-cal" -j2
export MILLSIM="$M"
# 63 s labs (five 12 s pieces) on a fresh draw, the library of 136 runs and six 63 s
# long runs that scenes/effects-lab-3d-slice.toml now asks for (about 2 h 20 min).
"$M" diagnose-blind --scene scenes/lab-3d-slice.toml --cases 30 --seed 2 --p-none 0.2 --lab-duration 63 \
    --out "$O/blind3d" -j2 --confirm-seeds 2
# The LIGGGHTS cases at the 63 s labs' length: 66 s driven, five of the library's 12 s
# windows from t = 3 s, against the library above.
export DRIVEN=66
bash bench/peers/liggghts/lab_case.sh scenes/lab-3d-slice.toml "$O/lg66-roll" "$O/lab-lg66-roll" rolling 0.02
bash bench/peers/liggghts/lab_case.sh scenes/lab-3d-slice.toml "$O/lg66-wall" "$O/lab-lg66-wall" endwall 0.1
bash bench/peers/liggghts/lab_case.sh scenes/lab-3d-slice.toml "$O/lg66-speed" "$O/lab-lg66-speed" speed 66
bash bench/peers/liggghts/lab_case.sh scenes/lab-3d-slice.toml "$O/lg66-base" "$O/lab-lg66-base" base
for c in roll wall speed base; do
  "$M" diagnose "$O/lab-lg66-$c" --scene scenes/lab-3d-slice.toml --library "$O/blind3d/library" --out "$O/diag-lg66-$c" -j2 \
      --confirm-seeds 2
done
# The full lab-3d (1,476 balls): five cases on a smaller library of its own.
"$M" diagnose-blind --scene scenes/lab-3d.toml --effects scenes/effects-lab-3d-full.toml --cases 5 --seed 1 --p-none 0.2 \
    --lab-duration 27 --out "$O/blind3d-full" -j2 --confirm-seeds 1
/usr/bin/python3 studies/diagnosis/summarize.py "$O/blind2d-s4" "$O/blind2d-s3" "$O/blind2d-s2" "$O/blind3d" "$O/blind3d-full"
