#!/usr/bin/env bash
# Slurm job array for a sharded recovery-envelope sweep (docs/sharding.md). One array task = one
# shard: SLURM_ARRAY_TASK_ID (0 .. N-1) -> verify-envelope --shard K/N. Each task writes only
# its own envelope_shard_K_of_N.jsonl (atomically), so a failed or killed task is re-submitted
# alone (sbatch --array=K scripts/slurm-envelope.sh) and nothing else is lost. Afterwards:
#   build/apps/ftmr-merge "$OUT" --json --out "$OUT/merged" > envelope.json
#
# Submit from the repository root (paths below are relative to it):
#   sbatch --array=0-15 scripts/slurm-envelope.sh
# Settings through the environment (sbatch --export=ALL,STEP=1,...):
#SBATCH --job-name=ftmr-envelope
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=envelope-%A_%a.log
set -euo pipefail

: "${SLURM_ARRAY_TASK_ID:?run this script as a Slurm array job (sbatch --array=0-N-1)}"
# The shard count is the array size unless SHARDS is set (arrays that start at 0 and step by 1).
SHARDS=${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?set SHARDS to the number of array tasks}}
EXE=${EXE:-build/apps/verify-envelope}
AIRFRAME=${AIRFRAME:-data/airframes/quadrotor_paper.toml}
ROTOR=${ROTOR:-4}
RANGE=${RANGE:-40}
STEP=${STEP:-1}
CONTROLLER=${CONTROLLER:-all}
OUT=${OUT:-out/envelope}

exec "$EXE" --airframe "$AIRFRAME" --failed-rotor "$ROTOR" \
  --phi0-range "-$RANGE" "$RANGE" --theta0-range "-$RANGE" "$RANGE" --step "$STEP" \
  --controller "$CONTROLLER" --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" --out "$OUT" --threads 1 > /dev/null
