#!/bin/bash
# Side-by-side run of scenes/lab-3d.toml in millsim and LIGGGHTS 3.8: same law, same start.
#   bench/peers/liggghts/run_compare.sh [SETTLE_S] [DRIVEN_S] [WORKDIR]
# defaults 0.5 s settle, 2 s driven, /tmp/millsim-liggghts. MILLSIM = the millsim binary
# (default build/millsim). Builds nothing. Installs liggghts / hdf5-tools with apt-get when missing.
# One core each, one after the other. EXTRA_SET="key=value ..." adds millsim --set overrides
# (space-separated, no spaces inside a value); TAG names the outputs (default s<SETTLE>_d<DRIVEN>).
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../../.." && pwd)"
SETTLE="${1:-0.5}"
DRIVEN="${2:-2}"
WORK="${3:-/tmp/millsim-liggghts}"
MILLSIM="${MILLSIM:-$ROOT/build/millsim}"
SCENE="${SCENE:-$ROOT/scenes/lab-3d.toml}"
PY=/usr/bin/python3            # Debian's, standard library only

need() { command -v "$1" >/dev/null 2>&1 || { echo "installing $2"; apt-get install -y "$2"; }; }
need liggghts liggghts
need h5dump hdf5-tools
[ -x "$MILLSIM" ] || { echo "no millsim binary at $MILLSIM (set MILLSIM=)"; exit 1; }
mkdir -p "$WORK"
TAG="${TAG:-s${SETTLE}_d${DRIVEN}}"
EXTRA=()
for kv in ${EXTRA_SET:-}; do EXTRA+=(--set "$kv"); done
RUN="$WORK/millsim_$TAG.h5"
LG="$WORK/liggghts_$TAG"

echo "== millsim: settle $SETTLE s + $DRIVEN s driven (ramp 0, exact_damping 0)"
"$MILLSIM" run "$SCENE" -o "$RUN" --duration "$DRIVEN" \
    --set simulation.settle_time="$SETTLE" --set drive.ramp_time=0 --set contact.exact_damping=0 "${EXTRA[@]}" \
    2>&1 | grep -v '^millsim run: .*ETA' | tee "$WORK/millsim_$TAG.log"

echo "== LIGGGHTS input from the millsim state at t = 0"
"$PY" "$HERE/make_input.py" "$SCENE" "$RUN" "$LG" --duration "$DRIVEN"

echo "== LIGGGHTS: $DRIVEN s driven"
# note: the Debian binary crashes with -screen none; the screen goes to a file instead
( cd "$LG" && liggghts -in in.mill -log log.liggghts > screen.txt 2>&1 )
grep "Loop time" "$LG/log.liggghts"

echo "== side by side"
"$PY" "$HERE/summarize.py" "$RUN" "$LG" --millsim-log "$WORK/millsim_$TAG.log" | tee "$WORK/summary_$TAG.txt"
