#!/bin/bash
# Render and tracking speed at 640x480 on lab-2d and lab-3d (docs/performance.md).
#   bench/render_speed.sh [REPS] [WORKDIR]        defaults 3, /tmp/millsim-render-speed
# MILLSIM = the binary (default build/millsim); BASELINE = another millsim binary to
# alternate with, for a same-run ratio (run with its defaults and with --supersample 1).
# Makes the two runs (2 s driven) when missing. Figures: frames / wall time of the whole
# `millsim render --frames` command (reading the run, drawing, writing PNGs), and the
# drawing alone where the binary reports it. One line a repetition, then the medians.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
REPS="${1:-3}"
WORK="${2:-/tmp/millsim-render-speed}"
MILLSIM="${MILLSIM:-$ROOT/build/millsim}"
BASELINE="${BASELINE:-}"
mkdir -p "$WORK"
for s in lab-2d lab-3d; do
  [ -f "$WORK/$s.h5" ] || "$MILLSIM" run "$ROOT/scenes/$s.toml" -o "$WORK/$s.h5" --duration 2 --quiet > /dev/null
done
declare -A all
one() {  # tag binary scene options...
  local tag=$1 bin=$2 scene=$3; shift 3
  rm -rf "$WORK/frames"
  local t0 t1 out n draw e2e
  t0=$(date +%s.%N)
  out=$("$bin" render "$WORK/$scene.h5" --frames "$WORK/frames" "$@" 2>/dev/null)
  t1=$(date +%s.%N)
  n=$(echo "$out" | grep -o '[0-9]* frames' | head -1 | awk '{print $1}')
  draw=$(echo "$out" | grep -o 'drawing alone [0-9.]*' | awk '{print $3}' || true)
  e2e=$(awk -v n="$n" -v a="$t0" -v b="$t1" 'BEGIN{printf "%.1f", n / (b - a)}')
  echo "$scene $tag: $n frames, end to end $e2e frames/s${draw:+, drawing alone $draw}"
  all["$scene $tag end-to-end"]+="$e2e "
  [ -z "$draw" ] || all["$scene $tag drawing"]+="$draw "
}
for r in $(seq "$REPS"); do
  echo "== repetition $r"
  for s in lab-2d lab-3d; do
    one new "$MILLSIM" "$s"
    if [ -n "$BASELINE" ]; then
      one baseline-default "$BASELINE" "$s" --every 3   # about the camera rate: 100 Hz samples / 3
      one baseline-ss1 "$BASELINE" "$s" --every 3 --supersample 1
    fi
  done
done
med() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{a[NR]=$1} END{print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
echo "== medians over $REPS repetitions, frames/s (the values)"
for k in "${!all[@]}"; do echo "$k: $(echo "${all[$k]}" | med) (${all[$k]})"; done | sort
# Tracking alone, and decoding + tracking, from track-validate (lab-2d).
"$MILLSIM" track-validate "$WORK/lab-2d.h5" --json "$WORK/tv.json" > /dev/null 2>&1
grep -E '"(track|decode_and_track|render)_frames_per_s"' "$WORK/tv.json"
