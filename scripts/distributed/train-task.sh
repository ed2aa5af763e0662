#!/usr/bin/env bash
# One task of a distributed training run (docs/distributed.md "Forests"): grows shard INDEX of COUNT
# of the forest's trees into OUT/shard-INDEX.model (handforge train --shard INDEX/COUNT). INDEX and
# COUNT come from whichever scheduler started it (task-index.sh, as for shard-task.sh).
# Model files are written atomically, so a task that is killed leaves no shard and simply runs
# again; a task whose shard exists already (a requeue after it finished) does nothing.
#
# Usage: train-task.sh OUT [handforge train flags: --kind, --data, --trees, --seed, ...]
#   env HANDFORGE: the handforge binary (handforge-binary.sh)
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 OUT [train flags...]" >&2
  exit 2
fi
out=$1
shift
. "$(dirname "$0")/task-index.sh"
mkdir -p "$out"
shard="$out/shard-$index.model"
if [ -f "$shard" ]; then
  echo "$shard exists: shard $index/$count is done"
  exit 0
fi
exec "$hf" train --shard "$index/$count" --out "$shard" "$@"
