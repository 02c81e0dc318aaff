#!/bin/bash
# The machine's own 2-thread ceiling, OpenMP fork-join cost and the two vCPUs' placement
# (two_threads.cpp). With --round-trip: the placement alone, in a second.
set -euo pipefail
cd "$(dirname "$0")"
out="${TMPDIR:-/tmp}/millsim-two-threads"
g++ -O2 -fopenmp -o "$out" two_threads.cpp
"$out" "$@"
