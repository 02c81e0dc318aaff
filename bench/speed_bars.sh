#!/bin/bash
# The speed issue's bars in one go (docs/performance.md, Threads and the neighbour list):
#   bench/speed_bars.sh [WORKDIR]
#   1. millsim bench on 1 and 2 threads: lab-2d, lab-3d, 5,000 and 20,000 balls;
#   2. the cost per particle-step at 100,000 balls against 1,500 in the same run
#      (short settling: a 20 m mill of 100,000 balls takes minutes per tenth of a second);
#   3. millsim against LIGGGHTS 3.8 on one core, alternating (peers/liggghts/speed.sh):
#      lab-3d, 5,000 balls, and lab-3d with CAD-style fan end walls.
# MILLSIM = the binary (default build/millsim); BASELINE = an older binary to bench in the
# same run for ratios (optional); REPS = speed.sh repetitions (default 2).
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/.." && pwd)"
WORK="${1:-/tmp/millsim-speed-bars}"
MILLSIM="${MILLSIM:-$ROOT/build/millsim}"
REPS="${REPS:-2}"
mkdir -p "$WORK"
echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(date -u +%FT%TZ)"
if [ -n "${BASELINE:-}" ]; then
    echo "== 0. baseline $BASELINE, one thread"
    "$BASELINE" bench --balls 5000 --steps 1000 --settle 0.4 --no-bullet --json "$WORK/baseline.json"
fi
echo "== 1. threads (the two vCPUs' placement before and after: about 140 ns when they share a"
echo "   last-level cache, about 420 ns when they do not; docs/performance.md, Two placements)"
bash "$HERE/machine/two_threads.sh" --round-trip
"$MILLSIM" bench --threads 1 2 --balls 5000 20000 --steps 1000 --settle 0.4 --no-bullet --json "$WORK/threads.json"
bash "$HERE/machine/two_threads.sh" --round-trip
if [ -n "${BASELINE:-}" ]; then
    echo "== 1b. baseline again (the machine drifts)"
    "$BASELINE" bench --balls 5000 --steps 1000 --settle 0.4 --no-bullet --json "$WORK/baseline2.json"
fi
echo "== 2. 1,500 against 100,000 balls"
"$MILLSIM" bench --no-lab --no-bullet --balls 1500 100000 --steps 300 --settle 0.1 --json "$WORK/large.json"
echo "== 3. against LIGGGHTS, one core each"
MILLSIM="$MILLSIM" THREADS=1 bash "$HERE/peers/liggghts/speed.sh" "$REPS" "$WORK/liggghts" lab3d n5000 lab3dfan
