#!/usr/bin/env bash
# Configures and builds one handforge configuration.
#   scripts/build.sh [release|sanitize]   (default release; build trees under build/)
set -euo pipefail
cd "$(dirname "$0")/.."
config=${1:-release}
jobs=${HANDFORGE_JOBS:-$(nproc)}
case "$config" in
  release)  flags=(-DCMAKE_BUILD_TYPE=Release) ;;
  # Sanitized tests: RelWithDebInfo keeps them fast enough for CI and the traces readable.
  sanitize) flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DHANDFORGE_SANITIZE=ON -DHANDFORGE_BUILD_BENCH=OFF) ;;
  *) echo "build.sh: unknown configuration '$config', expected release or sanitize" >&2; exit 2 ;;
esac
cmake -S . -B "build/$config" "${flags[@]}" > "build-$config.configure.log" 2>&1 || { cat "build-$config.configure.log" >&2; exit 1; }
rm -f "build-$config.configure.log"
cmake --build "build/$config" -j"$jobs"
