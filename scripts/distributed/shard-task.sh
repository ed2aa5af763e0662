#!/usr/bin/env bash
# One task of a distributed generation run (docs/distributed.md): writes shard INDEX of COUNT of the
# run described by CONFIG into OUT/shard-INDEX. The same script runs under every scheduler; INDEX
# and COUNT come from whichever started it (task-index.sh: Slurm array, Kubernetes Indexed Job, or
# SHARD_INDEX / SHARD_COUNT).
# A task that is killed or pre-empted resumes where it stopped when it runs again (generate keeps
# complete frames), so schedulers may simply retry it.
#
# Usage: shard-task.sh CONFIG OUT [extra 'handforge generate' flags...]
#   env HANDFORGE: the handforge binary (handforge-binary.sh)
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 CONFIG OUT [generate flags...]" >&2
  exit 2
fi
config=$1 out=$2
shift 2
. "$(dirname "$0")/task-index.sh"
mkdir -p "$out"
exec "$hf" generate --config "$config" --shard "$index/$count" --out "$out/shard-$index" "$@"
