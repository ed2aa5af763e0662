#!/usr/bin/env bash
# The main job on a fresh machine: install dependencies, build, author the default hand model and
# pose it in a few postures. Output goes to out/ (override with HANDFORGE_OUT).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release
hf=build/release/handforge
out=${HANDFORGE_OUT:-out}
mkdir -p "$out"
echo "== handforge model build"
"$hf" model build --out "$out/default_hand.glb" --picture "$out/default_hand_postures.png"
echo "== handforge model info"
"$hf" model info "$out/default_hand.glb"
for posture in open fist point pinch; do
  echo "== handforge pose --posture $posture"
  "$hf" pose --posture "$posture" --joint-set icvl16
done
echo "main job done: outputs in $out/"
