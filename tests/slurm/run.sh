#!/usr/bin/env bash
# A real Slurm run of scripts/distributed/ (docs/distributed.md "Under a real Slurm"): a one-node
# cluster of Debian's slurm-wlm and munge set up in a temporary folder (its own slurm.conf, munge
# key, spool and state folders, ports), then
#   generation: slurm-generate.sbatch as a 4-task array; task 2 is killed (SIGKILL) half way through
#     its frames and requeued with `scontrol requeue`; merge.sh; every byte compared with one run;
#   training: slurm-train.sbatch as a 4-task array over that corpus; task 1 is killed (SIGKILL) as
#     soon as it runs, before it writes its shard, and requeued; merge-model.sh; the model
#     compared with one 8-tree run.
# Everything is torn down at the end. Exit 77 (ctest: skipped) when the cluster cannot start.
#
# Usage: run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
export HANDFORGE=$build/handforge
skip() { echo "SKIPPED: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "starting slurmctld, slurmd and munged needs root (CI runs as root)"
for tool in munged slurmctld slurmd sbatch scontrol squeue; do
  command -v "$tool" > /dev/null || skip "$tool not found (scripts/install-deps.sh installs slurm-wlm and munge)"
done

tmp=$(mktemp -d /tmp/handforge-slurm.XXXXXX)
chmod 755 "$tmp"
daemons=()
teardown() {
  # Jobs first (their slurmstepd would outlive slurmd), then the daemons.
  if [ -n "${SLURM_CONF:-}" ]; then
    scancel --full --user=root 2> /dev/null || true
    for _ in $(seq 50); do [ -z "$(squeue -h 2> /dev/null)" ] && break; sleep 0.2; done
  fi
  for pid in "${daemons[@]}"; do kill "$pid" 2> /dev/null || true; done
  for pid in "${daemons[@]}"; do wait "$pid" 2> /dev/null || true; done
  rm -rf "$tmp"
}
trap teardown EXIT
fail() {
  echo "FAIL: $*" >&2
  tail -n 5 "$tmp"/log/* "$tmp"/out/*.log >&2 2> /dev/null || true
  scontrol -o show job >&2 2> /dev/null || true
  exit 1
}

# --- the cluster ---------------------------------------------------------------------------------
mkdir -p "$tmp"/{munge,log,state,spool,out}
chmod 755 "$tmp/munge"  # munged needs its socket folder searchable by all
head -c 1024 /dev/urandom > "$tmp/munge/munge.key"
chmod 400 "$tmp/munge/munge.key"
munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/socket" \
  --pid-file="$tmp/munge/pid" --seed-file="$tmp/munge/seed" --log-file="$tmp/log/munged.log" \
  > "$tmp/log/munged.stdout" 2>&1 &
daemons+=($!)

host=$(hostname -s)
port=$((20000 + RANDOM % 20000))
export SLURM_CONF=$tmp/slurm.conf
cat > "$SLURM_CONF" <<CONF
ClusterName=handforge-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MinJobAge=600
MailProg=/bin/true
SlurmdParameters=config_overrides
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=8192 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -D -i -f "$SLURM_CONF" > "$tmp/log/slurmctld.stdout" 2>&1 &
daemons+=($!)
slurmd -D -f "$SLURM_CONF" > "$tmp/log/slurmd.stdout" 2>&1 &
daemons+=($!)
for _ in $(seq 60); do
  sinfo -h -o %t 2> /dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %t 2> /dev/null | grep -q idle ||
  skip "the one-node cluster did not come up: $(tail -n 2 "$tmp"/log/slurmctld.log "$tmp"/log/slurmd.log 2> /dev/null | tr '\n' ' ')"

# --- helpers -------------------------------------------------------------------------------------
job_states() { scontrol -o show job "$1" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr '\n' ' '; }
task_state() { scontrol -o show job "$1_$2" | grep -o 'JobState=[A-Z_]*' | head -1 | cut -d= -f2; }
# Waits until no task of array job $1 is pending or running; fails unless every task completed.
# A task requeued right after its kill may be refused by slurmd ("Job N already killed, do not
# launch batch job": slurmd still remembers the killed run) and end FAILED without running; that
# task ($2) is requeued again, as a user would, at most three times.
wait_done() {
  local job=$1 task=${2:-} id
  for _ in 1 2 3 4; do
    for _ in $(seq 1200); do
      job_states "$job" | grep -qE 'PENDING|RUNNING|CONFIGURING|COMPLETING|REQUEUED' || break
      sleep 0.5
    done
    [ "$(scontrol -o show job "$job" | grep -o 'JobState=[A-Z_]*' | sort -u)" = JobState=COMPLETED ] && return 0
    [ -n "$task" ] && [ "$(task_state "$job" "$task")" = FAILED ] || break
    id=$(scontrol -o show job "${job}_$task" | grep -o 'JobId=[0-9]*' | head -1 | cut -d= -f2)
    grep -q "Job $id already killed, do not launch" "$tmp/log/slurmd.log" || break
    requeue_task "$job" "$task"
  done
  fail "job $job: $(job_states "$job")"
}
restarts() { scontrol -o show job "$1_$2" | grep -o 'Restarts=[0-9]*' | head -1 | cut -d= -f2; }
# Requeues task $2 of job $1 and starts it now (a requeued job otherwise waits out a two-minute
# begin time). The controller may still be completing the failed task and refuse or drop the
# requeue: repeat it until the task counts one more restart.
requeue_task() {
  local job=$1 task=$2 before
  before=$(restarts "$job" "$task")
  for _ in $(seq 50); do
    scontrol requeue "${job}_$task" 2> /dev/null || true
    [ "$(restarts "$job" "$task")" -gt "$before" ] && break
    sleep 0.2
  done
  [ "$(restarts "$job" "$task")" -gt "$before" ] || fail "task $task was not requeued"
  scontrol update JobId="${job}_$task" StartTime=now
}
# The handforge process of one task, found by the output path only it writes.
task_pid() { pgrep -f -- "$1" | head -1; }
# Kills task $2 of job $1 with SIGKILL once `$3` (a shell test) holds, and requeues it. The task
# is stopped (SIGSTOP) while the test runs and continues only in short steps between tests, so
# however slow this loop is against the task (a loaded machine, another nice level), the task
# cannot run past the kill point, or finish, unseen.
kill_and_requeue() {
  local job=$1 task=$2 ready=$3 pattern=$4 pid="" reached=""
  for _ in $(seq 2000); do
    pid=$(task_pid "$pattern") || true
    [ -n "$pid" ] && kill -STOP "$pid" 2> /dev/null && break
    pid=""
    sleep 0.05
  done
  [ -n "$pid" ] || fail "task $task never started"
  for _ in $(seq 2000); do
    eval "$ready" && reached=1 && break
    kill -CONT "$pid" 2> /dev/null || break
    sleep 0.05
    kill -STOP "$pid" 2> /dev/null || break
  done
  [ -n "$reached" ] || fail "task $task never reached the kill point (ended or too slow)"
  kill -KILL "$pid"
  for _ in $(seq 200); do
    case $(task_state "$job" "$task") in FAILED | CANCELLED | COMPLETED) break ;; esac
    sleep 0.1
  done
  [ "$(task_state "$job" "$task")" = FAILED ] || fail "task $task after SIGKILL: $(task_state "$job" "$task"), expected FAILED"
  requeue_task "$job" "$task"
}

cd "$src"
out=$tmp/out

# --- generation ----------------------------------------------------------------------------------
config=$out/config.json
cat > "$config" <<'JSON'
{"count": 400, "seed": 3, "camera": {"preset": "icvl"}, "noise": "preset", "output": {"format": "native"},
 "sampling": {"pose": {"sampler": "bending"}, "view": {"mode": "grid"}, "placement": {"distance_m": [0.25, 0.5]},
              "forearm": {"probability": 0.5}, "background": {"probability": 0.2}}}
JSON
job=$(sbatch --parsable --array=0-3 --output="$out/gen-%A_%a.log" \
  --export=ALL,CONFIG="$config",OUT="$out/gen",SHARD_COUNT=4 scripts/distributed/slurm-generate.sbatch)
parts=$out/gen/shard-2/.parts
# Half way: at least 25 of the shard's 100 frames are complete, and the shard is not finished.
kill_and_requeue "$job" 2 '[ "$(ls "$parts" 2> /dev/null | wc -l)" -ge 25 ]' "--out $out/gen/shard-2"
left=$(ls "$parts" | wc -l)
[ "$left" -lt 100 ] && [ ! -e "$out/gen/shard-2/dataset.json" ] || fail "task 2 had finished when it was killed"
wait_done "$job" 2
grep -q "kept from an interrupted run" "$out/gen-${job}_2.log" || fail "requeued task 2 did not resume: $(tail -n 1 "$out/gen-${job}_2.log")"
scripts/distributed/merge.sh "$out/gen" 4 > "$out/merge.log"
"$HANDFORGE" generate --config "$config" --out "$out/one" --quiet
diff -r "$out/one" "$out/gen/dataset" > /dev/null || fail "the Slurm run's merged corpus differs from one run"
echo "generation: 4 Slurm tasks, task 2 killed after $left of 100 frames and requeued; merged corpus identical to one run"

# --- training ------------------------------------------------------------------------------------
train="--kind holistic --data $out/one --frames 200 --trees 8 --depth-max 10 --features 200 --thresholds 10 --seed 5"
job=$(sbatch --parsable --array=0-3 --output="$out/train-%A_%a.log" \
  --export=ALL,OUT="$out/forest",SHARD_COUNT=4,TRAIN_ARGS="$train" scripts/distributed/slurm-train.sbatch)
# Killed on sight, before it writes its shard: a task's whole training (200 frames read, 2 trees
# grown) can take less CPU than a second, so no later kill point is sure to come before the
# write; models are written atomically at the end, so any kill before it leaves the same nothing.
kill_and_requeue "$job" 1 true "--out $out/forest/shard-1.model"
[ ! -e "$out/forest/shard-1.model" ] || fail "task 1 had written its shard when it was killed"
wait_done "$job" 1
scripts/distributed/merge-model.sh "$out/forest" 4 > "$out/merge-model.log"
# shellcheck disable=SC2086
"$HANDFORGE" train $train --threads 2 --quiet --out "$out/one.model"
cmp -s "$out/one.model" "$out/forest/forest.model" || fail "the Slurm run's merged model differs from one run"
echo "training: 4 Slurm tasks, task 1 killed before writing its shard and requeued; merged model identical to one run"
