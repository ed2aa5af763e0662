#!/usr/bin/env bash
# Configures and builds one handforge configuration.
#   scripts/build.sh [release|fuzz] [TARGET...]   (default release, every target; build trees
#                                                 under build/)
set -euo pipefail
cd "$(dirname "$0")/.."
config=${1:-release}
shift || true
targets=()
for t in "$@"; do targets+=(--target "$t"); done
jobs=${HANDFORGE_JOBS:-$(nproc)}
case "$config" in
  release)  flags=(-DCMAKE_BUILD_TYPE=Release) ;;
  # clang's ASan + UBSan plus the libFuzzer harnesses (fuzz/): the one sanitized tree, for the
  # sanitizer tests and the fuzzers (docs/reliability.md, "Fuzzing and sanitizers"); no benchmarks,
  # which the sanitized run does not run. -O1 with line tables only: compiles faster than -O2 -g
  # (CI's time budget) and still gives file:line in every sanitizer report.
  fuzz)     flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DHANDFORGE_SANITIZE=ON -DHANDFORGE_FUZZ=ON -DHANDFORGE_BUILD_BENCH=OFF
                   -DCMAKE_CXX_COMPILER=clang++ "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG") ;;
  *) echo "build.sh: unknown configuration '$config', expected release or fuzz" >&2; exit 2 ;;
esac
cmake -S . -B "build/$config" "${flags[@]}" > "build-$config.configure.log" 2>&1 || { cat "build-$config.configure.log" >&2; exit 1; }
rm -f "build-$config.configure.log"
cmake --build "build/$config" -j"$jobs" "${targets[@]}"
