#!/usr/bin/env bash
# Every test on a fresh machine; CI runs exactly this (.ci/run); its phases' times are in
# docs/PERFORMANCE.md, "Build and CI":
#   1. install the dependencies (scripts/install-deps.sh);
#   2. the release tree (scripts/build.sh release) and every test on it;
#   3. clang's AddressSanitizer + UndefinedBehaviorSanitizer tree with the libFuzzer harnesses
#      (scripts/build.sh fuzz) and every test on it but those labelled `release_only`
#      (docs/reliability.md, "What the sanitized run leaves out");
#   4. each fuzz harness for 10 s (as many at once as jobs) from its committed seeds, with libFuzzer's seed fixed, so that a
#      run of the same code mutates the same inputs: a finding comes with the change that made it,
#      not at random (scripts/fuzz.sh; docs/reliability.md, "Fuzzing and sanitizers").
# Usage: scripts/run-tests.sh   (no options; HANDFORGE_JOBS sets the build and ctest parallelism)
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 0 ] || { echo "run-tests.sh: unexpected argument '$1', expected none (it runs every test)" >&2; exit 2; }
jobs=${HANDFORGE_JOBS:-$(nproc)}
timings=()
# The summary prints on failure too, so a red CI log still shows where the time went.
trap 'echo "== timings"; printf "  %s\n" "${timings[@]}"' EXIT
phase() {  # phase NAME COMMAND...: runs COMMAND, records its wall time for the summary
  local name=$1 start=$SECONDS
  shift
  echo "== $name"
  local rc=0
  "$@" || rc=$?
  timings+=("$name: $((SECONDS - start)) s")
  return $rc
}
phase "install dependencies" scripts/install-deps.sh
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp:print_suppressions=0
phase "build release" scripts/build.sh release
phase "ctest release" ctest --test-dir build/release --output-on-failure -j"$jobs"
phase "build fuzz (ASan + UBSan)" scripts/build.sh fuzz
phase "ctest fuzz (ASan + UBSan)" ctest --test-dir build/fuzz --output-on-failure -j"$jobs" -LE release_only
phase "fuzz (10 s a harness)" scripts/fuzz.sh --no-build --seconds 10 --seed 1 --jobs "$jobs"
