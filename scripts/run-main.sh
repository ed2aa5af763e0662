#!/usr/bin/env bash
# The main job on a fresh machine: install dependencies, build, author the default hand model, pose
# and render it in a few postures, then generate a small default corpus and write its statistics
# and preview sheet, and train and evaluate a small forest on it. Output goes to out/ (override with
# HANDFORGE_OUT).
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
# A small default training corpus (200 frames, 320x240, ToF noise; well under a minute on two
# cores), checked, summarised and previewed. Made afresh on every run: a corpus left by an older
# build may have another fingerprint, which generate rightly refuses to overwrite.
echo "== handforge generate --config assets/configs/default.json"
rm -rf "$out/corpus" "$out/corpus_stats"
"$hf" generate --config assets/configs/default.json --count 200 --out "$out/corpus"
echo "== handforge dataset verify"
"$hf" dataset verify "$out/corpus"
echo "== handforge dataset stats"
"$hf" dataset stats "$out/corpus" --out "$out/corpus_stats"
echo "== handforge dataset preview"
"$hf" dataset preview "$out/corpus" --out "$out/corpus_preview.png" --frames 12 --columns 3 --tile-height 160
# A small holistic forest (thesis §6.3.1) trained on that corpus and evaluated (§4.3 metrics, report
# with plots) on a separate noisy one with another seed, next to the mean-pose reference.
echo "== handforge generate (test corpus, seed 2)"
rm -rf "$out/test_corpus" "$out/eval_holistic"
"$hf" generate --config assets/configs/default.json --count 60 --seed 2 --out "$out/test_corpus" --quiet
echo "== handforge train --kind holistic / mean-pose"
"$hf" train --kind holistic --data "$out/corpus" --depth noisy --trees 4 --depth-max 14 --out "$out/holistic.model"
"$hf" train --kind mean-pose --data "$out/corpus" --depth noisy --out "$out/mean_pose.model" --quiet
echo "== handforge eval"
"$hf" eval --model "$out/mean_pose.model" --data "$out/test_corpus"
"$hf" eval --model "$out/holistic.model" --data "$out/test_corpus" --report "$out/eval_holistic"
echo "main job done: outputs in $out/"
