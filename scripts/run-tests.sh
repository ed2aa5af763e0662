#!/usr/bin/env bash
# Every test on a fresh machine: install dependencies, build the release and the
# AddressSanitizer + UndefinedBehaviorSanitizer configurations, run ctest on both.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
jobs=${HANDFORGE_JOBS:-$(nproc)}
for config in release sanitize; do
  echo "== build $config"
  scripts/build.sh "$config"
  echo "== ctest $config"
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp:print_suppressions=0
  ctest --test-dir "build/$config" --output-on-failure -j"$jobs"
done
