#!/usr/bin/env bash
# Slurm array job: one shard of a generation run per array task (docs/distributed.md).
#
#   sbatch --array=0-63 --export=ALL,CONFIG=assets/configs/thesis-str.json,OUT=/shared/str,SHARD_COUNT=64 \
#          scripts/distributed/slurm-generate.sbatch
#   then, once every task succeeded (or chained with --dependency=afterok:<array job id>):
#   sbatch --dependency=afterok:<array job id> --wrap "scripts/distributed/merge.sh /shared/str 64"
#
# OUT must be on a file system every node sees. A failed or pre-empted task is simply resubmitted
# (--requeue is safe): it resumes from its complete frames and writes the same bytes.
#SBATCH --job-name=handforge-generate
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=handforge-generate-%A_%a.log
set -euo pipefail
: "${CONFIG:?set CONFIG (generator config JSON)}" "${OUT:?set OUT (shared output folder)}" "${SHARD_COUNT:?set SHARD_COUNT (= number of array tasks)}"
cd "${SLURM_SUBMIT_DIR:-.}"
exec scripts/distributed/shard-task.sh "$CONFIG" "$OUT" --threads "${SLURM_CPUS_PER_TASK:-0}"
