#!/usr/bin/env bash
# A distributed generation run on one machine: COUNT shard tasks exactly as a Slurm array or a
# Kubernetes Indexed Job runs them (shard-task.sh with SHARD_INDEX), JOBS at a time, then the merge.
# Used to try a config before submitting it, and by the test that checks the merge equals one run.
#
# Usage: run-local.sh CONFIG OUT COUNT [JOBS] [-- extra generate flags...]
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 CONFIG OUT COUNT [JOBS] [-- generate flags...]" >&2
  exit 2
fi
config=$1 out=$2 count=$3
shift 3
jobs=1
if [ $# -gt 0 ] && [ "$1" != "--" ]; then jobs=$1; shift; fi
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
here=$(dirname "$0")
pids=()
for ((k = 0; k < count; k++)); do
  SHARD_INDEX=$k SHARD_COUNT=$count "$here/shard-task.sh" "$config" "$out" --quiet "$@" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}"
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do wait "$pid"; done
"$here/merge.sh" "$out" "$count"
