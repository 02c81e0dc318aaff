#!/usr/bin/env bash
# Runs per hour of lab-2d 60 s runs under `millsim sweep` with 1 and 2 workers, and the
# overhead of the pool and of MPI over bare `millsim run` + `millsim measure`, all in one
# session so the ratios share the machine's state (docs/performance.md, Sweeps).
# Usage: bench/sweep_overhead.sh [N_RUNS=4] [DURATION=60]; needs an idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-4}
DUR=${2:-60}
M=$PWD/build/millsim
W=$(mktemp -d /tmp/millsim-sweep-bench.XXXX)
trap 'rm -rf "$W"' EXIT
cat > "$W/plan.toml" <<PLAN
scene = "$PWD/scenes/lab-2d.toml"
set = ["simulation.duration=$DUR"]
seeds = $N
[measure]
body = "disk_1"
PLAN
now() { date +%s.%N; }
calc() { awk "BEGIN { print $* }"; }
t0=$(now)
for s in $(seq 1 "$N"); do
  "$M" run scenes/lab-2d.toml --set simulation.duration=$DUR --seed "$s" --out "$W/bare-$s.h5" -q > /dev/null
  "$M" measure "$W/bare-$s.h5" --body disk_1 --json "$W/bare-$s.json" > /dev/null 2>&1
  rm -f "$W/bare-$s.h5" "$W/bare-$s.xmf"
done
bare=$(calc "$(now) - $t0")
t0=$(now); "$M" sweep "$W/plan.toml" --out "$W/pool1" -j1 -q > /dev/null; pool1=$(calc "$(now) - $t0")
t0=$(now); "$M" sweep "$W/plan.toml" --out "$W/pool2" -j2 -q > /dev/null; pool2=$(calc "$(now) - $t0")
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
t0=$(now); mpirun --oversubscribe -np 2 "$M" sweep "$W/plan.toml" --out "$W/mpi1" -q > /dev/null; mpi1=$(calc "$(now) - $t0")
for r in $(seq 1 "$N"); do  # the same measurands whichever way they ran
  a=$(sqlite3 "$W/pool1/catalogue.sqlite" "SELECT measure FROM runs WHERE run = $r" | md5sum)
  b=$(sqlite3 "$W/mpi1/catalogue.sqlite" "SELECT measure FROM runs WHERE run = $r" | md5sum)
  [ "$a" = "$b" ] || { echo "run $r: pool and MPI differ" >&2; exit 1; }
done
printf 'runs: %d x lab-2d %s s driven, %s\n' "$N" "$DUR" "$(nproc) cores"
printf 'bare run+measure, one at a time: %.1f s (%.0f runs/h)\n' "$bare" "$(calc "$N * 3600 / $bare")"
printf 'sweep -j1: %.1f s (%.0f runs/h), overhead %+.2f %% over bare\n' "$pool1" "$(calc "$N * 3600 / $pool1")" "$(calc "100 * ($pool1 - $bare) / $bare")"
printf 'sweep -j2: %.1f s (%.0f runs/h), %.2fx the -j1 rate\n' "$pool2" "$(calc "$N * 3600 / $pool2")" "$(calc "$pool1 / $pool2")"
printf 'mpirun -np 2 (one worker rank): %.1f s, overhead %+.2f %% over bare\n' "$mpi1" "$(calc "100 * ($mpi1 - $bare) / $bare")"
