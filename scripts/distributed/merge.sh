#!/usr/bin/env bash
# The last step of a distributed generation run (docs/distributed.md): joins OUT/shard-0 ..
# OUT/shard-(COUNT-1) into OUT/dataset, the dataset a single run would have written (same files,
# same bytes), and verifies it. Refuses (before writing) when a shard is missing, unfinished,
# duplicated or from another run. An interrupted merge resumes.
#
# Usage: merge.sh OUT COUNT        env HANDFORGE: the binary (handforge-binary.sh)
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 OUT COUNT" >&2
  exit 2
fi
out=$1 count=$2
. "$(dirname "$0")/handforge-binary.sh"
shards=()
for ((k = 0; k < count; k++)); do shards+=("$out/shard-$k"); done
"$hf" dataset merge "$out/dataset" "${shards[@]}"
"$hf" dataset verify "$out/dataset"
