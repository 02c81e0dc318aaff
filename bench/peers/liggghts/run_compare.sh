#!/bin/bash
# Side-by-side run of scenes/lab-3d.toml in millsim and LIGGGHTS 3.8: same law, same start.
#   bench/peers/liggghts/run_compare.sh [SETTLE_S] [DRIVEN_S] [WORKDIR]
#   bench/peers/liggghts/run_compare.sh --ci [WORKDIR]     short form for CI: settle 0 + 0.2 s driven,
#       exit 1 when the series disagree beyond summarize.py's CHECK_TOL (about 1 min)
# defaults 0.5 s settle, 2 s driven, /tmp/millsim-liggghts. MILLSIM = the millsim binary
# (default build/millsim). Builds nothing. Installs liggghts / hdf5-tools with apt-get when missing.
# One core each, one after the other. Environment:
#   SEED=N        simulation.seed (default: the scene's); LIGGGHTS starts from millsim's state of that seed
#   ROLLING=1     rolling resistance on both sides: millsim contact.rolling = "constant",
#                 LIGGGHTS rolling_friction cdt, mu_r = MU_R (default 0.02) on every pair
#   SOLID=0       keep the scene's inertias (default 1: millsim gets LIGGGHTS' solid-sphere 2/5 m r^2)
#   TRACK=0       no tracked-ball comparison (default 1: the instrumented ball through millsim compare)
#   SKIP=S        s of the driven phase left out of the means (default 2 when DRIVEN >= 10, else 0)
#   EXTRA_SET="key=value ..."  more millsim --set overrides (space-separated, no spaces in a value;
#                 they reach millsim only: the LIGGGHTS input is written from the scene file)
#   OUTPUT_RATE=HZ  output rate of the whole-charge series in both codes (default the scene's, 100 Hz)
#   SCENE=FILE    another scene (spheres only; mesh axis z, scale 1, offset 0)
#   TAG=NAME      names the outputs (default s<SETTLE>_d<DRIVEN>[_roll][_seedN])
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../../.." && pwd)"
CI=0
if [ "${1:-}" = "--ci" ]; then
    CI=1; shift
    # from the placement (settle 0: the same start, no contact history in either code),
    # 0.2 s with the drive on: 1972 steps each; the checks are summarize.py's CHECK_TOL
    SETTLE=0; DRIVEN=0.2; WORK="${1:-/tmp/millsim-liggghts-ci}"
    TRACK=0; SKIP=0; OUTPUT_RATE=200; unset SEED; ROLLING=0; SOLID=1
else
    SETTLE="${1:-0.5}"
    DRIVEN="${2:-2}"
    WORK="${3:-/tmp/millsim-liggghts}"
fi
MILLSIM="${MILLSIM:-$ROOT/build/millsim}"
SCENE="${SCENE:-$ROOT/scenes/lab-3d.toml}"
PY=/usr/bin/python3            # Debian's, standard library only
ROLLING="${ROLLING:-0}"
SOLID="${SOLID:-1}"
TRACK="${TRACK:-1}"
if [ -z "${SKIP:-}" ]; then
    SKIP=$("$PY" -c "print(2 if float('$DRIVEN') >= 10 else 0)")
fi

export DEBIAN_FRONTEND=noninteractive
need() { command -v "$1" >/dev/null 2>&1 || { echo "installing $2"; apt-get install -y "$2" || { apt-get update && apt-get install -y "$2"; }; }; }
need liggghts liggghts
need h5dump hdf5-tools
[ -x "$MILLSIM" ] || { echo "no millsim binary at $MILLSIM (set MILLSIM=)"; exit 1; }
mkdir -p "$WORK"
DEFTAG="s${SETTLE}_d${DRIVEN}"
[ "$ROLLING" = 1 ] && DEFTAG="${DEFTAG}_roll"
[ -n "${SEED:-}" ] && DEFTAG="${DEFTAG}_seed${SEED}"
[ "$CI" = 1 ] && DEFTAG=ci
TAG="${TAG:-$DEFTAG}"
SETS=(--set simulation.settle_time="$SETTLE" --set drive.ramp_time=0 --set contact.exact_damping=0)
# the tracked ball's gyro without noise or clipping (instrument settings only, no effect on the physics)
HAS_INSTR=$("$PY" -c "import tomllib; print(1 if tomllib.load(open('$SCENE','rb')).get('instrumented') else 0)")
[ "$HAS_INSTR" = 1 ] && SETS+=(--set instrumented.0.gyro.noise=0 --set instrumented.0.gyro.saturate=0)
[ -n "${SEED:-}" ] && SETS+=(--seed "$SEED")
MIFLAGS=()
if [ -n "${OUTPUT_RATE:-}" ]; then
    SETS+=(--set output.rate="$OUTPUT_RATE")
    MIFLAGS+=(--output-interval "$("$PY" -c "print(1.0/float('$OUTPUT_RATE'))")")
fi
if [ "$ROLLING" = 1 ]; then
    SETS+=(--set contact.rolling='"constant"' --set "interactions.*.rolling_friction=${MU_R:-0.02}")
    MIFLAGS+=(--rolling --mu-r "${MU_R:-0.02}")
fi
if [ "$SOLID" = 1 ]; then
    # LIGGGHTS' spheres are solid: I = 2/5 m r^2, from the scene's masses and diameters
    read -r IC IA < <("$PY" - "$SCENE" <<'EOF'
import sys, tomllib
s = tomllib.load(open(sys.argv[1], "rb"))
c = s["charge"]; a = s.get("instrumented", [{}])
ic = 0.4 * c["mass"] * (c["diameter"] / 2) ** 2
ia = 0.4 * a[0]["mass"] * (a[0]["diameter"] / 2) ** 2 if a and "mass" in a[0] else 0.0
print("%.17g %.17g" % (ic, ia))
EOF
)
    SETS+=(--set "charge.inertia=[[$IC,0.0,0.0],[0.0,$IC,0.0],[0.0,0.0,$IC]]")
    [ "$IA" != "0" ] && SETS+=(--set "instrumented.0.inertia=[[$IA,0.0,0.0],[0.0,$IA,0.0],[0.0,0.0,$IA]]")
fi
for kv in ${EXTRA_SET:-}; do SETS+=(--set "$kv"); done
TRACKNAME=""
if [ "$TRACK" = 1 ]; then
    TRACKNAME=$("$PY" -c "import tomllib,sys; s=tomllib.load(open('$SCENE','rb')); print(s.get('instrumented',[{}])[0].get('name',''))")
    [ -n "$TRACKNAME" ] && MIFLAGS+=(--track "$TRACKNAME" --track-every 1)
fi
RUN="$WORK/millsim_$TAG.h5"
LG="$WORK/liggghts_$TAG"

echo "== millsim: settle $SETTLE s + $DRIVEN s driven (ramp 0, exact_damping 0; rolling $ROLLING, solid inertia $SOLID)"
echo "   $MILLSIM run $SCENE -o $RUN --duration $DRIVEN ${SETS[*]}"
"$MILLSIM" run "$SCENE" -o "$RUN" --duration "$DRIVEN" "${SETS[@]}" \
    2>&1 | grep -v '^millsim run: .*ETA' | tee "$WORK/millsim_$TAG.log"

echo "== LIGGGHTS input from the millsim state at t = 0"
"$PY" "$HERE/make_input.py" "$SCENE" "$RUN" "$LG" --duration "$DRIVEN" "${MIFLAGS[@]}"

echo "== LIGGGHTS: $DRIVEN s driven"
# note: the Debian binary crashes with -screen none; the screen goes to a file instead
( cd "$LG" && liggghts -in in.mill -log log.liggghts > screen.txt 2>&1 )
grep "Loop time" "$LG/log.liggghts"

echo "== side by side"
CHECK=()
[ "$CI" = 1 ] && CHECK=(--check)
set +e
"$PY" "$HERE/summarize.py" "$RUN" "$LG" --millsim-log "$WORK/millsim_$TAG.log" --skip "$SKIP" \
    --json "$WORK/summary_$TAG.json" "${CHECK[@]}" | tee "$WORK/summary_$TAG.txt"
RC=${PIPESTATUS[0]}
set -e

if [ "$TRACK" = 1 ] && [ -n "$TRACKNAME" ] && [ -f "$LG/track.dump" ]; then
    echo "== tracked ball ($TRACKNAME): millsim export-lab and the LIGGGHTS dump as lab folders, t >= $SKIP s"
    "$MILLSIM" export-lab "$RUN" --out "$WORK/lab_millsim_$TAG.all" --body "$TRACKNAME"
    "$PY" "$HERE/track_to_lab.py" trim "$WORK/lab_millsim_$TAG.all" "$WORK/lab_millsim_$TAG" --from "$SKIP"
    "$PY" "$HERE/track_to_lab.py" liggghts "$LG" "$RUN" "$WORK/lab_liggghts_$TAG" --from "$SKIP"
    "$MILLSIM" compare "$WORK/lab_millsim_$TAG" "$WORK/lab_liggghts_$TAG" --json "$WORK/track_$TAG.json" \
        | tee "$WORK/track_$TAG.txt"
fi
exit "$RC"
