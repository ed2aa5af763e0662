#!/usr/bin/env bash
# Slurm array job: one shard of a forest's trees per array task (docs/distributed.md "Forests").
#
#   sbatch --array=0-3 --export=ALL,OUT=/shared/lrf,SHARD_COUNT=4,TRAIN_ARGS="--kind lrf --data /shared/icvl-train --depth noisy --trees 16" \
#          scripts/distributed/slurm-train.sbatch
#   then, once every task succeeded (or chained with --dependency=afterok:<array job id>):
#   sbatch --dependency=afterok:<array job id> --wrap "scripts/distributed/merge-model.sh /shared/lrf 4"
#
# OUT and the training data must be on a file system every node sees. Every task reads the whole
# training set (memory as one training run) and grows its trees; a failed or pre-empted task is
# simply resubmitted (--requeue is safe): its shard is written atomically, or not at all.
#SBATCH --job-name=handforge-train
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=handforge-train-%A_%a.log
set -euo pipefail
: "${OUT:?set OUT (shared output folder)}" "${SHARD_COUNT:?set SHARD_COUNT (= number of array tasks)}" "${TRAIN_ARGS:?set TRAIN_ARGS (handforge train flags)}"
cd "${SLURM_SUBMIT_DIR:-.}"
# TRAIN_ARGS is split into words on purpose: it holds several flags.
# shellcheck disable=SC2086
exec scripts/distributed/train-task.sh "$OUT" $TRAIN_ARGS --threads "${SLURM_CPUS_PER_TASK:-0}" --quiet
