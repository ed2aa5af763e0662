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
# Render a few postures clean and with each sensor's noise (PREFIX.depth.png, .label.png, .exr,
# .json, .preview.png).
for posture in open fist point pinch; do
  echo "== handforge render --posture $posture"
  "$hf" render --model "$out/default_hand.glb" --camera kinect-v1 --posture "$posture" \
    --view 0,15,-25 --distance 0.6 --background 0.9 --out "$out/render/$posture.clean"
  "$hf" render --model "$out/default_hand.glb" --camera kinect-v1 --posture "$posture" \
    --view 0,15,-25 --distance 0.6 --background 0.9 --noise structured-light --seed 1 \
    --out "$out/render/$posture.structured_light"
  "$hf" render --model "$out/default_hand.glb" --camera kinect-v2 --posture "$posture" \
    --view 0,15,-25 --distance 0.6 --background 0.9 --noise tof --seed 1 \
    --out "$out/render/$posture.tof"
done
echo "== handforge bench render"
"$hf" bench render --model "$out/default_hand.glb" --camera icvl --frames 500
echo "main job done: outputs in $out/"
