#!/bin/bash
# A lab folder made by LIGGGHTS 3.8, for the diagnosis's other-engine cases (docs/diagnosis.md):
# the instrumented ball's gyro (through a gyro model) and camera track, and the drive torque
# per part, from a LIGGGHTS run of SCENE changed by one effect the diagnosis is not told of.
#   bench/peers/liggghts/lab_case.sh SCENE WORKDIR OUT [rolling MU_R | speed PCT | endwall MU | base]
# SCENE: spheres only, mesh files (scenes/lab-3d-slice.toml). DRIVEN (default 10) s driven from
# millsim's settled state at SEED (default 4242); rows before FROM (default 3) s left out, as
# millsim's measure leaves out the spin-up. LIGGGHTS runs at full speed from t = 0 (no ramp), with
# plain dashpots and solid-sphere inertias: it differs from millsim in more than the effect,
# as a lab would. meta.toml states the scene's nominal speed whatever the case.
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../../.." && pwd)"
SCENE="$1"; WORK="$2"; OUT="$3"; CASE="${4:-base}"; VALUE="${5:-}"
MILLSIM="${MILLSIM:-$ROOT/build/millsim}"
PY=/usr/bin/python3
DRIVEN="${DRIVEN:-10}"; SEED="${SEED:-4242}"; FROM="${FROM:-3}"
command -v liggghts >/dev/null || { apt-get install -y liggghts || { apt-get update && apt-get install -y liggghts; }; }
mkdir -p "$WORK"
"$PY" "$HERE/variant_scene.py" "$SCENE" "$WORK/scene.toml"
NOMINAL=$("$PY" -c "import tomllib; print(tomllib.load(open('$SCENE','rb'))['drive']['speed_percent_critical'])")
MIFLAGS=()
case "$CASE" in
  rolling) MIFLAGS+=(--rolling --mu-r "$VALUE") ;;
  speed)   "$PY" - "$WORK/scene.toml" "$VALUE" <<'PYEOF'
import re, sys
p, v = sys.argv[1], sys.argv[2]
s = open(p).read()
s = re.sub(r"(?m)^speed_percent_critical\s*=.*$", "speed_percent_critical = %s" % v, s)
open(p, "w").write(s)
PYEOF
  ;;
  endwall) "$PY" - "$WORK/scene.toml" "$VALUE" <<'PYEOF'
import re, sys
p, v = sys.argv[1], sys.argv[2]
out, cur = [], None
for line in open(p):
    m = re.match(r'\s*materials\s*=\s*\[(.*)\]', line)
    if m:
        cur = [x.strip().strip('"') for x in m.group(1).split(",")]
    if re.match(r"\s*friction\s*=", line) and cur and (set(cur) & {"aluminium_wall", "plexiglas"}):
        line = "friction = %s\n" % v
    out.append(line)
open(p, "w").write("".join(out))
PYEOF
  ;;
  base) ;;
  *) echo "lab_case.sh: unknown case $CASE (rolling MU_R | speed PCT | endwall MU | base)"; exit 2 ;;
esac
TRACKNAME=$("$PY" -c "import tomllib; print(tomllib.load(open('$SCENE','rb'))['instrumented'][0]['name'])")
# millsim only settles and hands over its state at the drive start (t = 0)
"$MILLSIM" run "$WORK/scene.toml" -o "$WORK/start.h5" --duration 0.1 --seed "$SEED" --quiet \
    --set output.charge='"full"' > "$WORK/millsim.log" 2>&1
"$PY" "$HERE/make_input.py" "$WORK/scene.toml" "$WORK/start.h5" "$WORK/lg" --duration "$DRIVEN" \
    --output-interval 0.01 --track "$TRACKNAME" --track-every 1 "${MIFLAGS[@]}"
( cd "$WORK/lg" && liggghts -in in.mill -log log.liggghts > screen.txt 2>&1 )
grep "Loop time" "$WORK/lg/log.liggghts"
RANGE=$("$PY" -c "import tomllib; g=tomllib.load(open('$SCENE','rb'))['instrumented'][0]['gyro']; print(g['range'] if g.get('saturate',1) else 0)")
NOISE=$("$PY" -c "import tomllib; g=tomllib.load(open('$SCENE','rb'))['instrumented'][0]['gyro']; print(g['noise_sd'] if g.get('noise',1) else 0)")
rm -rf "$OUT"
"$PY" "$HERE/track_to_lab.py" liggghts "$WORK/lg" "$WORK/start.h5" "$OUT" --from "$FROM" \
    --speed-percent "$NOMINAL" --gyro-noise "$NOISE" --gyro-range "$RANGE" --seed "$SEED"
