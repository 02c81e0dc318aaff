#!/bin/bash
# The three rolling laws at their priors' far ends against the base, 18 seeds each,
# 60 s of lab-2d (the library's run length), measured and compared by
# rolling_measurands.py (docs/diagnosis.md, The rolling laws told apart). About 15
# minutes on 2 cores.  Usage: studies/diagnosis/rolling_measurands.sh OUT_DIR
set -euo pipefail
cd "$(dirname "$0")/../.."
M="${MILLSIM:-$PWD/build/millsim}"
OUT="${1:?usage: rolling_measurands.sh OUT_DIR}"
mkdir -p "$OUT"
export M OUT S="$PWD/scenes/lab-2d-generated.toml"
one() {
  local group=$1 seed=$2 set=()
  case $group in
    base) ;;
    const_hi) set=(--set 'contact.rolling="constant"' --set 'interactions.*.rolling_friction=0.06') ;;
    epsd_hi) set=(--set 'contact.rolling="epsd"' --set 'interactions.*.rolling_friction=0.03') ;;
    visc_hi) set=(--set 'contact.rolling="constant"' --set 'contact.rolling_omega0=5.0' --set 'interactions.*.rolling_friction=0.06') ;;
  esac
  local f="$OUT/${group}_s$seed"
  [ -f "$f.json" ] && return 0
  "$M" run "$S" -q --seed "$seed" --set simulation.duration=60.0 --set 'output.charge="none"' "${set[@]}" -o "$f.h5" > /dev/null
  "$M" measure "$f.h5" --json "$f.json" > /dev/null 2>&1
  rm -f "$f.h5" "$f.xmf"
}
export -f one
for seed in $(seq 1 18); do for g in base const_hi epsd_hi visc_hi; do echo "$g $seed"; done; done |
  xargs -P2 -L1 bash -c 'one $0 $1'
/usr/bin/python3 studies/diagnosis/rolling_measurands.py "$OUT"
