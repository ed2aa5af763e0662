#!/usr/bin/env bash
# The last step of a distributed training run (docs/distributed.md "Forests"): joins
# OUT/shard-0.model .. OUT/shard-(COUNT-1).model into OUT/forest.model, the model file a single run
# writes (same bytes). Refuses, writing nothing, when a shard is missing, duplicated or from another run.
#
# Usage: merge-model.sh OUT COUNT        env HANDFORGE: the binary (handforge-binary.sh)
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 OUT COUNT" >&2
  exit 2
fi
out=$1 count=$2
. "$(dirname "$0")/handforge-binary.sh"
shards=()
for ((k = 0; k < count; k++)); do shards+=("$out/shard-$k.model"); done
exec "$hf" model merge "$out/forest.model" "${shards[@]}"
