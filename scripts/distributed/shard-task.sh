#!/usr/bin/env bash
# One task of a distributed generation run (docs/distributed.md): writes shard INDEX of COUNT of the
# run described by CONFIG into OUT/shard-INDEX. The same script runs under every scheduler; only
# where the index comes from differs:
#   Slurm array job      SLURM_ARRAY_TASK_ID (0-based array), count from SHARD_COUNT or SLURM_ARRAY_TASK_COUNT
#   Kubernetes Indexed Job  JOB_COMPLETION_INDEX, count from SHARD_COUNT
#   anything else        SHARD_INDEX and SHARD_COUNT
# A task that is killed or pre-empted resumes where it stopped when it runs again (generate keeps
# complete frames), so schedulers may simply retry it.
#
# Usage: shard-task.sh CONFIG OUT [extra 'handforge generate' flags...]
#   env HANDFORGE: the handforge binary (default: build/release/handforge of this checkout, else PATH)
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 CONFIG OUT [generate flags...]" >&2
  exit 2
fi
config=$1 out=$2
shift 2
index=${SLURM_ARRAY_TASK_ID:-${JOB_COMPLETION_INDEX:-${SHARD_INDEX:-}}}
count=${SHARD_COUNT:-${SLURM_ARRAY_TASK_COUNT:-}}
if [ -z "$index" ] || [ -z "$count" ]; then
  echo "$0: no shard index/count: set SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX or SHARD_INDEX, and SHARD_COUNT" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")/../.." && pwd)
hf=${HANDFORGE:-$here/build/release/handforge}
[ -x "$hf" ] || hf=handforge
mkdir -p "$out"
exec "$hf" generate --config "$config" --shard "$index/$count" --out "$out/shard-$index" "$@"
