#!/bin/bash
# A millsim sweep on a Slurm cluster (docs/sweep-format.md, Slurm). Rank 0 schedules
# and owns the catalogue; every other task runs one simulation at a time.
# Resubmitting the same script after a time-out or a lost node resumes the sweep.
#SBATCH --job-name=millsim-sweep
#SBATCH --ntasks=65
#SBATCH --cpus-per-task=1
#SBATCH --time=12:00:00
#SBATCH --output=sweep-%j.log
set -euo pipefail
PLAN=${PLAN:-scenes/sweep-lab-2d.toml}
OUT=${OUT:-${SCRATCH:-$PWD}/sweeps/$(basename "$PLAN" .toml)}   # on a file system every node sees
srun --mpi=pmix build/millsim sweep "$PLAN" --out "$OUT" --quiet
build/millsim sweep-report "$OUT"
