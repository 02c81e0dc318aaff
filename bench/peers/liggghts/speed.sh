#!/bin/bash
# Speed of the rotating phase, millsim against LIGGGHTS 3.8, each on one core, alternating.
#   bench/peers/liggghts/speed.sh [REPS] [WORKDIR] [CASE ...]
# defaults 3 repetitions, /tmp/millsim-liggghts-speed, cases lab3d n500 n5000.
# A case is lab-3d itself or lab-3d with the mill lengthened/shortened along z to keep the
# 30 % fill at about N balls (meshes from `millsim mill-mesh --length L`, the generator that
# made assets/lab-mill-3d: the same STL goes to both codes), as `millsim bench` does.
# Per case: one millsim run gives the start state (settle S s, mill at rest) and the LIGGGHTS
# input; then REPS times, in this order: millsim settle-only (S s + 1 output interval),
# millsim settle + D s driven, LIGGGHTS D s driven. `millsim run` reports one wall time for
# the whole run, so millsim's driven-phase time = wall(settle + driven) - wall(settle-only),
# the same deterministic settling in both. LIGGGHTS's is its "Loop time" (the run command:
# the driven phase only; the mesh import is before it). Rates are bodies x driven steps / s.
# Same physics settings as run_compare.sh (solid inertia, ramp 0, plain dashpots).
# MILLSIM = the millsim binary (default build/millsim); THREADS = millsim's simulation.threads (default 1).
# A case name ending in "fan" (lab3dfan, n5000fan) uses end walls made as fans from the axis.
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../../.." && pwd)"
REPS="${1:-3}"
WORK="${2:-/tmp/millsim-liggghts-speed}"
shift 2 2>/dev/null || shift $#
CASES=("$@")
[ ${#CASES[@]} -eq 0 ] && CASES=(lab3d n500 n5000)
MILLSIM="${MILLSIM:-$ROOT/build/millsim}"
PY=/usr/bin/python3
command -v liggghts >/dev/null || apt-get install -y liggghts
command -v h5dump >/dev/null || apt-get install -y hdf5-tools
mkdir -p "$WORK"
RES="$WORK/speed.csv"
[ -f "$RES" ] || echo "case,bodies,rep,code,driven_steps,wall_s,particle_steps_per_s,cpu_s,particle_steps_per_cpu_s" > "$RES"
# each command timed by /usr/bin/time (wall, user, system): on a shared machine the CPU time
# (user + system) of the driven phase is the steadier figure; both are reported
T() { local out="$1"; shift; /usr/bin/time -f "%e %U %S" -o "$out" "$@"; }

for CASE in "${CASES[@]}"; do
    # a case ending in "fan" has CAD-style end walls: fans of slivers from the axis (mill-mesh --fan-walls)
    FAN=""; BASE="$CASE"
    if [[ "$CASE" == *fan ]]; then FAN="--fan-walls"; BASE="${CASE%fan}"; fi
    case "$BASE" in
        lab3d) if [ -z "$FAN" ]; then SCENE="$ROOT/scenes/lab-3d.toml"
               else
                   "$MILLSIM" mill-mesh --length 0.3048 --fan-walls --out "$WORK/mesh_$CASE" > /dev/null
                   SCENE="$WORK/$CASE.toml"
                   "$PY" "$HERE/variant_scene.py" "$ROOT/scenes/lab-3d.toml" "$SCENE" --length 0.3048 \
                       --mesh-dir "$WORK/mesh_$CASE" > /dev/null
               fi
               SETTLE=1.0; DRIVEN=2.0 ;;
        n*)    N="${BASE#n}"
               # short mills lose more room at the end walls: below 1000 balls the mill is made
               # 15 % longer and holds exactly N (charge.count), above it the 30 % fill gives ~N
               L=$("$PY" -c "print('%.6f' % (0.3048 * $N / 1475.0 * (1.15 if $N < 1000 else 1.0)))")
               "$MILLSIM" mill-mesh --length "$L" $FAN --out "$WORK/mesh_$CASE" > /dev/null
               SCENE="$WORK/$CASE.toml"
               "$PY" "$HERE/variant_scene.py" "$ROOT/scenes/lab-3d.toml" "$SCENE" --length "$L" \
                   --mesh-dir "$WORK/mesh_$CASE" $( [ "$N" -lt 1000 ] && echo --no-instrumented --balls "$N" ) > /dev/null
               if [ "$N" -ge 3000 ]; then SETTLE=1.0; DRIVEN=0.6; else SETTLE=1.0; DRIVEN=2.0; fi ;;
        *) echo "unknown case $CASE"; exit 1 ;;
    esac
    read -r IC IA < <("$PY" - "$SCENE" <<'EOF'
import sys, tomllib
s = tomllib.load(open(sys.argv[1], "rb"))
c = s["charge"]; a = s.get("instrumented", [])
print("%.17g %.17g" % (0.4 * c["mass"] * (c["diameter"] / 2) ** 2,
                       0.4 * a[0]["mass"] * (a[0]["diameter"] / 2) ** 2 if a else 0.0))
EOF
)
    SETS=(--set drive.ramp_time=0 --set contact.exact_damping=0 --set simulation.threads="${THREADS:-1}"
          --set "charge.inertia=[[$IC,0.0,0.0],[0.0,$IC,0.0],[0.0,0.0,$IC]]")
    [ "$IA" != "0" ] && SETS+=(--set "instrumented.0.inertia=[[$IA,0.0,0.0],[0.0,$IA,0.0],[0.0,0.0,$IA]]")
    START="$WORK/${CASE}_start.h5"
    "$MILLSIM" run "$SCENE" -o "$START" -q --duration 0.01 --set simulation.settle_time="$SETTLE" "${SETS[@]}" \
        > "$WORK/${CASE}_start.log"
    "$PY" "$HERE/make_input.py" "$SCENE" "$START" "$WORK/lg_$CASE" --duration "$DRIVEN" > /dev/null
    # the same input run for 1 step: LIGGGHTS' set-up (mesh import, neighbour lists) alone
    sed 's/^run .*/run 1/' "$WORK/lg_$CASE/in.mill" > "$WORK/lg_$CASE/in.setup"
    for r in $(seq 1 "$REPS"); do
        T "$WORK/${CASE}_settle_$r.time" "$MILLSIM" run "$SCENE" -o "$WORK/${CASE}_m.h5" -q --duration 0.01 \
            --set simulation.settle_time="$SETTLE" "${SETS[@]}" > "$WORK/${CASE}_settle_$r.log"
        T "$WORK/${CASE}_full_$r.time" "$MILLSIM" run "$SCENE" -o "$WORK/${CASE}_m.h5" -q --duration "$DRIVEN" \
            --set simulation.settle_time="$SETTLE" "${SETS[@]}" > "$WORK/${CASE}_full_$r.log"
        ( cd "$WORK/lg_$CASE" && T "setup_$r.time" liggghts -in in.setup -log "log_setup_$r.liggghts" > /dev/null 2>&1 &&
          T "full_$r.time" liggghts -in in.mill -log "log_$r.liggghts" > "screen_$r.txt" 2>&1 )
        "$PY" - "$WORK" "$CASE" "$r" "$RES" <<'EOF'
import re, sys
w, case, r, res = sys.argv[1:]
def wall(fn):
    t = open(fn).read()
    wl = float(re.search(r"wall time\s+([0-9.eE+-]+) s", t).group(1))
    st = int(re.search(r"steps\s+(\d+)", t).group(1))
    n = int(re.search(r"bodies\s+(\d+)", t).group(1))
    return wl, st, n
ws, ss, n = wall("%s/%s_settle_%s.log" % (w, case, r))
wf, sf, _ = wall("%s/%s_full_%s.log" % (w, case, r))
steps = sf - ss
m_rate = n * steps / (wf - ws)
def cpu(fn):
    e, u, s_ = open(fn).read().split()[-3:]
    return float(u) + float(s_)
mc = cpu("%s/%s_full_%s.time" % (w, case, r)) - cpu("%s/%s_settle_%s.time" % (w, case, r))
lc = cpu("%s/lg_%s/full_%s.time" % (w, case, r)) - cpu("%s/lg_%s/setup_%s.time" % (w, case, r))
lg = open("%s/lg_%s/log_%s.liggghts" % (w, case, r)).read()
m = re.search(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", lg)
ls, lsteps, la = float(m.group(1)), int(m.group(2)), int(m.group(3))
l_rate = la * lsteps / ls
with open(res, "a") as f:
    f.write("%s,%d,%s,millsim,%d,%.3f,%.6g,%.3f,%.6g\n" % (case, n, r, steps, wf - ws, m_rate, mc, n * steps / mc))
    f.write("%s,%d,%s,liggghts,%d,%.3f,%.6g,%.3f,%.6g\n" % (case, la, r, lsteps, ls, l_rate, lc, la * lsteps / lc))
print("%s rep %s: %d bodies; millsim %d driven steps in %.2f s (%.3g p-s/s; whole %.2f - settle %.2f); "
      "LIGGGHTS %d steps in %.2f s (%.3g p-s/s); ratio %.2f; CPU s: millsim %.2f, LIGGGHTS %.2f, ratio %.2f"
      % (case, r, n, steps, wf - ws, m_rate, wf, ws, lsteps, ls, l_rate, m_rate / l_rate, mc, lc,
         (n * steps / mc) / (la * lsteps / lc)))
EOF
    done
done
"$PY" - "$RES" <<'EOF'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print("%-8s %7s %5s %24s %24s %20s" % ("case", "bodies", "reps", "millsim p-s/s (range)", "LIGGGHTS p-s/s (range)",
                                         "ratio median (range)"))
for case, col in ((c, k) for k in ("particle_steps_per_s", "particle_steps_per_cpu_s")
                   for c in dict.fromkeys(r["case"] for r in rows)):
    m = {r["rep"]: float(r[col]) for r in rows if r["case"] == case and r["code"] == "millsim"}
    l = {r["rep"]: float(r[col]) for r in rows if r["case"] == case and r["code"] == "liggghts"}
    reps = sorted(set(m) & set(l))
    ratio = [m[k] / l[k] for k in reps]
    n = [r["bodies"] for r in rows if r["case"] == case][0]
    f = lambda v: "%.3g (%.3g-%.3g)" % (statistics.median(v), min(v), max(v))
    print("%-8s %7s %5d %24s %24s %20s %s" % (case, n, len(reps), f([m[k] for k in reps]), f([l[k] for k in reps]),
                                            "%.2f (%.2f-%.2f)" % (statistics.median(ratio), min(ratio), max(ratio)),
                                            "wall" if col == "particle_steps_per_s" else "CPU"))
EOF
