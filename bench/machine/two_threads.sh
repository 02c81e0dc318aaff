#!/bin/bash
# The machine's own 2-thread ceiling and OpenMP fork-join cost (two_threads.cpp).
set -euo pipefail
cd "$(dirname "$0")"
out="${TMPDIR:-/tmp}/millsim-two-threads"
g++ -O2 -fopenmp -o "$out" two_threads.cpp
"$out"
