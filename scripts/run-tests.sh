#!/usr/bin/env bash
# Every test on a fresh machine: install dependencies, build the release configuration and run
# ctest on it. CI runs exactly this (.ci/run).
#   scripts/run-tests.sh              release build + every test
#   scripts/run-tests.sh --fuzz       also clang's AddressSanitizer + UndefinedBehaviorSanitizer tree
#                                     (scripts/build.sh fuzz): every test on it, then each libFuzzer
#                                     harness for HANDFORGE_FUZZ_SECONDS (default 20; docs/reliability.md,
#                                     "Fuzzing and sanitizers")
#   scripts/run-tests.sh --sanitize   also GCC's AddressSanitizer + UndefinedBehaviorSanitizer build
#                                     and every test on it (about three times as long; run before
#                                     merging changes to memory-handling code)
set -euo pipefail
cd "$(dirname "$0")/.."
configs=(release)
case "${1:-}" in
  "") ;;
  --fuzz) configs+=(fuzz) ;;
  --sanitize) configs+=(sanitize) ;;
  *) echo "run-tests.sh: unknown option '$1', expected --fuzz, --sanitize or nothing" >&2; exit 2 ;;
esac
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
for config in "${configs[@]}"; do
  phase "build $config" scripts/build.sh "$config"
  phase "ctest $config" ctest --test-dir "build/$config" --output-on-failure -j"$jobs"
done
if [[ " ${configs[*]} " == *" fuzz "* ]]; then
  phase "fuzz" scripts/fuzz.sh --no-build --seconds "${HANDFORGE_FUZZ_SECONDS:-20}"
fi
