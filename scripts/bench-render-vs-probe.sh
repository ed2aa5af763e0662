#!/usr/bin/env bash
# The renderer against the Embree limit probe (docs/PERFORMANCE.md "What Embree allows"), back to back
# in the same run so that both see the same machine: builds the probe from the C++ file given, then
# for each round runs the probe (one core), `handforge bench render --camera icvl` on one thread and
# on two, and prints frames/s, the renderer / probe ratio (goal >= 0.70) and the two-thread
# scaling (goal >= 1.8), with the load average before the round.
#   scripts/bench-render-vs-probe.sh PROBE.cpp [ROUNDS]     (default 3 rounds)
#   HANDFORGE=path/to/handforge (default build/release/handforge)
set -euo pipefail
probe_src=${1:?usage: bench-render-vs-probe.sh PROBE.cpp [ROUNDS]}
rounds=${2:-3}
[ -f "$probe_src" ] || { echo "bench-render-vs-probe.sh: $probe_src: no such file, expected the probe's C++ source" >&2; exit 2; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "bench-render-vs-probe.sh: rounds '$rounds', expected a positive integer" >&2; exit 2; }
cd "$(dirname "$0")/.."
handforge=${HANDFORGE:-build/release/handforge}
[ -x "$handforge" ] || { echo "bench-render-vs-probe.sh: $handforge: not an executable, expected a built handforge (scripts/build.sh release)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The probe's own build line (its header): -O3 -march=native, Embree 3.
g++ -O3 -march=native -o "$work/probe" "$probe_src" -lembree3
fps() { grep -o '"frames_per_second": [0-9.]*' | grep -o '[0-9.]*$'; }
echo "round  load(1 min)  probe f/s  render 1t f/s  ratio  render 2t f/s  2t/1t"
for r in $(seq 1 "$rounds"); do
  load=$(cut -d' ' -f1 /proc/loadavg)
  probe=$("$work/probe" 320 240 3000 25 26 | sed -n 's/.*total \([0-9.]*\) frames.*/\1/p')
  one=$("$handforge" bench render --camera icvl --threads 1 --frames 2000 --json | fps)
  two=$("$handforge" bench render --camera icvl --threads 2 --frames 4000 --json | fps)
  awk -v r="$r" -v l="$load" -v p="$probe" -v a="$one" -v b="$two" \
    'BEGIN { printf "%5d  %11s  %9.0f  %13.0f  %5.2f  %13.0f  %5.2f\n", r, l, p, a, a / p, b, b / a }'
done
