#!/usr/bin/env bash
# The sanitizer check (docs/reliability.md, Sanitizers): an AddressSanitizer +
# UndefinedBehaviorSanitizer build in build-asan, then the fast tests, the bad-input
# table and the fuzz corpora replayed on it. Any ASan/UBSan report or leak fails.
# Needs what scripts/setup.sh installs. About 17 min on 2 cores (10 build, 6.5 tests).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DMILLSIM_SANITIZE=ON >/dev/null
cmake --build build-asan -j"$(nproc)"
# halt_on_error: the first report fails the test that made it; LSan runs at every exit,
# including the millsim processes the CLI tests start (they inherit these variables).
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# Left out: the slow or MPI-driven groups (over 10 s each in the release build, several times
# that here; OpenMPI's own allocations are not ours to suppress): the calibration, the
# containment run of lab-3d, the diagnosis pipeline, the sweep CLI and compare-configs runs, the
# neighbour-list checks (a second detector beside every step of lab-3d);
# and single tests of over 60 s here (five, and the ledger's two lab-3d cases) (long simulations whose code paths the shorter
# tests run too).
ctest --test-dir build-asan --output-on-failure -j2 \
  -E '^(Calibrate|Containment|DiagnosePipeline|SweepCli|CompareConfigs|NeighbourList)\.|^(StaticCharge\.SettlesStaysStill|Planar\.TenSecondsOfLab2d|ConfigurationCheck\.CompareWarnsForADisk|Measurands\.MeasureAndCompareOnARun|MeasureUnclipped\.TheLabGyrosRange|EveryModel/Ledger\..*/lab3d)'
