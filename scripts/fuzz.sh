#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/*_fuzz.cpp; clang, ASan + UBSan: scripts/build.sh fuzz) and
# runs each for a bounded time (docs/reliability.md, "Fuzzing and sanitizers").
#   scripts/fuzz.sh [--seconds S] [--seed N] [--jobs J] [--no-build] [--keep-going] [NAME...]
# every harness by default, S = 60; --seed fixes libFuzzer's random seed (default: a new one each
# run), so that from the same corpus and binary a run mutates the same inputs (the test command's);
# --jobs runs J harnesses at once (default 1; each is one process on one core).
# Each harness starts from its committed seeds (fuzz/corpus/NAME/); inputs it finds that reach new
# code go to build/fuzz/corpus/NAME/ (kept between runs, never committed). A crash, leak, timeout
# (20 s on one input) or out-of-memory (2 GB) stops the harness and leaves the input in
# build/fuzz/findings/NAME/ (until the harness's next run); the script then exits 1. With --keep-going the harness goes on after a
# finding (libFuzzer's fork mode) and reports them all at the end. One line per harness: executions
# and result; the full libFuzzer log is build/fuzz/logs/NAME.log.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=60
build=1
keep_going=()
seed=()
jobs=1
names=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds=${2:?--seconds needs a number}; shift 2 ;;
    --seed) [[ "${2:-}" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: --seed '${2:-}': expected a whole number > 0 (0 is libFuzzer's random seed)" >&2; exit 2; }
            seed=(-seed="$2"); shift 2 ;;
    --jobs) [[ "${2:-}" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: --jobs '${2:-}': expected a whole number > 0" >&2; exit 2; }
            jobs=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --keep-going) keep_going=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1); shift ;;
    -*) echo "fuzz.sh: unknown option '$1', expected --seconds S, --seed N, --jobs J, --no-build, --keep-going or harness names" >&2; exit 2 ;;
    *) names+=("$1"); shift ;;
  esac
done
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: --seconds '$seconds': expected a whole number > 0" >&2; exit 2; }
if [ ${#names[@]} -eq 0 ]; then
  for f in fuzz/*_fuzz.cpp; do n=${f#fuzz/}; names+=("${n%_fuzz.cpp}"); done
fi
for n in "${names[@]}"; do
  [ -f "fuzz/${n}_fuzz.cpp" ] || { echo "fuzz.sh: '$n': no such harness (fuzz/${n}_fuzz.cpp)" >&2; exit 2; }
done
if [ $build -eq 1 ]; then
  scripts/build.sh fuzz "${names[@]/#/fuzz_}"
fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp:print_suppressions=0}
# One harness: its line, and exit 1 on a finding.
fuzz_one() {
  local n=$1 rc=0 log=build/fuzz/logs/$1.log execs
  rm -rf "build/fuzz/findings/$n"  # the previous run's, if any
  mkdir -p "build/fuzz/corpus/$n" "build/fuzz/findings/$n" build/fuzz/logs
  build/fuzz/fuzz/fuzz_$n -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
    "${keep_going[@]}" "${seed[@]}" -artifact_prefix="build/fuzz/findings/$n/" "build/fuzz/corpus/$n" "fuzz/corpus/$n" > "$log" 2>&1 || rc=$?
  # Executions: the final stats, or in fork mode the last status line ("#123456: cov: ...").
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  [ -n "$execs" ] || execs=$(sed -n 's/^#\([0-9]*\)[: \t].*/\1/p' "$log" | tail -1)
  # (slow-unit-* files are libFuzzer's notes on slow inputs, not findings)
  [ -z "$(ls -A "build/fuzz/findings/$n" | grep -v '^slow-unit-')" ] || [ $rc -ne 0 ] || rc=1
  if [ $rc -eq 0 ]; then
    echo "fuzz $n: ${execs:-?} executions in ${seconds} s, no finding"
    return 0
  fi
  echo "fuzz $n: FINDING after ${execs:-?} executions (exit $rc): $(grep -m1 -E '^==[0-9]+==ERROR|^SUMMARY|deadly signal|uncaught|timeout|out-of-memory' "$log" || true)"
  ls "build/fuzz/findings/$n" | grep -v '^slow-unit-' | sed "s|^|  input: build/fuzz/findings/$n/|"
  return 1
}
failed=0
running=0
for n in "${names[@]}"; do
  if [ $running -ge "$jobs" ]; then
    wait -n || failed=1
    running=$((running - 1))
  fi
  fuzz_one "$n" &
  running=$((running + 1))
done
while [ $running -gt 0 ]; do
  wait -n || failed=1
  running=$((running - 1))
done
exit $failed
