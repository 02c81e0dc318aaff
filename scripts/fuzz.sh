#!/usr/bin/env bash
# Fuzzes the input readers with libFuzzer (docs/fuzzing.md), one target after another.
#
#   scripts/fuzz.sh [--minimize] TARGET|all [SECONDS]
#
# TARGET is scene, lab_csv, mesh or corrections (all: each in turn); SECONDS per target
# (default 600). Builds build-fuzz with clang-14 + ASan + UBSan when needed, runs
# fuzz_TARGET on one core over tests/fuzz/corpus/TARGET (new inputs go to a work folder),
# then merges the inputs that add edge coverage into the corpus (libFuzzer -merge=1
# -use_counters=0: hit counts are not kept, so the corpus stays small).
# --minimize instead rewrites the corpus as its own minimal merge (no fuzzing): the
# named files (seeds, regress-* inputs of fixed findings) are all kept, and of the
# fuzzer's own (40-hex-digit names) those that add edge coverage beyond them.
# Crashes, sanitizer reports, timeouts (> 10 s) and out-of-memory (> 2048 MB) stop the
# target, leave the input in build-fuzz/fuzz-work/TARGET/ and make the script exit 1.
# Logs: $FUZZ_LOG_DIR (default /tmp/fuzz-logs)/TARGET.log. Needs clang-14 and
# libclang-rt-14-dev (not part of scripts/setup.sh: CI only replays the corpus, with g++).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
minimize=0
if [ "${1:-}" = "--minimize" ]; then minimize=1; shift; fi
target=${1:?usage: scripts/fuzz.sh [--minimize] scene|lab_csv|mesh|corrections|all [SECONDS]}
seconds=${2:-600}
ALL=(scene lab_csv mesh corrections)
if [ "$target" = all ]; then targets=("${ALL[@]}"); else targets=("$target"); fi
for t in "${targets[@]}"; do
  case " ${ALL[*]} " in *" $t "*) ;; *) echo "fuzz.sh: unknown target '$t' (${ALL[*]})" >&2; exit 2 ;; esac
done
BUILD=$ROOT/build-fuzz
LOGS=${FUZZ_LOG_DIR:-/tmp/fuzz-logs}
# UBSan already aborts (-fno-sanitize-recover); leaks are findings too, except the one
# third-party leak fuzz_mesh.cpp suppresses itself (assimp's own, not millsim's).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
mkdir -p "$LOGS"

if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$BUILD" -DMILLSIM_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined" >/dev/null
fi
cmake --build "$BUILD" -j"${FUZZ_BUILD_JOBS:-1}" --target "${targets[@]/#/fuzz_}"

status=0
for t in "${targets[@]}"; do
  corpus=$ROOT/tests/fuzz/corpus/$t
  work=$BUILD/fuzz-work/$t
  mkdir -p "$corpus" "$work/new" "$work/artifacts"
  dict=()
  [ -f "$ROOT/tests/fuzz/$t.dict" ] && dict=(-dict="$ROOT/tests/fuzz/$t.dict")
  merge=("$BUILD/fuzz_$t" -merge=1 -use_counters=0 -timeout=10 -rss_limit_mb=2048)
  if [ "$minimize" = 1 ]; then
    rm -rf "$work/min" "$work/generated" && mkdir -p "$work/min" "$work/generated"
    for f in "$corpus"/*; do
      if [[ "$(basename "$f")" =~ ^[0-9a-f]{40}$ ]]; then cp "$f" "$work/generated/"; else cp "$f" "$work/min/"; fi
    done
    "${merge[@]}" "$work/min" "$work/generated" >"$LOGS/$t-minimize.log" 2>&1
    rm -f "$corpus"/* && cp "$work/min"/* "$corpus"/
    echo "fuzz.sh: $t: corpus minimized to $(ls "$corpus" | wc -l) files, $(du -sh "$corpus" | cut -f1)"
    continue
  fi
  echo "fuzz.sh: $t for $seconds s (log $LOGS/$t.log)"
  rc=0
  # One process, one core.
  "$BUILD/fuzz_$t" "$work/new" "$corpus" "${dict[@]}" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/artifacts/" >"$LOGS/$t.log" 2>&1 || rc=$?
  grep -E '^#[0-9]+[[:space:]]+(DONE|pulse)|^stat::' "$LOGS/$t.log" | tail -8 || true
  # Keep the new inputs that add coverage (a crashing input is in artifacts/, not here).
  "${merge[@]}" "$corpus" "$work/new" >"$LOGS/$t-merge.log" 2>&1 || true
  echo "fuzz.sh: $t: corpus now $(ls "$corpus" | wc -l) files, $(du -sh "$corpus" | cut -f1)"
  if [ "$rc" != 0 ]; then
    echo "fuzz.sh: $t: FINDING (exit $rc): $(ls "$work/artifacts" | tail -3 | tr '\n' ' ')" >&2
    status=1
  fi
done
exit $status
