#!/usr/bin/env bash
# The reduced-torque study of docs/reduced-torque.md: five sweeps, their reports and
# the summary table. OUT defaults to studies/reduced-torque/out (git-ignored).
# 2D: 13 runs of 120 s (about 45 s each); 3D: 6 runs of 12 s (about 4 min each).
set -euo pipefail
cd "$(dirname "$0")"
OUT=${OUT:-out}
MILLSIM=${MILLSIM:-../../build/millsim}
for plan in 2d-scaled 2d-constant 2d-epsd 3d-scaled 3d-constant; do
  "$MILLSIM" sweep "$plan.toml" --out "$OUT/$plan" "$@" || [ $? -eq 3 ]
  "$MILLSIM" sweep-report "$OUT/$plan"
done
/usr/bin/python3 summarize.py "$OUT" > "$OUT/summary.md"
cat "$OUT/summary.md"
