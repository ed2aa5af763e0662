# Sourced by the task scripts (shard-task.sh, train-task.sh): sets `index` and `count` of this task
# from whichever scheduler started it, and `hf`, the handforge binary (handforge-binary.sh).
#   Slurm array job         SLURM_ARRAY_TASK_ID (0-based array), count from SHARD_COUNT or SLURM_ARRAY_TASK_COUNT
#   Kubernetes Indexed Job  JOB_COMPLETION_INDEX, count from SHARD_COUNT
#   anything else           SHARD_INDEX and SHARD_COUNT
index=${SLURM_ARRAY_TASK_ID:-${JOB_COMPLETION_INDEX:-${SHARD_INDEX:-}}}
count=${SHARD_COUNT:-${SLURM_ARRAY_TASK_COUNT:-}}
if [ -z "$index" ] || [ -z "$count" ]; then
  echo "$0: no shard index/count: set SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX or SHARD_INDEX, and SHARD_COUNT" >&2
  exit 2
fi
. "$(dirname "${BASH_SOURCE[0]}")/handforge-binary.sh"
